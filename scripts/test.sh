#!/usr/bin/env bash
# Command (b) of the README: install, build and run the whole test suite.
# GUI and offscreen-render tests run under Xvfb, so no display is needed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
xvfb-run -a -s "-screen 0 1600x1200x24" ctest --preset default "$@"
# The package: install into a scratch prefix, run the installed programs, build and check the .deb.
bash scripts/test-install.sh build
# Sanitizers and fuzzing (opt-in until the whole debug suite has been seen to pass once on a quiet
# machine; see tests/fuzz/README.md): the debug preset (clang, ASan + UBSan, libFuzzer coverage)
# builds the engine, the CLI and the fuzz targets; it runs the core and CLI tests, replays every
# stored fuzz input and fuzzes each target for 20 s.
if [ "${ACUMEN_SANITIZERS:-0}" = 1 ]; then
  cmake --preset debug >/dev/null
  cmake --build --preset debug -j "$(nproc)"
  xvfb-run -a -s "-screen 0 1600x1200x24" ctest --preset debug
fi
