#!/usr/bin/env bash
# test.sh: sets up, builds and runs every test (the README's test command).
# TAUT_WERROR=ON makes compiler warnings errors (what .ci/run does).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh build -DTAUT_WERROR="${TAUT_WERROR:-OFF}"  # ON in CI (.ci/run)
(cd build && ctest --output-on-failure -j "$(nproc)")
