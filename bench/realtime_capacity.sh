#!/usr/bin/env bash
# Real-time capacity on this host (issue 21 target 4): with --real-time 1 (simulated time at
# the wall clock) the world publishes each tick when it is due and counts a tick "late" when a
# robot's command for it has not arrived by then (that robot's last command stands); a world
# that publishes a tick over half a tick after it was due slips its schedule (slipped ticks).
#  - k point robots on random-32-32-10 (the first k rows of its MovingAI .scen), k = 8 16 24 32;
#  - eight holonomic robots on 60 x 60 x 24 lattices (bench/scenarios/realtime_eight_holonomic_60.yaml);
# the world and every robot process on this host. Prints late ticks and the tick round trip
# (tick published -> every robot's command in; median, p99) per run; figures: docs/performance.md.
# Usage: bench/realtime_capacity.sh [BUILD_DIR] [OUT_DIR]   (BINN_DOMAIN: default 62)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build=${1:-$root/build}
out=${2:-$root/out/realtime}
binn="$build/bin/binn"
domain=${BINN_DOMAIN:-62}
[[ -x "$binn" ]] || { echo "realtime_capacity: $binn not built (run deploy/build.sh)" >&2; exit 2; }
mkdir -p "$out"
map="$root/bench/data/movingai/random-32-32-10.map"
for k in ${BINN_AGENTS:-8 16 24 32}; do
  "$binn" mapf "$map" "${map%.map}-random-1.scen" --agents "$k" --real-time 1 --domain "$domain" --out "$out/mapf" || true
done
"$binn" launch "$root/bench/scenarios/realtime_eight_holonomic_60.yaml" --real-time 1 --domain "$domain" \
  --out "$out/holonomic" --force --snapshot-every 0 > "$out/holonomic.log" 2>&1 || true
python3 - "$out/holonomic/summary.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
r = j["round_trip_ms"]
print(f"eight holonomic robots, 60x60x24: {j['late_ticks']} late tick(s) of {j['ticks']}, the schedule slipped "
      f"{j['slip_s']:.2f} s at {j['slipped_ticks']} tick(s), tick round trip median "
      f"{r['median']:.1f} ms, p99 {r['p99']:.1f} ms ({'success' if j['success'] else j['detail']})")
PY
