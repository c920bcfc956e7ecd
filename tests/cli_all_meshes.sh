#!/bin/sh
# cli_all_meshes.sh: every mesh in ../shared/meshes (not bad/) end to end with the default
# atlas (issue 8): `osdm info` covers every face and reports a singular area, `osdm eval`
# evaluates points of the first and last faces, `osdm tessellate` is a manifold surface
# with the input's Euler characteristic and, for open inputs, boundary loops made of
# closed curves (every boundary vertex on exactly two boundary edges), and `osdm compare`
# runs on the small open and genus-0 ones (where the build has it), on face.off also with
# --control fit (spline_control "fit", 99th percentile of |H| below half the Greville one).
# Then the single cone of genus >= 2 with --atlas cone (eight.off: one singular point of
# angle 6 pi; fertility.off: one of 14 pi, every face evaluable, singular area <= 1 %).
# Arguments: $1 the osdm program, $2 the shared meshes directory, $3 the source directory.
OSDM=$1
MESHES=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/osdm_cli_all.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT

# the JSON number of key $1 in file $2 (first occurrence)
num() { tr -d ' \t\n' <"$2" | sed -n "s/.*\"$1\":\([-0-9.e+]*\).*/\1/p"; }

# manifold check of an OBJ: prints "chi boundary_edges", fails on an edge in more than two
# triangles or a boundary vertex not on exactly two boundary edges
surface() {
    awk '
    /^v / { nv++ }
    /^f / { split($2, a, "/"); split($3, b, "/"); split($4, c, "/"); nf++; edge(a[1], b[1]); edge(b[1], c[1]); edge(c[1], a[1]) }
    function edge(x, y) { k = (x < y) ? x " " y : y " " x; e[k]++ }
    END { ne = 0; nb = 0
          for (k in e) { ne++; if (e[k] > 2) { print "edge in " e[k] " triangles"; exit 1 }
                         if (e[k] == 1) { nb++; split(k, p, " "); deg[p[1]]++; deg[p[2]]++ } }
          for (v in deg) if (deg[v] != 2) { print "boundary vertex on " deg[v] " boundary edges"; exit 1 }
          print nv - ne + nf, nb }' "$1"
}

