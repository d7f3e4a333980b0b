#!/usr/bin/env bash
# Installs missing packages, configures and builds binn into ./build (Release, warnings as
# errors when BINN_WERROR=ON is passed). Extra arguments go to the CMake configure step.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/deploy/install-deps.sh"
cmake -S "$root" -B "$root/build" -G Ninja "$@" >/dev/null
cmake --build "$root/build" -j"$(nproc)"
