#!/usr/bin/env bash
# binn across real separate "hosts" (issue 16, deploy/README.md "Across hosts"): three network
# namespaces joined by veth pairs to a bridge in a fourth, addresses only inside them, each
# host with its own /dev/shm (so no shared-memory shortcut). The world runs on host 1, both
# robots of swap.yaml on host 2, `binn echo binn/world/summary` on host 3 (server: with an
# observer there that the world waits for before tick 0, --observers 1).
#   multicast: every process with the shipped binn-multihost.xml (multicast discovery)
#   server:    a real `fastdds discovery` server on host 1, every process with a copy of
#              binn-discovery-server.xml pointing at it and whitelisting its host's address
#   netem:     multicast again with 100 ms delay and 10 % loss on every host's link, where the
#              kernel has netem (else skipped, exit 77)
#   secure:    multicast with DDS Security: `binn security init` on the "operator's machine",
#              each host given the CA certificate, governance, permissions and only its own
#              identities (no CA key): the world's on host 1, r1's and r2's on host 2, the
#              observer's on host 3 (through BINN_SECURITY); a plain `binn echo binn/clock` on
#              host 3 gets no sample
# Usage: multihost_check.sh BIN_DIR SCENARIO MODE TEST_NUMBER   (domain: $BINN_TEST_DOMAIN_BASE + N)
set -euo pipefail
bin=$(cd "$1" && pwd) scenario=$2 mode=$3
domain=$(( ${BINN_TEST_DOMAIN_BASE:-0} + $4 ))
share=$bin/../share/binn/dds
fail() { echo "FAIL: $*"; exit 1; }
skip() { echo "skipped: $*"; exit 77; }
[[ $(id -u) == 0 ]] || skip "needs root for network namespaces"
command -v ip >/dev/null || skip "ip (iproute2) not found"
tag=bn$$ work=$(mktemp -d /tmp/binn-multihost.XXXXXX)
sw=$tag-sw hosts=("$tag-h1" "$tag-h2" "$tag-h3")
net=10.$((200 + RANDOM % 50)).$((RANDOM % 250))  # exists only inside the namespaces
pids=()
cleanup() {
  # Every process of every namespace (`fastdds discovery` is a wrapper: its server is a child).
  for n in "${hosts[@]}"; do ip netns pids "$n" 2>/dev/null | xargs -r kill 2>/dev/null || true; done
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  for n in "${hosts[@]}"; do ip netns pids "$n" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true; done  # any left
  for n in "${hosts[@]}" "$sw"; do ip netns del "$n" 2>/dev/null || true; done
  if [[ -n ${BINN_KEEP:-} ]]; then echo "kept: $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
ip netns add "$sw" 2>/dev/null || skip "network namespaces not permitted here"
ip -n "$sw" link add name br0 type bridge || skip "no bridge device in this kernel"
ip -n "$sw" link set br0 type bridge mcast_snooping 0 2>/dev/null || true  # multicast to every port
ip -n "$sw" link set br0 up
for i in 1 2 3; do
  h=${hosts[i - 1]}
  ip netns add "$h"
  ip link add name "$tag-v$i" netns "$h" type veth peer name "$tag-p$i" netns "$sw" || skip "no veth pairs in this kernel"
  ip -n "$sw" link set "$tag-p$i" master br0 up
  ip -n "$h" link set lo up
  ip -n "$h" addr add "$net.$i/24" dev "$tag-v$i"
  ip -n "$h" link set "$tag-v$i" up
  ip -n "$h" route add 224.0.0.0/4 dev "$tag-v$i"
  if [[ $mode == netem ]]; then
    tc -n "$h" qdisc add dev "$tag-v$i" root netem delay 100ms loss 10% 2>/dev/null ||
      skip "this kernel has no netem (tc qdisc netem: unknown qdisc kind); the lossy multi-host run was not tried"
  fi
done
# The profile file each host uses.
profile() {  # host number
  case $mode in
    multicast|netem|secure) echo "$share/binn-multihost.xml" ;;
    server)  # the server's address in its RemoteServer entry, the host's own everywhere else
      # as deploy/README.md says: the server's address, the host's own added to the whitelist
      # (127.0.0.1 kept) and in the unicast locators
      awk -v s="$net.1" -v h="$net.$1" '
        /<interfaceWhiteList>/ {w = 1}
        /<RemoteServer/ {r = 1}
        { if (w) { print; if ($0 ~ /<address>127\.0\.0\.1<\/address>/) { l = $0; sub(/127\.0\.0\.1/, h, l); print l } }
          else { gsub(/127\.0\.0\.1/, r ? s : h); print } }
        /<\/interfaceWhiteList>/ {w = 0}
        /<\/RemoteServer>/ {r = 0}' "$share/binn-discovery-server.xml" >"$work/ds-$1.xml"
      echo "$work/ds-$1.xml" ;;
    *) fail "mode '$mode': expected multicast, server, netem or secure" ;;
  esac
}
# Runs a command on host N with its own /dev/shm (`ip netns exec` gives it a mount namespace).
on_host() {  # N command...
  local n=$1; shift
  ip netns exec "${hosts[n - 1]}" sh -c 'mount -t tmpfs binn-shm /dev/shm && exec "$@"' _ "$@"
}
p1=$(profile 1) p2=$(profile 2) p3=$(profile 3)
# secure: each host's credentials folder, as an operator hands them out (deploy/README.md).
env1=() env2=() env3=()
if [[ $mode == secure ]]; then
  "$bin/binn" security init "$work/operator" --scenario "$scenario" 2>"$work/init.log" || { cat "$work/init.log"; fail "binn security init"; }
  for i in 1 2 3; do
    mkdir -p "$work/sec-$i/ca"
    cp "$work/operator/ca/ca.pem" "$work/sec-$i/ca/"
    cp "$work/operator/governance.p7s" "$work/operator/permissions.p7s" "$work/sec-$i/"
  done
  cp -a "$work/operator/world" "$work/sec-1/"
  cp -a "$work/operator/robot.r1" "$work/operator/robot.r2" "$work/sec-2/"
  cp -a "$work/operator/observer" "$work/sec-3/"
  env1=(env "BINN_SECURITY=$work/sec-1") env2=(env "BINN_SECURITY=$work/sec-2") env3=(env "BINN_SECURITY=$work/sec-3")
  # A plain participant on host 3, listening from before the run to after it.
  on_host 3 "$bin/binn" echo binn/clock --domain "$domain" --profile "$p3" --count 1 --timeout 15 >"$work/plain.json" 2>"$work/plain.log" &
  plain_pid=$!
  pids+=($plain_pid)
