#!/usr/bin/env bash
# The Debian package (issue 16, docs/install.md): `cpack -G DEB` in the build folder makes
# binn_VERSION_ARCH.deb installing into /usr, with the executables, profiles, scenarios, units
# and docs, and Depends taken from the executables' libraries (Fast DDS, Box2D, …).
# Usage: deb_check.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$build/packages"
(cd "$build" && cpack -G DEB >"$build/cpack.log" 2>&1) || { cat "$build/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls "$build"/packages/binn_*.deb 2>/dev/null | head -1)
[[ -n $deb ]] || { cat "$build/cpack.log"; fail "no binn_*.deb in $build/packages"; }
files=$(dpkg-deb -c "$deb")
for f in ./usr/bin/binn ./usr/bin/binn-world ./usr/bin/binn-robot ./usr/share/binn/dds/binn-local.xml \
         ./usr/share/binn/scenarios/swap.yaml ./usr/lib/systemd/system/binn-robot@.service ./usr/share/doc/binn/deploy.md \
         ./usr/lib/cmake/binn/binnConfig.cmake; do
  grep -q " $f\$" <<<"$files" || fail "$f not in $(basename "$deb")"
done
info=$(dpkg-deb -I "$deb")
depends=$(sed -n 's/^ Depends: //p' <<<"$info")
for lib in libfastrtps libbox2d libspdlog libyaml-cpp libssl3; do  # libssl3: DDS Security (binn security)
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib: $depends"
done
unit=$(dpkg-deb --fsys-tarfile "$deb" | tar -xO ./usr/lib/systemd/system/binn-robot@.service)
grep -q "^ExecStart=/usr/bin/binn-robot " <<<"$unit" || fail "the packaged unit does not start /usr/bin/binn-robot"
echo "$(basename "$deb"): $(wc -l <<<"$files") entries; Depends: $depends"
