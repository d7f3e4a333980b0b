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
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "binn: installing missing packages: ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "binn: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq >/dev/null
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
