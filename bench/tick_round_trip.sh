#!/usr/bin/env bash
# Lockstep tick round trip (world -> robots -> world) for 1, 4 and 8 robot processes over DDS:
# binn-world measures, per tick, the time from publishing the tick to the last live robot's
# command (that includes each robot's planning), and writes median/p99 into summary.json.
# Robots are point robots on a 10 m room's circle, each crossing to the opposite side.
# Usage: bench/tick_round_trip.sh [BUILD_DIR]   (figures: docs/performance.md)
set -euo pipefail
build=${1:-build}
binn="$build/bin/binn"
[[ -x "$binn" ]] || { echo "tick_round_trip: $binn not built (run deploy/build.sh)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for n in 1 4 8; do
  scen="$work/circle-$n.yaml"
  python3 - "$n" > "$scen" <<'PY'
import math, sys
n = int(sys.argv[1])
print(f"name: circle-{n}\nworld: {{width: 10, height: 10, resolution: 0.25}}\ntime: {{dt: 0.05, max: 30}}\ntargets:")
pts = [(5 + 4 * math.cos(2 * math.pi * i / n + 0.3), 5 + 4 * math.sin(2 * math.pi * i / n + 0.3)) for i in range(n)]
for i, (x, y) in enumerate(pts):
    print(f"  - {{id: t{i}, at: [{10 - x:.2f}, {10 - y:.2f}]}}")
print("robots:")
for i, (x, y) in enumerate(pts):
    print(f"  - {{id: r{i}, radius: 0.25, start: [{x:.2f}, {y:.2f}], target: t{i}, speed: 1.0}}")
PY
  "$binn" launch "$scen" --domain 61 --out "$work/run-$n" > "$work/log-$n" 2>&1 || true
  python3 - "$n" "$work/run-$n/summary.json" <<'PY'
import json, sys
n, path = sys.argv[1], sys.argv[2]
j = json.load(open(path))
r = j["round_trip_ms"]
print(f"{n} robot(s): tick round trip median {r['median']:.2f} ms, p99 {r['p99']:.2f} ms over {r['ticks']} ticks "
      f"({'success' if j['success'] else j['detail']})")
PY
done
