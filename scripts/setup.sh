#!/usr/bin/env bash
# setup.sh: installs the Debian packages taut needs, only those that are missing.
set -euo pipefail
PKGS=(cmake ninja-build g++ clang clang-format-14 libgtest-dev libgmock-dev googletest libbenchmark-dev
      libcli11-dev nlohmann-json3-dev libyaml-cpp-dev libspng-dev
      pybind11-dev python3-dev python3-pytest python3-numpy libcpp-httplib-dev zlib1g-dev pkg-config
      libxxhash-dev
      python3-venv python3-pip python3-setuptools python3-wheel)
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
apt_updated=0
apt_install() {
  ((apt_updated)) || { $SUDO apt-get update -qq; apt_updated=1; }
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "$@"
}
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  apt_install "${missing[@]}"
fi

# The viewer's browser test (tests/e2e): Debian's chromium, Node.js with npm (the machine's own
# when it has one), and playwright-core from the lock file. The test skips, saying so, only when
# chromium could not be installed.
if [ ! -x /usr/bin/chromium ]; then
  echo "setup: installing chromium"
  apt_install chromium || echo "setup: warning: chromium could not be installed; the browser test will be skipped"
fi
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "setup: installing nodejs npm"
  apt_install nodejs npm
fi
e2e="$(cd "$(dirname "$0")/.." && pwd)/tests/e2e"
want=$(node -p "require('$e2e/package-lock.json').packages['node_modules/playwright-core'].version")
have=$(node -p "try { require('$e2e/node_modules/playwright-core/package.json').version } catch { '' }")
if [ "$want" != "$have" ]; then
  echo "setup: npm ci in tests/e2e (playwright-core $want)"
  (cd "$e2e" && npm ci --no-audit --no-fund --loglevel=error)
fi
