#!/bin/sh
# valgrind_demo.sh: `osdm demo --quick` (every step of the demo: spline, Loop surface,
# distances, smoothness, throughput, renders, HTML report) on a small generated torus
# (16 x 8 quads, 256 triangles) under `valgrind --leak-check=full --error-exitcode=1`:
# no invalid access, no use of uninitialised values, no leak (definite or possible; the
# only suppression, tests/valgrind.supp, is the thread-local storage of pooled runtime
# threads). Exit 77 (reported as skipped by CTest) when valgrind is not installed.
# Registered only in builds without sanitizers and with the comparison harness.
# Arguments: $1 the osdm program, $2 the shared meshes directory, $3 the source directory.
OSDM=$1
SRC=$3
command -v valgrind >/dev/null 2>&1 || { echo "valgrind not installed: skipped"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/osdm_valgrind.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT

awk 'BEGIN { nu = 16; nv = 8; R = 2; r = 0.7; pi = atan2(0, -1)
    for (i = 0; i < nu; i++) for (j = 0; j < nv; j++) {
        a = 2 * pi * i / nu; b = 2 * pi * j / nv
        printf "v %.12g %.12g %.12g\n", (R + r * cos(b)) * cos(a), (R + r * cos(b)) * sin(a), r * sin(b) }
    for (i = 0; i < nu; i++) for (j = 0; j < nv; j++) {
        i1 = (i + 1) % nu; j1 = (j + 1) % nv
        A = i * nv + j + 1; B = i1 * nv + j + 1; C = i1 * nv + j1 + 1; D = i * nv + j1 + 1
        printf "f %d %d %d\nf %d %d %d\n", A, B, C, A, C, D } }' >"$T/torus.obj"

# passive OpenMP waits: valgrind runs one thread at a time, spinning workers only cost time
OMP_WAIT_POLICY=passive valgrind --leak-check=full --error-exitcode=1 --suppressions="$SRC/tests/valgrind.supp" \
    --log-file="$T/valgrind.log" "$OSDM" demo --quick --threads 2 --mesh "$T/torus.obj" --out "$T/demo" >"$T/out" 2>"$T/err"
rc=$?
grep -E 'ERROR SUMMARY|definitely lost|indirectly lost|possibly lost' "$T/valgrind.log"
[ "$rc" -eq 0 ] || { cat "$T/valgrind.log" "$T/err" >&2; fail "valgrind osdm demo exited $rc"; }
grep -q 'ERROR SUMMARY: 0 errors' "$T/valgrind.log" || { cat "$T/valgrind.log" >&2; fail "valgrind reported errors"; }
[ -s "$T/demo/index.html" ] || fail "demo wrote no report"
exit 0
