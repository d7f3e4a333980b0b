#!/usr/bin/env bash
# Set up, build with warnings as errors, and run the whole test suite: every ctest label but
# bench (unit, claims, the reach checks over every shipped MovingAI scenario, dds).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/deploy/build.sh" -DBINN_WERROR=ON
cd "$root/build"
ctest -LE bench -j"$(nproc)" --output-on-failure "$@"
