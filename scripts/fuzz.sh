#!/usr/bin/env bash
# A longer fuzzing session (CI fuzzes each target for 20 s, tests/fuzz/README.md):
#   bash scripts/fuzz.sh [frontend|pipeline|scene|all] [SECONDS_PER_TARGET]   (default all 600)
# Builds the debug preset's fuzz targets (clang, ASan + UBSan, libFuzzer), fuzzes each target
# on all cores seeded from its stored corpus (plus examples/ and tests/data/ for the model
# targets), merges what found new coverage back into tests/fuzz/corpus/TARGET, and leaves any
# crashing input in tests/fuzz/crashes/TARGET/ (commit it with the fix and a regression test).
set -euo pipefail
cd "$(dirname "$0")/.."
targets=${1:-all}
seconds=${2:-600}
[ "$targets" = all ] && targets="frontend pipeline scene"
cmake --preset debug >/dev/null
cmake --build build-debug -j "$(nproc)" --target $(printf 'fuzz_%s ' $targets)
seeds=(examples tests/data/lex tests/data/parse tests/data/resolve tests/data/run
       tests/data/golden/models)
for t in $targets; do
  work=build-debug/fuzz-work/$t
  mkdir -p "$work" "tests/fuzz/crashes/$t"
  extra=()
  [ "$t" = scene ] || extra=("${seeds[@]}")
  echo "fuzz.sh: $t for ${seconds}s"
  build-debug/tests/fuzz/fuzz_$t -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -max_len=16384 -fork="$(nproc)" -print_final_stats=1 \
    -artifact_prefix="tests/fuzz/crashes/$t/" "$work" "tests/fuzz/corpus/$t" "${extra[@]}" || true
  build-debug/tests/fuzz/fuzz_$t -merge=1 "tests/fuzz/corpus/$t" "$work" >/dev/null 2>&1
  echo "fuzz.sh: $t corpus $(ls "tests/fuzz/corpus/$t" | wc -l) files;" \
       "crashes: $(ls "tests/fuzz/crashes/$t" | wc -l)"
done
