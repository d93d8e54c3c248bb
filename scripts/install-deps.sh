#!/usr/bin/env bash
# Installs exactly the Debian 12 packages the project builds, tests and runs with.
# Idempotent: when every package is present it only checks and returns.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  qt6-base-dev qt6-charts-dev qt6-svg-dev libqt6opengl6-dev libgl-dev
  libopenscenegraph-dev openscenegraph libosmesa6-dev
  libeigen3-dev nlohmann-json3-dev libsundials-dev libasmjit-dev libtbb-dev
  slurmctld slurmd slurm-client munge
  googletest libgtest-dev libgmock-dev
  xvfb xauth imagemagick fonts-dejavu-core ffmpeg
  dpkg-dev desktop-file-utils shared-mime-info libxml2-utils man-db
  clang libclang-rt-14-dev lld
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