for M in "$MESHES"/*.off "$MESHES"/*.obj; do
    name=$(basename "$M")
    "$OSDM" info "$M" --json --no-timings >"$T/info" 2>"$T/err" || fail "info $name: $(cat "$T/err")"
    faces=$(num faces "$T/info")
    patches=$(num patches "$T/info")
    chi=$(num euler_characteristic "$T/info")
    loops=$(num boundary_loops "$T/info")
    area=$(num singular_area_fraction "$T/info")
    [ "$patches" = "$faces" ] || fail "info $name: $patches patches for $faces faces"
    [ -n "$area" ] || fail "info $name: no singular_area_fraction"
    echo "$name: $faces faces, all evaluable; singular area $area"

    printf '0 0.2 0.3\n0 0 0\n%d 0.5 0.25\n' $((faces - 1)) >"$T/coords"
    "$OSDM" eval "$M" --coords "$T/coords" >"$T/eval" 2>"$T/err" || fail "eval $name: $(cat "$T/err")"
    [ "$(wc -l <"$T/eval")" -eq 3 ] || fail "eval $name: 3 lines expected"
    grep -qi 'nan\|inf' "$T/eval" && fail "eval $name: non-finite output"

    "$OSDM" tessellate "$M" --rate 2 -o "$T/t.obj" 2>"$T/err" || fail "tessellate $name: $(cat "$T/err")"
    s=$(surface "$T/t.obj") || fail "tessellate $name: $s"
    set -- $s
    [ "$1" = "$chi" ] || fail "tessellate $name: Euler characteristic $1, the input's $chi"
    if [ "$loops" = 0 ]; then
        [ "$2" -eq 0 ] || fail "tessellate $name: $2 boundary edges on a closed input"
    else
        [ "$2" -gt 0 ] || fail "tessellate $name: no boundary for $loops boundary loops"
    fi
done

# (builds without OpenSubdiv / Embree have no compare)
"$OSDM" compare "$MESHES/face.off" --json --samples 10 --rate 1 --no-bench >/dev/null 2>"$T/err"
grep -q 'not supported in this build' "$T/err" && compare_names="" || compare_names="face.off eight.hole.off decimated-knight.off"
for name in $compare_names; do
    "$OSDM" compare "$MESHES/$name" --json --samples 2000 --rate 2 --no-bench >"$T/cmp" 2>"$T/err" ||
        fail "compare $name: $(cat "$T/err")"
    h=$(num hausdorff_spline_loop "$T/cmp")
    awk -v h="$h" 'BEGIN { exit !(h > 0 && h < 0.05) }' || fail "compare $name: Hausdorff spline-Loop $h"
done
# fitted control points through the compare (face.off: a disk, so they apply): a fairer spline
if [ -n "$compare_names" ]; then
    for k in greville fit; do
        "$OSDM" compare "$MESHES/face.off" --control $k --json --samples 2000 --rate 2 --no-bench >"$T/c_$k" 2>"$T/err" ||
            fail "compare face.off --control $k: $(cat "$T/err")"
        tr -d ' \t\n' <"$T/c_$k" | grep -q "\"spline_control\":\"$k\"" || fail "compare --control $k: spline_control"
    done
    pg=$(num abs_mean_curvature_p99_sampled_spline "$T/c_greville")
    pf=$(num abs_mean_curvature_p99_sampled_spline "$T/c_fit")
    awk -v g="$pg" -v f="$pf" 'BEGIN { exit !(f > 0 && f < 0.5 * g) }' ||
        fail "compare face.off: p99 |H| fitted $pf, Greville $pg: fitted below half expected"
    "$OSDM" compare "$MESHES/face.off" --control smooth --json >/dev/null 2>&1 && fail "compare --control smooth accepted"
fi

# genus >= 2 on the cone-metric atlas: one cone of angle 2 pi (2g - 1)
"$OSDM" info "$MESHES/eight.off" --atlas cone --json --no-timings >"$T/info" 2>"$T/err" || fail "eight --atlas cone: $(cat "$T/err")"
tr -d ' \t\n' <"$T/info" | grep -q '"singular_points":\[{"vertex":[0-9]*,"order":2,"cone_angle":18.849555921538' ||
    fail "eight --atlas cone: one singular point of order 2, angle 6 pi expected"
err=$(num cone_angle_error "$T/info")
awk -v e="$err" 'BEGIN { exit !(e < 1e-8) }' || fail "eight --atlas cone: cone angle error $err"
[ "$(num patches "$T/info")" = "$(num faces "$T/info")" ] || fail "eight --atlas cone: faces not evaluable"
# fertility.off (genus 4): one cone of 14 pi, exactly one singular point, every face evaluable,
# a singular area of at most 1 % (its build checks the spline continuous within 3 rings of the cone)
"$OSDM" info "$MESHES/fertility.off" --atlas cone --json --no-timings >"$T/info" 2>"$T/err" ||
    fail "fertility --atlas cone: $(cat "$T/err")"
tr -d ' \t\n' <"$T/info" |
    grep -q '"singular_points":\[{"vertex":[0-9]*,"order":6,"cone_angle":43.98229715[0-9]*,"component":0,"position":\[[^]]*\]}\]' ||
    fail "fertility --atlas cone: one singular point of order 6, angle 14 pi expected"
err=$(num cone_angle_error "$T/info")
awk -v e="$err" 'BEGIN { exit !(e < 1e-8) }' || fail "fertility --atlas cone: cone angle error $err"
[ "$(num patches "$T/info")" = "$(num faces "$T/info")" ] || fail "fertility --atlas cone: faces not evaluable"
area=$(num singular_area_fraction "$T/info")
awk -v a="$area" 'BEGIN { exit !(a > 0 && a <= 0.01) }' || fail "fertility --atlas cone: singular area $area"
exit 0
