#!/bin/sh
# Installs the Debian packages osd_manifold builds against (DESIGN.md section 3), and
# valgrind (the valgrind_demo test) and time (/usr/bin/time -v: the peak memory figures
# of README.md, "Reliability"), and chromium (headless: the cli_report_chromium test opens
# the compare report).
# Idempotent: quiet and fast when everything is already present.
set -e
PKGS="cmake make gcc g++ pkg-config libsuitesparse-dev libosd-dev libembree-dev \
libopenmesh-dev libcmocka-dev libpng-dev libcjson-dev locales clang libclang-rt-14-dev libomp-14-dev \
valgrind time chromium"
missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "setup: installing$missing" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
$SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
