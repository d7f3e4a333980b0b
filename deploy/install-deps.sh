#!/usr/bin/env bash
# Installs exactly the Debian 12 packages binn needs that are not installed yet.
# Idempotent; prints nothing when nothing is missing. Needs root (or sudo) only
# when something is missing.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # middleware (Fast DDS 2.9, its code generator and tools)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # maths, physics, logging
  libeigen3-dev libbox2d-dev libspdlog-dev libfmt-dev
  # configuration, command line, JSON, pictures
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libcairo2-dev
  # binn view (HTTP server), its browser test (Chromium, driven by playwright-core from npm)
  libcpp-httplib-dev chromium
  # tests and benchmarks (qemu-user: the portable build on emulated older CPUs; binutils: objdump)
  libgtest-dev libgmock-dev libbenchmark-dev qemu-user binutils
  # the multi-host tests' network namespaces, veth pairs, bridge and netem (ip, tc)
  iproute2
  # the Debian package (cpack -G DEB: dpkg-shlibdeps finds its Depends; file tells it the ELF files)
  dpkg-dev file
  # DDS Security: binn security init and its checks (OpenSSL)
  openssl libssl-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
# The browser test's driver, pinned by tests/browser/package-lock.json (no browser download:
# it drives Debian's /usr/bin/chromium).
browser_js() {
  local dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/browser"
  [ -d "$dir/node_modules/playwright-core" ] && return 0
  if ! command -v npm >/dev/null; then  # Node.js and npm: from Debian where the machine has none
    echo "binn: installing nodejs npm" >&2
    local sudo_cmd=()
    [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
  fi
  echo "binn: installing the browser test's playwright-core (npm ci in tests/browser)" >&2
  (cd "$dir" && npm ci --no-audit --no-fund --silent >/dev/null)
}
if [ ${#missing[@]} -eq 0 ]; then
  browser_js
  exit 0
fi

echo "binn: installing missing packages: ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "binn: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq >/dev/null
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
browser_js
