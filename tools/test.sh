#!/bin/sh
# README's test command: installs what is missing, builds osd_manifold and runs the
# whole suite four times: Release with warnings as errors, ASan + UBSan, a build
# without OpenSubdiv, Embree and OpenMesh (core alone), and a clang build with the
# libFuzzer harnesses (tests/fuzz, bounded runs; without OpenSubdiv and Embree).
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
# -Wno-unknown-warning-option: tests/test_om_topology_crosscheck.cpp's gcc-only pragma.
run build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DOSDM_FUZZ=ON \
    -DOSDM_WITH_OPENSUBDIV=OFF -DOSDM_WITH_EMBREE=OFF -DCMAKE_CXX_FLAGS=-Wno-unknown-warning-option
