#!/bin/sh
# cli_spline.sh: the spline commands of osdm: info's spline keys, eval (output format,
# bad lines with their line number, exit codes), tessellate (watertight OBJ and PLY of a
# closed genus-1 input (a generated torus): every edge in exactly two triangles, Euler
# characteristic 0; eight.off watertight with its singular points filled; faces the spline
# does not cover fail with 3), bench --spline-only --json.
# Arguments: $1 the osdm program, $2 the shared meshes directory, $3 the source directory.
OSDM=$1
MESHES=$2
SRC=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/osdm_cli_spline.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT

# expect CODE CMD...: run CMD, check its exit status
expect() {
    want=$1
    shift
    "$@" >"$T/out" 2>"$T/err"
    got=$?
    [ "$got" -eq "$want" ] || fail "'$*' exited $got, expected $want: $(cat "$T/err")"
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

# Watertightness of an OBJ or PLY triangle mesh: every undirected edge in exactly two
# triangles; prints "V E F chi".
watertight() {
    awk '
    /^ply/ { ply = 1 }
    ply && /^element vertex/ { nv = $3 }
    ply && /^end_header/ { body = 1; left = nv; next }
    ply && body && left > 0 { left--; next }
    ply && body && left == 0 && NF == 4 { tri($2 + 1, $3 + 1, $4 + 1); next }
    !ply && /^v / { nv++ }
    !ply && /^f / { split($2, a, "/"); split($3, b, "/"); split($4, c, "/"); tri(a[1], b[1], c[1]) }
    function tri(x, y, z) { nf++; edge(x, y); edge(y, z); edge(z, x) }
    function edge(x, y) { k = (x < y) ? x " " y : y " " x; e[k]++ }
    END { ne = 0; bad = 0; for (k in e) { ne++; if (e[k] != 2) bad++ }
          if (bad) { print "bad edges: " bad; exit 1 }
          print nv, ne, nf, nv - ne + nf }' "$1"
}

# --- info: the spline keys
expect 0 "$OSDM" info "$T/torus.obj" --json
tr -d ' \t\n' <"$T/out" >"$T/info"
for kv in '"degree":3' '"control_points":1152' '"patches":256' '"fill_patches":0' '"knots":{"min_margin":' \
          '"violations":0' '"fraction":0.2'; do
    grep -q "$kv" "$T/info" || fail "info lacks $kv: $(cat "$T/info")"
done
expect 0 "$OSDM" info "$T/torus.obj" --json --degree 2
tr -d ' \t\n' <"$T/out" | grep -q '"control_points":512' || fail "info --degree 2: control points"
expect 1 "$OSDM" info "$T/torus.obj" --degree 5
expect 1 "$OSDM" info "$T/torus.obj" --knot-fraction 0.9

# --- eval
printf '0 0.2 0.3\n# a comment\n\n17 0 0\n255 0.5 0.5\n3 1 0\n' >"$T/coords"
expect 0 "$OSDM" eval "$T/torus.obj" --coords "$T/coords"
[ "$(wc -l <"$T/out")" -eq 4 ] || fail "eval: 4 lines expected, got $(wc -l <"$T/out")"
awk 'NF != 18 { exit 1 }' "$T/out" || fail "eval: 18 numbers per line expected"
# the same through stdin, and through 1 thread: identical
expect 0 "$OSDM" eval "$T/torus.obj" --coords - --threads 1 <"$T/coords"
cp "$T/out" "$T/out1"
expect 0 "$OSDM" eval "$T/torus.obj" --coords "$T/coords" --threads 2
cmp -s "$T/out" "$T/out1" || fail "eval: results depend on the thread count"
# vertex 0 is corner 0 of faces 0 and 1: the same point through either face
printf '0 0 0\n1 0 0\n' | "$OSDM" eval "$T/torus.obj" --coords - >"$T/p0" || fail "eval corner"
awk 'NR == 1 { x = $1; y = $2; z = $3 }
     NR == 2 { d = (x - $1) ^ 2 + (y - $2) ^ 2 + (z - $3) ^ 2; if (d > 1e-24 * (x * x + y * y + z * z)) exit 1 }' \
    "$T/p0" || fail "eval: a shared vertex differs through two faces: $(cat "$T/p0")"
# bad input: line number in the message, exit 2
printf '0 0.2 0.3\n1 0.2\n' >"$T/bad"
expect 2 "$OSDM" eval "$T/torus.obj" --coords "$T/bad"
grep -q ':2:' "$T/err" || fail "eval: the message should name line 2: $(cat "$T/err")"
[ ! -s "$T/out" ] || fail "eval: no output expected on bad input"
printf '0 0.2 0.3 7\n' | "$OSDM" eval "$T/torus.obj" --coords - >/dev/null 2>&1
[ $? -eq 2 ] || fail "eval: trailing garbage accepted"
printf '256 0.2 0.3\n' | "$OSDM" eval "$T/torus.obj" --coords - >/dev/null 2>&1
[ $? -eq 2 ] || fail "eval: face out of range accepted"
printf '1 0.7 0.7\n' | "$OSDM" eval "$T/torus.obj" --coords - >/dev/null 2>&1
[ $? -eq 2 ] || fail "eval: (u, v) outside the triangle accepted"
printf '1 nan 0.1\n' | "$OSDM" eval "$T/torus.obj" --coords - >/dev/null 2>&1
[ $? -eq 2 ] || fail "eval: NaN accepted"
expect 2 "$OSDM" eval "$T/torus.obj" --coords "$T/does-not-exist"
expect 1 "$OSDM" eval "$T/torus.obj"
expect 1 "$OSDM" eval --coords "$T/coords"
expect 1 "$OSDM" eval "$T/torus.obj" --coords "$T/coords" --frobnicate
# genus 0: no holomorphic atlas -> invalid input (topology); auto takes the cone metric and its pole
printf '0 0.2 0.3\n' >"$T/one"
expect 2 "$OSDM" eval "$SRC/tests/data/cube_quads.obj" --coords "$T/one" --atlas holomorphic
grep -q 'genus >= 1' "$T/err" || fail "eval on genus 0: message"
expect 0 "$OSDM" tessellate "$SRC/tests/data/cube_quads.obj" --rate 3 -o "$T/cube.obj"
w=$(watertight "$T/cube.obj") || fail "tessellate genus 0 (cube) not watertight: $w"
set -- $w
[ "$4" -eq 2 ] || fail "tessellate genus 0 (cube): Euler characteristic $4"

# --- tessellate: watertight OBJ and PLY of closed genus-1 inputs
expect 0 "$OSDM" tessellate "$T/torus.obj" --rate 3 -o "$T/t.obj"
w=$(watertight "$T/t.obj") || fail "tessellate OBJ not watertight: $w"
set -- $w
[ "$4" -eq 0 ] || fail "tessellate OBJ: Euler characteristic $4"
[ "$3" -eq $((256 * 9)) ] || fail "tessellate OBJ: $3 triangles, expected $((256 * 9))"
[ "$1" -eq $((128 + 384 * 2 + 256 * 1)) ] || fail "tessellate OBJ: $1 vertices"
[ "$(grep -c '^vn ' "$T/t.obj")" -eq "$1" ] || fail "tessellate OBJ: one normal per vertex expected"
expect 0 "$OSDM" tessellate "$T/torus.obj" --rate 1 --degree 2 -o "$T/t.ply"
head -1 "$T/t.ply" | grep -q '^ply' || fail "tessellate PLY header"
grep -q 'property float nx' "$T/t.ply" || fail "tessellate PLY: no normals"
w=$(watertight "$T/t.ply") || fail "tessellate PLY not watertight: $w"
set -- $w
[ "$4" -eq 0 ] && [ "$3" -eq 256 ] || fail "tessellate PLY: $w"
# genus 2: every face evaluable (singular disks filled): the tessellation is watertight, chi = -2
if [ -f "$MESHES/eight.off" ]; then
    # unrefined: the two cones' stars and their rings of faces, 48 fill patches
    expect 0 "$OSDM" info "$MESHES/eight.off" --json --refine-singular 0
    tr -d ' \t\n' <"$T/out" >"$T/info"
    grep -q '"fill_patches":48' "$T/info" || fail "info eight.off: fill patches: $(cat "$T/info")"
    a=$(sed -n 's/.*"singular_area_fraction":\([0-9.e-]*\).*/\1/p' "$T/info")
    awk -v a="$a" 'BEGIN { exit !(a > 0 && a < 0.025) }' || fail "info eight.off: singular_area_fraction $a"
    # the default refines the cones' stars twice: the fills lie in fewer input faces, under 1 % of the area
    expect 0 "$OSDM" info "$MESHES/eight.off" --json
    tr -d ' \t\n' <"$T/out" >"$T/info"
    f=$(sed -n 's/.*"fill_patches":\([0-9]*\).*/\1/p' "$T/info")
    [ "$f" -gt 0 ] && [ "$f" -lt 48 ] || fail "info eight.off (refined): $f fill patches"
    a=$(sed -n 's/.*"singular_area_fraction":\([0-9.e-]*\).*/\1/p' "$T/info")
    awk -v a="$a" 'BEGIN { exit !(a > 0 && a < 0.01) }' || fail "info eight.off (refined): singular_area_fraction $a"
    expect 0 "$OSDM" tessellate "$MESHES/eight.off" --rate 2 -o "$T/e.ply"
    w=$(watertight "$T/e.ply") || fail "tessellate eight.off not watertight: $w"
    set -- $w
    [ "$4" -eq -2 ] || fail "tessellate eight.off: Euler characteristic: $w"
fi
# faces the spline does not cover (a genus-0 second component next to the torus, holomorphic atlas) -> numerical
# failure, one line
awk '{ print } END { printf "v 9 0 0\nv 11 0 0\nv 10 1 0\nv 10 -1 0\nv 10 0 1\nv 10 0 -1\n" }' "$T/torus.obj" >"$T/mixed.obj"
nv=$(grep -c '^v ' "$T/torus.obj")
awk -v o="$nv" 'BEGIN { split("1 3 5 3 2 5 2 4 5 4 1 5 3 1 6 2 3 6 4 2 6 1 4 6", f, " ");
    for (i = 1; i <= 24; i += 3) printf "f %d %d %d\n", o + f[i], o + f[i + 1], o + f[i + 2] }' >>"$T/mixed.obj"
