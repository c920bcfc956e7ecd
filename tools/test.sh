#!/bin/sh
# README's test command: installs what is missing, builds osd_manifold and runs the
# whole suite three times: Release with warnings as errors, ASan + UBSan, and a build
# without OpenSubdiv, Embree and OpenMesh (core alone).
set -e
cd "$(dirname "$0")/.."
tools/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
run() {
    dir=$1; shift
    cmake -S . -B "$dir" -DOSDM_WERROR=ON "$@" >/dev/null
    cmake --build "$dir" -j"$jobs"
    ctest --test-dir "$dir" --output-on-failure -j"$jobs"
}
run build -DCMAKE_BUILD_TYPE=Release
run build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOSDM_SANITIZE=ON
run build-minimal -DCMAKE_BUILD_TYPE=Release -DOSDM_WITH_OPENSUBDIV=OFF -DOSDM_WITH_EMBREE=OFF -DOSDM_WITH_OPENMESH=OFF
