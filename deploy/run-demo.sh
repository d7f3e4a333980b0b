#!/usr/bin/env bash
# The main job: set up, build, and run the thesis' fig. 4.6 — four robot processes and a Box2D
# world over DDS (on this host only), each robot treating the others as moving obstacles — in
# real time, with its live view (binn view: the URL it prints, open in a browser; it stays
# BINN_VIEW_LINGER s, default 30, after the run; BINN_VIEW_PORT, default 8765, 0: any free one),
# writing the run folder out/fig4_6 (summary.json: trajectories, collisions; trajectories.png
# and the robots' landscape snapshots, whose paths it prints). Then the
# offline planner across the Boston map, with a picture of the path in out/plan.png.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/deploy/build.sh" >/dev/null
mkdir -p "$root/out"
"$root/build/bin/binn" launch "$root/world/scenarios/fig4_6_four_robots.yaml" \
  --domain "${BINN_DOMAIN:-0}" --out "$root/out/fig4_6" --force --real-time 1 \
  --view "${BINN_VIEW_PORT:-8765}" --view-linger "${BINN_VIEW_LINGER:-30}"
"$root/build/bin/binn" plan "$root/bench/data/movingai/Boston_2_256.map" \
  --start 254,4 --goal 74,247 --png "$root/out/plan.png"
