#!/bin/sh
# cli_saved.sh: saved splines on the command line. `osdm build MESH -o FILE` writes a file
# that eval, tessellate and info take instead of the mesh (told by its first bytes, whatever
# its name), with byte-identical output (info and tessellate: all but the line naming the
# input), eight.off's (fill patches, from the saved fill coefficients) too; re-building a
# saved file gives the same bytes; options that shape the spline must agree with the saved
# ones; a corrupted (in any section, the last one, PTBL, included), truncated (within PTBL
# as well) or wrong-version (4; 2, the format before DOMN; 1, before PTBL) file fails with exit status
# 2 and one line on stderr.
# Arguments: $1 the osdm program, $2 the shared meshes directory, $3 the source directory.
OSDM=$1
MESHES=$2
SRC=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/osdm_cli_saved.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT

# expect CODE CMD...: run CMD, check its exit status
expect() {
    want=$1
    shift
    "$@" >"$T/out" 2>"$T/err"
    got=$?
    [ "$got" -eq "$want" ] || fail "'$*' exited $got, expected $want: $(cat "$T/err")"
}
# refused FILE WORDS: every command refuses FILE with exit 2 and one line on stderr containing WORDS
refused() {
    for cmd in "eval --coords $T/coords" "tessellate --rate 1 -o $T/r.obj" "info"; do
        set -- $cmd
        c=$1
        shift
        expect 2 "$OSDM" "$c" "$F" "$@"
        [ "$(wc -l <"$T/err")" -eq 1 ] || fail "$c on $W: one line on stderr expected: $(cat "$T/err")"
        grep -q "$W" "$T/err" || fail "$c on $W: message lacks '$W': $(cat "$T/err")"
        [ ! -s "$T/out" ] || fail "$c on $W: no output expected"
    done
}
# same A B: the two files are identical
same() { cmp -s "$1" "$2" || fail "$3: outputs differ"; }
# replace FILE OFFSET OCTAL: writes FILE with the byte at OFFSET replaced to $T/bad
replace() {
    head -c "$2" "$1" >"$T/bad"
    printf "\\$3" >>"$T/bad"
    tail -c +$(($2 + 2)) "$1" >>"$T/bad"
}

# A small torus of revolution (16 x 8 quads, two triangles each) as OBJ.
awk 'BEGIN { nu = 16; nv = 8; R = 2; r = 0.7; pi = atan2(0, -1)
    for (i = 0; i < nu; i++) for (j = 0; j < nv; j++) {
        a = 2 * pi * i / nu; b = 2 * pi * j / nv
        printf "v %.12g %.12g %.12g\n", (R + r * cos(b)) * cos(a), (R + r * cos(b)) * sin(a), r * sin(b) }
    for (i = 0; i < nu; i++) for (j = 0; j < nv; j++) {
        i1 = (i + 1) % nu; j1 = (j + 1) % nv
        A = i * nv + j + 1; B = i1 * nv + j + 1; C = i1 * nv + j1 + 1; D = i * nv + j1 + 1
        printf "f %d %d %d\nf %d %d %d\n", A, B, C, A, C, D } }' >"$T/torus.obj"
# coords FACES N: N deterministic points 'face u v' over faces [0, FACES), corners and edges included
coords() {
    awk -v nf="$1" -v n="$2" 'BEGIN { s = 12345
        for (i = 0; i < n; i++) {
            s = (s * 1103515245 + 12345) % 2147483648; f = s % nf
            s = (s * 1103515245 + 12345) % 2147483648; u = (s % 1000) / 1000
            s = (s * 1103515245 + 12345) % 2147483648; v = (s % 1000) / 1000 * (1 - u)
            if (i % 10 == 0) { u = 0; v = 0 } else if (i % 10 == 1) { v = 1 - u }
            printf "%d %.6f %.6f\n", f, u, v } }'
}

# --- build, then every command on the saved file as on the mesh
expect 0 "$OSDM" build "$T/torus.obj" -o "$T/torus.spline"
[ "$(head -c 8 "$T/torus.spline")" = "OSDM-SPL" ] || fail "build: the file does not start with the magic"
grep -q 'bytes' "$T/out" || fail "build: summary line: $(cat "$T/out")"
coords 256 300 >"$T/coords"
expect 0 "$OSDM" eval "$T/torus.obj" --coords "$T/coords"
mv "$T/out" "$T/eval.mesh"
expect 0 "$OSDM" eval "$T/torus.spline" --coords "$T/coords"
same "$T/out" "$T/eval.mesh" "eval torus"
expect 0 "$OSDM" eval "$T/torus.spline" --coords "$T/coords" --threads 1 --degree 3 --knot-fraction 0.2
same "$T/out" "$T/eval.mesh" "eval torus --threads 1"
for fmt in obj ply; do
    expect 0 "$OSDM" tessellate "$T/torus.obj" --rate 3 -o "$T/mesh.$fmt"
    expect 0 "$OSDM" tessellate "$T/torus.spline" --rate 3 -o "$T/saved.$fmt"
    # the header comment names the input: the rest must be identical
    grep -v 'osdm tessellate' "$T/mesh.$fmt" >"$T/mesh.body"
    grep -v 'osdm tessellate' "$T/saved.$fmt" >"$T/saved.body"
    [ "$(grep -c 'osdm tessellate' "$T/saved.$fmt")" -eq 1 ] || fail "tessellate $fmt: header comment"
    same "$T/mesh.body" "$T/saved.body" "tessellate $fmt"
