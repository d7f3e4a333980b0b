#!/usr/bin/env bash
# The installed package (issue 16, docs/install.md): `cmake --install` into a fresh prefix
# outside the source and build trees; the layout; no source or build path in the executables;
# then, in a mount namespace where the source and build trees are hidden under empty tmpfs
# mounts, the installed binn launches swap.yaml from another folder (profiles and binn-world /
# binn-robot found beside it); and a downstream CMake project builds and runs against the
# prefix with find_package(binn).
# Usage: install_check.sh BUILD_DIR SOURCE_DIR TEST_NUMBER  (domain: $BINN_TEST_DOMAIN_BASE + N)
set -euo pipefail
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
domain=$(( ${BINN_TEST_DOMAIN_BASE:-0} + $3 ))
work=$(mktemp -d /tmp/binn-install-check.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/binn bin/binn-world bin/binn-robot share/binn/dds/binn-local.xml share/binn/dds/binn-multihost.xml \
         share/binn/dds/binn-discovery-server.xml share/binn/scenarios/swap.yaml share/binn/movingai/room-32-32-4.map \
         share/binn/binn.env.example lib/systemd/system/binn-world@.service lib/systemd/system/binn-robot@.service \
         share/doc/binn/README.md share/doc/binn/deploy.md share/doc/binn/portability.md include/binn/lattice/network.hpp \
         include/binn/control/two_link.hpp lib/cmake/binn/binnConfig.cmake; do
  [[ -e $prefix/$f ]] || fail "$prefix/$f not installed"
done
for u in world robot; do
  grep -q "^ExecStart=$prefix/bin/binn-$u " "$prefix/lib/systemd/system/binn-$u@.service" ||
    fail "binn-$u@.service does not start $prefix/bin/binn-$u"
done
for e in binn binn-world binn-robot; do
  if grep -qaF "$src/" "$prefix/bin/$e"; then fail "$e holds the source path $src/: $(grep -aoF "$src/" "$prefix/bin/$e" | head -1)"; fi
done
echo "installed into $prefix: layout complete, no source or build path in the executables"

# The trees out of reach: empty tmpfs mounts over them in a private mount namespace.
if ! unshare -m true 2>/dev/null; then
  echo "skipped: unshare -m is not allowed here (needs root); the relocated run was not tried"
  exit 77
fi
mkdir -p "$work/elsewhere"
unshare -m bash -euo pipefail -c '
  build=$1 src=$2 prefix=$3 domain=$4 elsewhere=$5
  mount --make-rprivate / 2>/dev/null || true
  mount -t tmpfs binn-hidden "$build"
  mount -t tmpfs binn-hidden "$src"
  [[ ! -e $src/deploy/dds/binn-local.xml && ! -e $build/bin/binn-world ]] || { echo "FAIL: the trees are still visible"; exit 1; }
  cd "$elsewhere"
  env -u BINN_DDS_PROFILE -u BINN_WORLD_EXE -u BINN_ROBOT_EXE \
    "$prefix/bin/binn" launch "$prefix/share/binn/scenarios/swap.yaml" --domain "$domain" --out run >launch.log 2>&1 || {
      cat launch.log; echo "FAIL: the installed binn launch failed with the trees hidden"; exit 1; }
  grep -q "binn launch: success" launch.log || { cat launch.log; echo "FAIL: no success line"; exit 1; }
  grep -q "\"success\": *true" run/summary.json || { cat run/summary.json; echo "FAIL: summary not a success"; exit 1; }
  # And a secure run (binn launch --secure: the run'"'"'s own credentials, DDS Security).
  env -u BINN_DDS_PROFILE -u BINN_WORLD_EXE -u BINN_ROBOT_EXE -u BINN_SECURITY \
    "$prefix/bin/binn" launch "$prefix/share/binn/scenarios/swap.yaml" --domain "$domain" --secure --out secure-run >secure.log 2>&1 || {
      cat secure.log; echo "FAIL: the installed binn launch --secure failed"; exit 1; }
  grep -q "DDS Security: joining as world" secure.log || { cat secure.log; echo "FAIL: the world did not join securely"; exit 1; }
' _ "$build" "$src" "$prefix" "$domain" "$work/elsewhere"
echo "the installed binn launched swap.yaml from $work/elsewhere with the source and build trees hidden, plainly and with --secure: success"

# A downstream project against the prefix.
cmake -S "$src/tests/downstream" -B "$work/downstream" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >"$work/ds.log" 2>&1 ||
  { cat "$work/ds.log"; fail "configuring the downstream project"; }
cmake --build "$work/downstream" >>"$work/ds.log" 2>&1 || { cat "$work/ds.log"; fail "building the downstream project"; }
out=$("$work/downstream/downstream") || fail "the downstream program exited $?: $out"
[[ $out == reached\ * ]] || fail "downstream: $out"
echo "downstream find_package(binn): $out"
