#!/usr/bin/env bash
# The engine alone (issue 16, docs/install.md): -DBINN_SERVICE=OFF configures without any of
# the service's dependencies (Fast DDS, Box2D, spdlog, yaml-cpp, cairo, httplib), builds and
# installs binn::lattice and binn::control only, and a downstream find_package(binn) project
# builds and runs against that prefix.
# Usage: engine_only_check.sh SOURCE_DIR
set -euo pipefail
src=$(cd "$1" && pwd)
work=$(mktemp -d /tmp/binn-engine-check.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
log=$work/log
cmake -S "$src" -B "$work/build" -G Ninja -DBINN_SERVICE=OFF -DBINN_BUILD_TESTS=OFF >"$log" 2>&1 || { cat "$log"; fail "configure"; }
for dep in fastrtps fastcdr box2d spdlog yaml-cpp CAIRO HTTPLIB CLI11; do
  if grep -qi "^${dep}[_A-Za-z]*:" "$work/build/CMakeCache.txt"; then fail "the engine-only configure looked for $dep"; fi
done
cmake --build "$work/build" >>"$log" 2>&1 || { tail -30 "$log"; fail "build"; }
cmake --install "$work/build" --prefix "$work/prefix" >>"$log" 2>&1 || { cat "$log"; fail "install"; }
[[ ! -e $work/prefix/bin ]] || fail "the engine-only install has executables: $(ls "$work/prefix/bin")"
[[ -e $work/prefix/lib/libbinn_lattice.a && -e $work/prefix/lib/libbinn_control.a ]] || fail "libraries not installed"
cmake -S "$src/tests/downstream" -B "$work/ds" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >>"$log" 2>&1 || { cat "$log"; fail "downstream configure"; }
cmake --build "$work/ds" >>"$log" 2>&1 || { tail -30 "$log"; fail "downstream build"; }
out=$("$work/ds/downstream") || fail "downstream exited $?: $out"
[[ $out == reached\ * ]] || fail "downstream: $out"
echo "engine only: no service dependency looked for, installed, downstream: $out"
