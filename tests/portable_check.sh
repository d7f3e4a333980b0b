#!/usr/bin/env bash
# The portable build on CPUs older than this one (issue 16, docs/portability.md): under
# qemu-user's emulated x86-64 CPUs — qemu64 (the x86-64 baseline: no AVX) and Haswell
# (x86-64-v3: AVX2, no AVX-512) — the executables pick that CPU's kernel level, plan the same
# paths as on this machine, and the kernel tests pass. A binary built with -march=native on
# an AVX-512 machine dies here with SIGILL.
# Usage: portable_check.sh BINN UNIT_TESTS MAP_DIR   (exit 77: no qemu-x86_64, skipped)
set -euo pipefail
binn=$1 unit=$2 maps=$3
if ! command -v qemu-x86_64 >/dev/null; then
  echo "skipped: qemu-x86_64 not found (Debian package qemu-user; deploy/install-deps.sh installs it)"
  exit 77
fi
fail() { echo "FAIL: $*"; exit 1; }
map=$maps/room-32-32-4.map
# One point and one holonomic (x, y, θ: the 3-D box kernel) query: the path and the number of
# iterations the landscape took to settle, which agree only if every level computes the same.
# The point query settles by the kernels' Jacobi iterations alone (--no-presolve): with the
# presolve (baseline code, not a kernel) it would take one kernel iteration, not 87.
plan() {  # CPU-or-empty, extra args...
  local cpu=$1; shift
  local run=()
  [[ -n $cpu ]] && run=(qemu-x86_64 -cpu "$cpu")
  "${run[@]}" "$binn" plan "$map" "$@" --json --quiet 2>/dev/null | grep -o '"iterations":[0-9]*\|"path":\[\[[^"]*\]\]' | tr '\n' ' '
}
point=(--start 21,14 --goal 9,0 --no-presolve)
holo=(--robot holonomic --footprint -0.4,-0.3,0.4,0.3 --headings 8 --start 21,14,0 --goal 9,1,4)
want_point=$(plan "" "${point[@]}")
want_holo=$(plan "" "${holo[@]}")
[[ -n $want_point && -n $want_holo ]] || fail "binn plan gave no path on this machine"
for cpu_level in qemu64:x86-64 Haswell:x86-64-v3; do
  cpu=${cpu_level%%:*} level=${cpu_level#*:}
  v=$(qemu-x86_64 -cpu "$cpu" "$binn" --version 2>/dev/null) || fail "binn --version on an emulated $cpu CPU exited $? (SIGILL is 132)"
  grep -q "kernels: $level (this CPU runs up to $level;" <<<"$v" || fail "on $cpu expected kernels $level, got: $v"
  [[ $(plan "$cpu" "${point[@]}") == "$want_point" ]] || fail "point plan on $cpu differs from this machine's"
  [[ $(plan "$cpu" "${holo[@]}") == "$want_holo" ]] || fail "holonomic plan on $cpu differs from this machine's"
  echo "$cpu: kernels $level, both plans identical to this machine's"
done
# The kernel tests on the v3-only CPU: its levels against the baseline, and x86-64-v4 refused.
qemu-x86_64 -cpu Haswell "$unit" --gtest_filter='Isa.*:Network.*' --gtest_brief=1 2>/dev/null | tail -3
echo "ok"
