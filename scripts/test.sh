#!/usr/bin/env bash
# Command (b) of the README: install, build and run the whole test suite.
# GUI and offscreen-render tests run under Xvfb, so no display is needed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
xvfb-run -a -s "-screen 0 1600x1200x24" ctest --preset default "$@"
# The package: install into a scratch prefix, run the installed programs, build and check the .deb.
bash scripts/test-install.sh build
