#!/usr/bin/env bash
# sanitize.sh [BUILD_DIR]: builds everything with AddressSanitizer and UndefinedBehaviorSanitizer
# (TAUT_SANITIZE; no benchmarks, no Python module) and runs the whole test suite under them. Any
# report fails the run: the sanitizers stop the program at the first error.
# TAUT_WERROR=ON makes compiler warnings errors (what .ci/run does).
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build-asan}"
# -O1 with line tables: readable reports, and a build a good deal faster than -O3 with full debug
# information, so that CI can afford it.
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DTAUT_SANITIZE=ON \
  -DTAUT_BUILD_BENCH=OFF -DTAUT_BUILD_PYTHON=OFF -DTAUT_WERROR="${TAUT_WERROR:-OFF}" >/dev/null
cmake --build "$dir" -j "$(nproc)"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
(cd "$dir" && ctest --output-on-failure -j "$(nproc)")
