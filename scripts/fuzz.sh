#!/usr/bin/env bash
# fuzz.sh [SECONDS] [TARGET...]: builds the libFuzzer targets (fuzz/, clang with ASan and UBSan,
# in build-fuzz/) and runs each for SECONDS (default 60) on a copy of its seed corpus, one at a
# time (the machine is shared). A crash, a leak, a sanitizer report, a unit slower than 10 s or
# one over 2 GB fails the run; the input is left in build-fuzz/artifacts/TARGET/ - make it a
# regression test (tests/fuzz_regressions/TARGET/, replayed by test_fuzz_replay) and fix the bug.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_map fuzz_scenario fuzz_graph_file fuzz_answer
                                     fuzz_ros_yaml fuzz_image fuzz_graph_diff fuzz_graph_update
                                     fuzz_server fuzz_trajectory)
dir=build-fuzz
CC=clang CXX=clang++ cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DTAUT_BUILD_FUZZ=ON -DTAUT_BUILD_TESTS=OFF -DTAUT_BUILD_BENCH=OFF -DTAUT_BUILD_EXAMPLES=OFF \
  -DTAUT_BUILD_PYTHON=OFF >/dev/null
cmake --build "$dir" -j "$(nproc)" --target fuzz_all
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
failed=()
for t in "${targets[@]}"; do
  work="$dir/corpus/$t"  # grows between runs; the committed seeds stay as they are
  art="$dir/artifacts/$t"
  mkdir -p "$work" "$art"
  echo "== $t: ${seconds}s"
  if "$dir/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$art/" "$work" "fuzz/corpus/$t" >"$dir/$t.log" 2>&1; then
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$dir/$t.log" | tr '\n' ' '
    echo
  else
    tail -n 40 "$dir/$t.log"
    echo "== $t FAILED: see $dir/$t.log and $art/"
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzzing found problems in: ${failed[*]}"
  exit 1
fi
echo "fuzzing: no problem in ${#targets[@]} targets, ${seconds}s each"
