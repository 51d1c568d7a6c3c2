#!/bin/bash
# Builds the two libFuzzer targets (clang, AddressSanitizer + UndefinedBehaviorSanitizer) in
# build-fuzz and runs each for SECONDS (default 60): the model parser, seeded with every model
# under data/, and the PLC check. New crash inputs land in build-fuzz/crashes/TARGET/; after the
# bug is fixed, copy each into test/fuzz/regressions/TARGET/, where ctest replays it
# (fuzz_regression.TARGET). Usage: test/fuzz/run.sh [SECONDS] [JOBS]
set -euo pipefail
seconds=${1:-60}
jobs=${2:-1}
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${SBRM_FUZZ_BUILD:-$src/build-fuzz}
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$src" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Fuzz \
        -DCMAKE_CXX_FLAGS_FUZZ="$flags" -DSBRM_BUILD_FUZZERS=ON -DSBRM_BUILD_TESTS=OFF \
        -DSBRM_BUILD_APPS=OFF -DSBRM_BUILD_BENCH=OFF
fi
cmake --build "$build" -j "$jobs" --target sbrm_fuzz_model_parser sbrm_fuzz_plc_check

status=0
for target in model_parser plc_check; do
  corpus=$build/corpus/$target crashes=$build/crashes/$target
  mkdir -p "$corpus" "$crashes"
  seeds=("$src/test/fuzz/regressions/$target")
  [ "$target" = model_parser ] && seeds+=("$src/data")
  echo "== $target: $seconds s"
  touch "$build/$target.start"
  set +e
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/fuzz/sbrm_fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 -artifact_prefix="$crashes/" "$corpus" "${seeds[@]}" 2>&1 | tee "$build/$target.log" |
    grep -E "^(#[0-9]+.*(DONE|INITED)|==[0-9]+==ERROR|SUMMARY|Test unit written|artifact_prefix)"
  rc=${PIPESTATUS[0]}
  set -e
  slow=$(find "$crashes" -name 'slow-unit-*' -newer "$build/$target.start" | wc -l)
  if [ "$rc" -ne 0 ]; then
    echo "== $target: FAILED (exit $rc); crash inputs in $crashes, log $build/$target.log"
    status=1
  else
    echo "== $target: no crash in $seconds s (corpus $(ls "$corpus" | wc -l) inputs)"
  fi
  if [ "$slow" -gt 0 ]; then echo "== $target: $slow slow input(s) (slow-unit-*) in $crashes: worth a look"; fi
done
exit $status
