#!/usr/bin/env bash
# run.sh BUILD_DIR [CMAKE_ARGS...]: installs the built taut into a temporary prefix, moves that
# prefix elsewhere (the package must be relocatable), then configures (with CMAKE_ARGS), builds
# and runs the consumer project against the moved copy, as a downstream user would.
set -euo pipefail
build="$(cd "$1" && pwd)"
shift
here="$(cd "$(dirname "$0")" && pwd)"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/taut-consumer.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
# What the package holds: the library, the public headers, the program and the CMake files; not
# the baselines nor the viewer's server.
test -x "$tmp/prefix/bin/taut"
for private in include/taut/baselines include/taut/io/server.hpp include/taut/io/server_http.hpp \
               include/taut/viewer; do
  if [ -e "$tmp/prefix/$private" ]; then echo "consumer: $private is installed"; exit 1; fi
done
# Relocatable: no installed CMake file names the prefix it was installed to, the exported target
# names no absolute path (dependencies are imported targets found again by tautConfig.cmake), and
# the copy works once the original is gone.
if grep -rl "$tmp/prefix" "$tmp/prefix" --include='*.cmake'; then
  echo "consumer: the CMake files above name the install prefix"; exit 1
fi
if grep -rE 'INTERFACE_[A-Z_]+ "(/|[^"]*;/)' "$tmp/prefix" --include='tautTargets*.cmake'; then
  echo "consumer: the exported target above names an absolute path"; exit 1
fi
mv "$tmp/prefix" "$tmp/moved"
"$tmp/moved/bin/taut" --version
gen=()
command -v ninja >/dev/null && gen=(-G Ninja)
cmake -S "$here" -B "$tmp/build" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/moved" "$@" >/dev/null
cmake --build "$tmp/build" -j 2 >/dev/null
"$tmp/build/consumer"
