#!/usr/bin/env bash
# binn view in a real browser (ctest label browser): binn view on its own domain, a real-time
# run of fig. 4.6 (world + four robot processes), and Debian's headless Chromium loading the
# page (tests/browser/view_check.js): the four robots listed and drawn, the tick advancing,
# robot r2's landscape chosen (its colour bar gets decades), and in a screenshot each robot's
# colour where the page drew it. Chromium and playwright-core come from deploy/install-deps.sh.
# `view_test.sh … launch`: a lockstep swap run under `binn launch --view 0`, over in a second;
# the page, opened after its end while the view lingers, draws both robots where the run left
# them and shows the run's summary.
# `view_test.sh … replay`: a recorded lockstep run replayed (below).
# Usage: view_test.sh BINN ROOT DOMAIN OUT_DIR [live|launch|replay]
set -euo pipefail
binn=$1 root=$2 domain=$3 out=$4 mode=${5:-live}
rm -rf "$out" && mkdir -p "$out"
chromium=${BINN_CHROMIUM:-/usr/bin/chromium}
[ -x "$chromium" ] || { echo "view test: no Chromium at $chromium (deploy/install-deps.sh installs Debian's chromium)"; exit 1; }
[ -d "$root/tests/browser/node_modules/playwright-core" ] ||
  { echo "view test: no tests/browser/node_modules/playwright-core (deploy/install-deps.sh installs it with npm ci)"; exit 1; }
view_pid='' launch_pid=''
# The URL binn view prints in LOG once it listens (30 s at most; PID must stay alive).
view_url() {
  local log=$1 pid=$2 url=''
  for _ in $(seq 300); do
    url=$(grep -o 'http://[^ ]*' "$log" || true)
    [ -n "$url" ] && { echo "$url"; return 0; }
    kill -0 "$pid" 2>/dev/null || { echo "view test: binn view ended:" >&2; cat "$log" >&2; return 1; }
    sleep 0.1
  done
  echo "view test: binn view printed no URL:" >&2
  cat "$log" >&2
  return 1
}
if [ "$mode" = replay ]; then
  # A lockstep swap run recorded (binn launch --record), then replayed by binn view RUN_DIR:
  # seeking to tick 50 shows tick 50 with both robots at the recording's poses of that tick.
  "$binn" launch "$root/world/scenarios/swap.yaml" --domain "$domain" --out "$out/run" --record > "$out/launch.out" 2>&1 ||
    { echo "view test: the recorded run failed:"; cat "$out/launch.out"; exit 1; }
  "$binn" view "$out/run" --port 0 --duration 600 > "$out/view.out" 2>&1 &
  view_pid=$!
  trap '[ -n "$view_pid" ] && kill "$view_pid" 2>/dev/null; wait 2>/dev/null || true' EXIT
  url=$(view_url "$out/view.out" "$view_pid")
  node "$root/tests/browser/view_check.js" "$url" r1,r2 "$out/replay-tick50.png" --recording "$out/run/recording.jsonl" \
    --at-tick 50 | tee "$out/check.json"
  exit "${PIPESTATUS[0]}"
fi
if [ "$mode" = launch ]; then
  trap '[ -n "$launch_pid" ] && kill -INT "$launch_pid" 2>/dev/null; wait 2>/dev/null || true' EXIT
  "$binn" launch "$root/world/scenarios/swap.yaml" --domain "$domain" --out "$out/run" --view 0 --view-linger 300 \
    > "$out/launch.out" 2>&1 &
  launch_pid=$!
  url=''
  for _ in $(seq 600); do  # the launcher prints the URL once the view listens, then runs
    grep -q 'the live view stays at' "$out/launch.out" && url=$(grep -o 'http://[^ ]*' "$out/launch.out" | head -1) && break
    kill -0 "$launch_pid" 2>/dev/null || { echo "view test: binn launch ended:"; cat "$out/launch.out"; exit 1; }
    sleep 0.1
  done
  [ -n "$url" ] || { echo "view test: binn launch printed no view URL:"; cat "$out/launch.out"; exit 1; }
  node "$root/tests/browser/view_check.js" "$url" r1,r2 "$out/after-the-end.png" --summary 'run over: success' |
    tee "$out/check.json"
  exit "${PIPESTATUS[0]}"
fi
cleanup() {
  [ -n "$launch_pid" ] && kill -INT "$launch_pid" 2>/dev/null || true
  [ -n "$view_pid" ] && kill "$view_pid" 2>/dev/null || true
  wait 2>/dev/null || true
}
trap cleanup EXIT
"$binn" view --domain "$domain" --port 0 --duration 600 > "$out/view.out" 2>&1 &
view_pid=$!
url=$(view_url "$out/view.out" "$view_pid")  # once it listens (DDS readers made first)
# Real time at a quarter of the wall clock: the run lasts minutes, the page is checked in it.
"$binn" launch "$root/world/scenarios/fig4_6_four_robots.yaml" --real-time 0.25 --domain "$domain" --out "$out/run" \
  > "$out/launch.out" 2>&1 &
launch_pid=$!
node "$root/tests/browser/view_check.js" "$url" r1,r2,r3,r4 "$out/live.png" --advancing --landscape r2 | tee "$out/check.json"
exit "${PIPESTATUS[0]}"
