#!/bin/sh
# cli_limits.sh: the read limits (--max-faces N, --max-vertices N; defaults 10^8 faces and
# 5 x 10^7 vertices, osdm_read_limits in the C API) refuse a file before anything of the
# announced size is allocated: an OFF and a PLY header announcing 10^9 faces (a few bytes
# of file) are refused with the limit in the message, also with the limit raised above
# 10^9 (the file cannot hold them); a small limit refuses a normal mesh (OFF, and OBJ,
# which announces nothing: refused when the count passes the limit); exit status 2; bad
# values of the options are usage errors (1).
# Arguments: $1 the osdm program, $2 the shared meshes directory, $3 the source directory.
OSDM=$1
SRC=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/osdm_cli_limits.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT

# expect CODE PATTERN CMD...: CMD exits CODE and its one-line error contains PATTERN
expect() {
    want=$1
    pat=$2
    shift 2
    "$@" >"$T/out" 2>"$T/err"
    got=$?
    [ "$got" -eq "$want" ] || fail "'$*' exited $got, expected $want: $(cat "$T/err")"
    [ -z "$pat" ] || grep -q -- "$pat" "$T/err" || fail "'$*': message lacks '$pat': $(cat "$T/err")"
    [ "$want" -eq 0 ] || [ "$(wc -l <"$T/err")" -eq 1 ] || fail "'$*': one-line error expected: $(cat "$T/err")"
}

printf 'OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >"$T/huge.off"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1000000000\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >"$T/huge.ply"
for cmd in info "eval --coords -" "tessellate --rate 1 -o $T/x.obj"; do
    # shellcheck disable=SC2086
    expect 2 'header announces 1000000000 faces, more than the read limit of 100000000' \
        "$OSDM" $cmd "$T/huge.off" </dev/null
done
# PLY is read through OpenMesh: a build without it refuses PLY files outright (checked too)
if "$OSDM" info "$T/huge.ply" 2>&1 | grep -q 'needs a build with OpenMesh'; then
    expect 2 'needs a build with OpenMesh' "$OSDM" info "$T/huge.ply"
else
    expect 2 'more than the read limit of 100000000' "$OSDM" info "$T/huge.ply"
    expect 2 'more than the read limit of 999' "$OSDM" info "$T/huge.ply" --max-faces 999
fi
# limit above the announced count: refused because the file cannot hold that many faces
expect 2 'header announces 3 vertices and 1000000000 faces: at least' \
    "$OSDM" info "$T/huge.off" --max-faces 1500000000

# a small limit refuses a normal mesh; the default and a large enough one accept it
expect 2 'header announces 2400 faces, more than the read limit of 2399' "$OSDM" info "$SRC/data/torus.off" --max-faces 2399
expect 2 'header announces 1200 vertices, more than the read limit of 1199' "$OSDM" info "$SRC/data/torus.off" --max-vertices 1199
expect 0 '' "$OSDM" info "$SRC/data/torus.off" --max-faces 2400 --max-vertices 1200
awk 'BEGIN { nu = 8; nv = 4; pi = atan2(0, -1)
    for (i = 0; i < nu; i++) for (j = 0; j < nv; j++) {
        a = 2 * pi * i / nu; b = 2 * pi * j / nv
        printf "v %.12g %.12g %.12g\n", (2 + 0.7 * cos(b)) * cos(a), (2 + 0.7 * cos(b)) * sin(a), 0.7 * sin(b) }
    for (i = 0; i < nu; i++) for (j = 0; j < nv; j++) {
        i1 = (i + 1) % nu; j1 = (j + 1) % nv
        printf "f %d %d %d %d\n", i * nv + j + 1, i1 * nv + j + 1, i1 * nv + j1 + 1, i * nv + j1 + 1 } }' >"$T/quads.obj"
expect 2 'more than 31 faces (the read limit)' "$OSDM" info "$T/quads.obj" --max-faces 31
expect 0 '' "$OSDM" info "$T/quads.obj" --max-faces 32

# usage errors
expect 1 'max-faces must be a positive integer' "$OSDM" info "$SRC/data/torus.off" --max-faces 0
expect 1 'max-faces must be a positive integer' "$OSDM" info "$SRC/data/torus.off" --max-faces 12x
expect 1 'max-vertices needs a value' "$OSDM" info "$SRC/data/torus.off" --max-vertices
"$OSDM" help | grep -q -- '--max-faces N' || fail "help lacks --max-faces"
exit 0
