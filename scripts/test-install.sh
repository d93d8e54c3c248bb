#!/usr/bin/env bash
# The package test (part of command (b), scripts/test.sh): installs build/ into a scratch prefix
# and runs the INSTALLED programs from another folder, with the source tree hidden when the
# machine allows it (a private mount namespace with an empty tmpfs over the checkout), so they
# must find examples, help and renderer from the prefix. Then builds the .deb with CPack and
# checks its metadata and payload (dpkg-deb --info/--contents, the payload extracted and run,
# apt-get --simulate resolving its dependencies).
#
# A real `apt install ./acumen_*.deb` is not run here: it would change the machine the tests run
# on (files in /usr, dpkg triggers, a package to remove afterwards) and needs root. Do it by hand:
#   cd build && cpack -G DEB && sudo apt install ./acumen_*.deb
# Usage: bash scripts/test-install.sh [BUILD_DIR]     (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$(pwd)
BUILD=$(cd "${1:-build}" && pwd)
SCRATCH=$(mktemp -d /tmp/acumen-install-test.XXXXXX)
trap 'rm -rf "$SCRATCH"' EXIT
PREFIX=$SCRATCH/prefix
fail() { echo "test-install: FAILED: $*" >&2; exit 1; }
step() { echo "test-install: $*"; }

step "cmake --install into $PREFIX"
cmake --install "$BUILD" --prefix "$PREFIX" --strip >/dev/null
for f in bin/acumen-cli bin/acumen libexec/acumen/acumen-cli-render libexec/acumen/acumen-cli-plot \
         share/acumen/examples/bouncing_ball.acm share/acumen/help/reference.html \
         share/applications/acumen.desktop share/mime/packages/acumen.xml \
         share/icons/hicolor/64x64/apps/acumen.png share/man/man1/acumen-cli.1.gz \
         share/man/man1/acumen.1.gz share/doc/acumen/copyright share/doc/acumen/CHANGELOG.md; do
  [ -e "$PREFIX/$f" ] || fail "missing $f"
done

# Metadata files are valid.
xmllint --noout "$PREFIX/share/mime/packages/acumen.xml"
if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$PREFIX/share/applications/acumen.desktop"
fi
update-mime-database "$PREFIX/share/mime" >/dev/null 2>&1 || fail "update-mime-database"
grep -q 'text/x-acumen:\*\.acm' "$PREFIX/share/mime/globs2" || fail "*.acm is not text/x-acumen"
zcat "$PREFIX/share/man/man1/acumen-cli.1.gz" | grep -q '^\.TH ACUMEN-CLI 1' || fail "man page"
if command -v man >/dev/null; then
  MANWIDTH=80 man -l "$PREFIX/share/man/man1/acumen-cli.1.gz" 2>&1 | grep -q "bouncing_ball.acm" ||
    fail "man -l acumen-cli.1.gz"
fi

# The installed programs, run from a scratch folder. Inside a private mount namespace the
# checkout (and so build/) is covered by an empty tmpfs.
cat > "$SCRATCH/run-installed.sh" <<'INNER'
set -euo pipefail
P=$1 OUT=$2
cd "$OUT"
E=$P/share/acumen/examples
"$P/bin/acumen-cli" --version | grep -q '^acumen-cli '
"$P/bin/acumen-cli" check "$E"/*.acm >/dev/null
"$P/bin/acumen-cli" run "$E/bouncing_ball.acm" --end-time 2 --trace ball.csv --final-json >final.json
grep -q '"objects"' final.json
[ "$(wc -l <ball.csv)" -gt 100 ]
"$P/bin/acumen-cli" render "$E/bouncing_ball.acm" --at 1 --out ball.png
[ "$(stat -c %s ball.png)" -gt 1000 ]
"$P/bin/acumen-cli" sweep "$E/bouncing_ball_restitution.acm" --set b.e=0.5,0.7 \
  --measure 'apex=max(b.apex)' --plot sweep.png --quiet
[ "$(stat -c %s sweep.png)" -gt 1000 ]
XVFB=(xvfb-run -a -s "-screen 0 1600x1200x24")
"${XVFB[@]}" "$P/bin/acumen" --version | grep -q '^acumen '
"${XVFB[@]}" "$P/bin/acumen" "$E/quadcopter.acm" --screenshot ide.png --at 2
[ "$(stat -c %s ide.png)" -gt 10000 ]
echo ok
INNER
mkdir -p "$SCRATCH/out"
if [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
  step "running the installed programs with $SRC hidden"
  unshare -m bash -c "mount -t tmpfs none '$SRC' && [ ! -e '$SRC/CMakeLists.txt' ] &&
                      bash '$SCRATCH/run-installed.sh' '$PREFIX' '$SCRATCH/out'" ||
    fail "installed programs"
else
  step "running the installed programs (cannot hide the source tree here)"
  bash "$SCRATCH/run-installed.sh" "$PREFIX" "$SCRATCH/out" || fail "installed programs"
fi

step "cpack -G DEB"
(cd "$BUILD" && cpack -G DEB >/dev/null) || fail "cpack"
DEB=$(ls -t "$BUILD"/acumen_*.deb | head -1)
INFO=$(dpkg-deb --info "$DEB")
for dep in libqt6widgets6 libopenscenegraph161 libosmesa6 libsundials-cvode6 shared-mime-info; do
  grep -q "Depends:.*$dep" <<<"$INFO" || fail "$DEB does not depend on $dep"
done
CONTENTS=$(dpkg-deb --contents "$DEB")
for f in ./usr/bin/acumen ./usr/bin/acumen-cli ./usr/libexec/acumen/acumen-cli-render \
         ./usr/share/acumen/examples/quadcopter.acm ./usr/share/applications/acumen.desktop \
         ./usr/share/mime/packages/acumen.xml ./usr/share/man/man1/acumen-cli.1.gz \
         ./usr/share/doc/acumen/copyright; do
  grep -q " $f\$" <<<"$CONTENTS" || fail "$DEB lacks $f"
done
# The payload itself, extracted, runs from its /usr layout.
dpkg-deb -x "$DEB" "$SCRATCH/deb"
(cd "$SCRATCH/out" && "$SCRATCH/deb/usr/bin/acumen-cli" run \
   "$SCRATCH/deb/usr/share/acumen/examples/bouncing_ball.acm" --end-time 1 >/dev/null) ||
  fail "the extracted package's acumen-cli"
# Every dependency is installable from the machine's apt sources (nothing is installed).
if [ "$(id -u)" -eq 0 ]; then
  apt-get install --simulate -q "$DEB" >"$SCRATCH/apt.txt" 2>&1 || { cat "$SCRATCH/apt.txt"; fail "apt-get --simulate"; }
fi
step "ok ($(basename "$DEB"), $(stat -c %s "$DEB") bytes)"
