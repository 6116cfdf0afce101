#!/usr/bin/env bash
# format.sh [--check]: formats every C++ file git tracks with .clang-format, or with --check
# lists what differs and fails (CI, .ci/run). The style depends on clang-format's version: 14.
set -euo pipefail
cd "$(dirname "$0")/.."
cf=""
for c in clang-format-14 clang-format; do
  if command -v "$c" >/dev/null && "$c" --version | grep -q "version 14\."; then
    cf="$c"
    break
  fi
done
if [ -z "$cf" ]; then
  echo "format: clang-format 14 is needed (apt-get install clang-format-14)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
if [ "${1:-}" = --check ]; then
  "$cf" --dry-run --Werror "${files[@]}"
  echo "format: ${#files[@]} files as .clang-format wants them"
else
  "$cf" -i "${files[@]}"
fi
