#!/bin/sh
# README's main-job command: installs what is missing, builds osdm if needed and runs
# it on the bundled default mesh.
set -e
cd "$(dirname "$0")/.."
tools/setup.sh
if [ ! -x build/tools/osdm ] || [ -n "$(find core osd_manifold tools compare -newer build/tools/osdm -type f 2>/dev/null | head -n 1)" ]; then
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build build -j"$(nproc 2>/dev/null || echo 2)" --target osdm >/dev/null
fi
exec build/tools/osdm demo "$@"