fi
if [[ $mode == server ]]; then
  on_host 1 fastdds discovery -i 0 -l "$net.1" -p 11811 >"$work/server.log" 2>&1 &
  pids+=($!)
fi
on_host 3 "${env3[@]}" "$bin/binn" echo binn/world/summary --domain "$domain" --profile "$p3" --count 1 --timeout 240 >"$work/echo.json" 2>"$work/echo.log" &
echo_pid=$!
pids+=($echo_pid)
# server: an observer on host 3 that the world waits for (--observers 1: readers of binn/clock,
# binn/world/robot_pose and binn/world/obstacles matched, tick 0 acknowledged, before the run
# goes on), so that the run cannot end before host 3 has joined: through the discovery server, on
# a busy machine, that once took longer than the run, and host 3 missed the summary. (Not with
# security: three more authenticating participants once kept a robot from being ready in time.)
world_opts=()
if [[ $mode == server ]]; then
  on_host 3 "$bin/binn" echo binn/clock --domain "$domain" --profile "$p3" --count 1 --timeout 240 >"$work/clock.json" 2>"$work/clock.log" &
  clock_pid=$!
  pids+=($clock_pid)
  for t in binn/world/robot_pose binn/world/obstacles; do
    on_host 3 "$bin/binn" echo "$t" --domain "$domain" --profile "$p3" --count 0 --timeout 240 >/dev/null 2>>"$work/observer.log" &
    pids+=($!)
  done
  world_opts=(--observers 1)
fi
on_host 2 "${env2[@]}" sh -c '"$1" "$2" --id r1 --domain "$3" --profile "$4" & "$1" "$2" --id r2 --domain "$3" --profile "$4" & wait' _ \
  "$bin/binn-robot" "$scenario" "$domain" "$p2" >"$work/robots.log" 2>&1 &
pids+=($!)
rc=0
on_host 1 "${env1[@]}" timeout 240 "$bin/binn-world" "$scenario" --domain "$domain" --profile "$p1" --out "$work/run" "${world_opts[@]}" >"$work/world.log" 2>&1 || rc=$?
show() { for f in world robots echo clock server; do [[ -s $work/$f.log ]] && { echo "--- $f.log"; tail -20 "$work/$f.log"; }; done; }
[[ $rc == 0 ]] || { show; fail "binn-world on host 1 exited $rc ($mode)"; }
grep -q '"success": true' "$work/run/summary.json" || { show; fail "the run's summary is not a success"; }
if [[ $mode == server ]]; then
  erc=0
  wait "$clock_pid" || erc=$?
  # Host 3 acknowledged tick 0 before the run went on (the world says so); the
  # echo itself may print a later tick: binn/clock is keep-last 1, and tick 0 can be replaced in
  # its reader before the echo takes it (CI once printed tick 2).
  [[ $erc == 0 ]] && grep -q '"tick":' "$work/clock.json" || { show; cat "$work/clock.json"; fail "binn echo binn/clock on host 3 exited $erc without a tick"; }
  grep -q "tick 0 acknowledged by every reader, the 1 observer(s) included" "$work/world.log" || { show; fail "the world did not see host 3's observer acknowledge tick 0"; }
fi
erc=0
wait "$echo_pid" || erc=$?
[[ $erc == 0 ]] || { show; fail "binn echo binn/world/summary on host 3 exited $erc"; }
grep -q '"success":true' "$work/echo.json" || { show; cat "$work/echo.json"; fail "host 3 did not see the successful summary"; }
# Across hosts without security every executable says so; with it, none does.
warning="reaches other hosts and DDS Security is off"
if [[ $mode == secure ]]; then
  ! grep -q "$warning" "$work/world.log" "$work/robots.log" || { show; fail "a secure process warned that security is off"; }
else
  grep -q "$warning" "$work/world.log" || { show; fail "binn-world did not warn that its profile reaches other hosts without security"; }
fi
if [[ $mode == secure ]]; then
  prc=0
  wait "$plain_pid" || prc=$?
  [[ $prc == 1 && ! -s $work/plain.json ]] || { show; cat "$work/plain.log"; fail "a plain binn echo on host 3 got a tick of the secure run (exit $prc)"; }
  grep -q "world: DDS Security: joining as world with the credentials in $work/sec-1" "$work/world.log" || { show; fail "the world did not join securely"; }
  [[ $(grep -c "DDS Security: joining as robot.r[12] with the credentials in $work/sec-2" "$work/robots.log") == 2 ]] || { show; fail "the robots did not join securely"; }
  echo "secure: world, robots and observer joined with their hosts' own credentials; a plain binn echo binn/clock on host 3 got nothing in 15 s (exit 1)"
fi
echo "$mode: world on $net.1, robots r1 r2 on $net.2, binn echo on $net.3: success, and host 3 printed the summary"
