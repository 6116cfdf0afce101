#!/usr/bin/env bash
# pip_install_test.sh [VENV]: what a Python user does: `pip install .` of this repository into a
# new virtual environment over Debian's python3 (numpy and pytest from Debian; --no-index: pip
# downloads nothing), then the Python suite and the examples run against the installed package.
# The suite compares answers with the taut program: TAUT_CLI (default build/taut) must exist.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
venv="$(realpath -m "${1:-build-venv}")"
rm -rf "$venv" build-pip
/usr/bin/python3 -m venv --system-site-packages "$venv"
"$venv/bin/python" -m pip install -q --no-build-isolation --no-index "$root"
# From elsewhere, so that nothing in the source tree can be imported instead.
(cd /tmp && "$venv/bin/python" -c '
import os, sys, taut
assert os.path.realpath(taut.__file__).startswith(os.path.realpath(sys.prefix)), taut.__file__
print("pip install: taut", taut.__version__, "from", os.path.dirname(taut.__file__))')
TAUT_CLI="${TAUT_CLI:-$root/build/taut}" TAUT_SOURCE_DIR="$root" \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider "$root/python/tests"
"$venv/bin/python" examples/paths.py >/dev/null
"$venv/bin/python" examples/ros_metres.py >/dev/null
echo "pip install: the suite and the examples pass against the installed package"
