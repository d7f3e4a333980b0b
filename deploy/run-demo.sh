#!/usr/bin/env bash
# The main job: set up, build, and plan across the shipped Boston map with `binn plan`,
# printing a summary and writing a picture of the path to out/plan.png.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/deploy/build.sh" >/dev/null
mkdir -p "$root/out"
"$root/build/services/tools/binn" plan "$root/bench/data/movingai/Boston_2_256.map" \
  --start 254,4 --goal 74,247 --png "$root/out/plan.png" "$@"