done
expect 0 "$OSDM" info "$T/torus.obj"
sed 1d "$T/out" >"$T/info.mesh"
expect 0 "$OSDM" info "$T/torus.spline"
head -1 "$T/out" | grep -q "^mesh: $T/torus.spline" || fail "info: first line names the input"
sed 1d "$T/out" >"$T/info.saved"
same "$T/info.mesh" "$T/info.saved" "info"
expect 0 "$OSDM" info "$T/torus.obj" --json --no-timings
grep -v '"mesh":' "$T/out" >"$T/info.mesh"
expect 0 "$OSDM" info "$T/torus.spline" --json --no-timings
grep -v '"mesh":' "$T/out" >"$T/info.saved"
same "$T/info.mesh" "$T/info.saved" "info --json"

# genus 2 with singular points (fill patches rebuilt by the load); its info figures are
# compared by test_spline_io
E="$SRC/data/eight.off"
if [ -f "$E" ]; then
    expect 0 "$OSDM" build "$E" -o "$T/eight.osdm"
    coords 1536 200 >"$T/coords8"
    expect 0 "$OSDM" eval "$E" --coords "$T/coords8"
    mv "$T/out" "$T/eval.mesh"
    expect 0 "$OSDM" eval "$T/eight.osdm" --coords "$T/coords8"
    same "$T/out" "$T/eval.mesh" "eval eight.off"
    # a tessellation crosses every fill patch (fill, blend band, spline)
    expect 0 "$OSDM" tessellate "$E" --rate 4 -o "$T/mesh8.obj"
    expect 0 "$OSDM" tessellate "$T/eight.osdm" --rate 4 -o "$T/saved8.obj"
    grep -v 'osdm tessellate' "$T/mesh8.obj" >"$T/mesh.body"
    grep -v 'osdm tessellate' "$T/saved8.obj" >"$T/saved.body"
    same "$T/mesh.body" "$T/saved.body" "tessellate eight.off"
    expect 0 "$OSDM" tessellate "$T/eight.osdm" --rate 4 --threads 1 -o "$T/saved8.obj"
    grep -v 'osdm tessellate' "$T/saved8.obj" >"$T/saved.body"
    same "$T/mesh.body" "$T/saved.body" "tessellate eight.off --threads 1"
    # building from the saved file saves the same bytes
    expect 0 "$OSDM" build "$T/eight.osdm" -o "$T/eight2.osdm"
    same "$T/eight.osdm" "$T/eight2.osdm" "build from a saved spline"
fi

# --- options that shape the spline must agree with the saved ones
expect 1 "$OSDM" eval "$T/torus.spline" --coords "$T/coords" --degree 2
[ "$(wc -l <"$T/err")" -eq 1 ] && grep -q 'saved spline (degree 3' "$T/err" || fail "--degree 2: $(cat "$T/err")"
expect 1 "$OSDM" info "$T/torus.spline" --knot-fraction 0.1
expect 1 "$OSDM" info "$T/torus.spline" --control greville
grep -q -- '--control greville does not apply' "$T/err" || fail "--control greville on a fitted file: $(cat "$T/err")"
# Greville control points (the default is fit): saved and loaded alike (the kind in OPTS), and a
# different surface
expect 0 "$OSDM" build "$T/torus.obj" --control greville -o "$T/torusgv.spline"
expect 0 "$OSDM" eval "$T/torusgv.spline" --coords "$T/coords"
mv "$T/out" "$T/evalgv.saved"
expect 0 "$OSDM" eval "$T/torus.obj" --control greville --coords "$T/coords"
same "$T/out" "$T/evalgv.saved" "eval --control greville, saved against built"
cmp -s "$T/out" "$T/eval.mesh" && fail "--control greville gives the fitted surface"
expect 0 "$OSDM" info "$T/torusgv.spline" --json --control greville
grep -q '"control_kind":[[:space:]]*"greville"' "$T/out" || fail "info of a Greville file: control_kind"
expect 0 "$OSDM" info "$T/torus.spline" --json
grep -q '"control_kind":[[:space:]]*"fit"' "$T/out" || fail "info of a default file: control_kind"
expect 1 "$OSDM" info "$T/torus.obj" --control smooth
expect 0 "$OSDM" build "$T/torus.obj" --degree 2 -o "$T/torus2.spline"
expect 0 "$OSDM" eval "$T/torus2.spline" --coords "$T/coords"
mv "$T/out" "$T/eval2.saved"
expect 0 "$OSDM" eval "$T/torus.obj" --degree 2 --coords "$T/coords"
same "$T/out" "$T/eval2.saved" "eval --degree 2"
expect 1 "$OSDM" build "$T/torus.obj"
expect 2 "$OSDM" build "$T/torus.obj" -o "$T/no/such/dir.osdm"

# --- corrupted, truncated, wrong version: exit 2, one line
size=$(wc -c <"$T/torus.spline")
F="$T/bad"
W="checksum"
replace "$T/torus.spline" $((size / 2)) 125
cmp -s "$T/bad" "$T/torus.spline" && replace "$T/torus.spline" $((size / 2)) 126
[ "$(wc -c <"$T/bad")" -eq "$size" ] || fail "replace: size"
refused
head -c $((size - 1000)) "$T/torus.spline" >"$T/bad"
W="truncated"
refused
head -c 20 "$T/torus.spline" >"$T/bad"
refused
# the patch-table section is the last: its chart records end the file (the torus has no fills)
replace "$T/torus.spline" $((size - 3)) 1
W="checksum"
refused
head -c $((size - 40)) "$T/torus.spline" >"$T/bad"
W="truncated"
refused
replace "$T/torus.spline" 8 4
W="format version 4"
refused
replace "$T/torus.spline" 8 2
W="format version 2: this build reads version 3"
refused
replace "$T/torus.spline" 8 1
W="format version 1: this build reads version 3"
refused
exit 0
