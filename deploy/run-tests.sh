#!/usr/bin/env bash
# Set up, build with warnings as errors, and run the whole test suite (ctest label unit,
# which includes the reach checks over every shipped MovingAI scenario).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/deploy/build.sh" -DBINN_WERROR=ON
cd "$root/build"
ctest -L unit -j"$(nproc)" --output-on-failure "$@"
