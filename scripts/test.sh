#!/usr/bin/env bash
# Command (b) of the README: install, build and run the whole test suite.
# GUI and offscreen-render tests run under Xvfb, so no display is needed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
xvfb-run -a -s "-screen 0 1600x1200x24" ctest --preset default "$@"
# The package: install into a scratch prefix, run the installed programs, build and check the .deb.
bash scripts/test-install.sh build
# Sanitizers and fuzzing (tests/fuzz/README.md: what it builds and what it costs): the debug
# preset (clang, ASan + UBSan, -O1 -gline-tables-only, lld, libFuzzer coverage) builds the
# engine, the CLI, the core and CLI tests and the fuzz targets (no IDE, no render layer); it
# runs those tests (timed ones skip themselves under ASan), replays every stored fuzz input and
# fuzzes each target (ACUMEN_FUZZ_SECONDS = 20 s per target, the stored inputs included).
# Every sanitizer report fails the run.
# ACUMEN_SANITIZERS=0 skips the stage (a quick local run).
if [ "${ACUMEN_SANITIZERS:-1}" = 1 ]; then
  cmake --preset debug >/dev/null
  cmake --build --preset debug -j "$(nproc)"
  ctest --preset debug
fi
