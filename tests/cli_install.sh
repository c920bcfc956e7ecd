#!/bin/sh
# cli_install.sh: `cmake --install` the build into a temporary prefix, then build and
# run a separate CMake project against it with find_package(OsdManifold CONFIG).
set -e
osdm=$1 src=$3
build=$(cd "$(dirname "$osdm")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src/tests/install_consumer" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
    -DCMAKE_EXE_LINKER_FLAGS="${OSDM_CONSUMER_FLAGS:-}" >/dev/null
cmake --build "$tmp/build" >/dev/null
"$tmp/build/consumer_c"
"$tmp/build/consumer_cxx" "$src/data/eight.off"
test -f "$tmp/prefix/include/osdm/osdm_spline.h"
test -f "$tmp/prefix/include/osd_manifold/meshFile.h"
echo "install: ok"