expect 3 "$OSDM" tessellate "$T/mixed.obj" --rate 1 -o "$T/h.obj" --atlas holomorphic
[ "$(wc -l <"$T/err")" -eq 1 ] || fail "tessellate mixed.obj: one-line error expected"
grep -q 'not evaluable' "$T/err" || fail "tessellate mixed.obj: message"
# and eval on such a face
face=$(sed -n 's/.*face \([0-9]*\) is not evaluable.*/\1/p' "$T/err")
printf '%s 0.3 0.3\n' "$face" >"$T/sing"
expect 3 "$OSDM" eval "$T/mixed.obj" --coords "$T/sing" --atlas holomorphic
[ "$(wc -l <"$T/err")" -eq 1 ] || fail "eval on a face not covered: one-line error expected"
expect 1 "$OSDM" tessellate "$T/torus.obj" --rate 2 -o "$T/t.stl"
expect 1 "$OSDM" tessellate "$T/torus.obj" -o "$T/t.obj"
expect 1 "$OSDM" tessellate "$T/torus.obj" --rate 0 -o "$T/t.obj"
expect 2 "$OSDM" tessellate "$SRC/tests/data/cube_quads.obj" --rate 2 -o "$T/c.obj" --atlas holomorphic

# --- bench, the spline alone: placeholder-free JSON with the figures
expect 0 "$OSDM" bench "$T/torus.obj" --spline-only --json --rate 1
tr -d ' \t\n' <"$T/out" >"$T/bench"
for k in eval_points_per_second_spline eval_points_per_second_spline_threads fast_path_share \
         construction_seconds_spline memory_bytes_per_patch '"timings":{'; do
    grep -q "$k" "$T/bench" || fail "bench lacks $k"
done
grep -q 'null' "$T/bench" && fail "bench JSON has a null"
expect 0 "$OSDM" bench "$T/torus.obj" --spline-only --rate 1
grep -q 'points/s' "$T/out" || fail "bench text output"
exit 0
