#!/bin/sh
# cli_compare_atlas_pair.sh: `osdm compare --cone-vs-holomorphic` (issue 8). On eight.off
# (genus 2) both splines are built: the holomorphic atlas with 2 singular points of angle
# 4 pi, the cone atlas with exactly one of angle 6 pi (to 1e-8); the two surfaces differ
# (Hausdorff distance between them well above zero, below 0.005 of the diagonal), the
# singular areas and the curvature near the singular points are reported, the report has
# its section and both renders. fertility.off (genus 4): both sides measured, the cone atlas
# with exactly one cone of 14 pi, every face evaluable on both, the surfaces close (Hausdorff
# below 0.01 of the diagonal). A mesh with boundary is refused (exit 2). Small sizes throughout.
# Builds without OpenSubdiv / Embree have no compare: nothing to check there.
# Arguments: $1 the osdm program, $2 the shared meshes directory, $3 the source directory.
OSDM=$1
MESHES=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/osdm_cli_pair.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT

# the JSON value (number, null, or string without its quotes) of key $1 in file $2
val() { sed -n "s/^ *\"$1\": //p" "$2" | sed 's/,$//; s/^"//; s/"$//'; }
# check AWK-CONDITION MESSAGE: the condition on x (set with -v x=...) must hold
check() { awk -v x="$1" "BEGIN { exit !($2) }" || fail "$3 (got '$1')"; }

SMALL="--json --samples 2000 --rate 2 --no-bench --edge-points 2"
"$OSDM" compare "$MESHES/eight.off" --cone-vs-holomorphic $SMALL >"$T/e.json" 2>"$T/err"
rc=$?
if grep -q 'not supported in this build' "$T/err"; then
    echo "compare is not in this build: nothing to check"
    exit 0
fi
[ "$rc" -eq 0 ] || fail "eight.off: exit $rc: $(cat "$T/err")"
J=$T/e.json
[ "$(val atlas_pair_status "$J")" = ok ] || fail "eight.off: atlas_pair_status $(val atlas_pair_status "$J")"
check "$(val atlas_pair_built_holomorphic "$J")" 'x == 1' "eight.off: holomorphic spline built"
check "$(val atlas_pair_built_cone "$J")" 'x == 1' "eight.off: cone spline built"
check "$(val atlas_pair_singular_points_cone "$J")" 'x == 1' "eight.off: cone atlas: 1 singular point"
check "$(val atlas_pair_cone_angles_cone "$J")" 'x - 6 * atan2(0, -1) < 1e-8 && 6 * atan2(0, -1) - x < 1e-8' \
    "eight.off: cone angle 6 pi"
check "$(val atlas_pair_cone_angle_error_cone "$J")" 'x + 0 == x && x < 1e-8' "eight.off: the atlas realises the cone angle"
check "$(val atlas_pair_singular_points_holomorphic "$J")" 'x == 2' "eight.off: holomorphic atlas: 2 singular points"
for a in $(val atlas_pair_cone_angles_holomorphic "$J"); do
    check "$a" 'x - 4 * atan2(0, -1) < 1e-8 && 4 * atan2(0, -1) - x < 1e-8' "eight.off: holomorphic cone angle 4 pi"
done
# the surfaces differ (the same surface twice would give ~1e-16) but stay close: the
# holomorphic side's control points are fitted (tangent-plane fit), the cone side's Greville
# (a cone keeps them): RMS 1.2e-3 of the diagonal at these sizes (1.1e-4 with --control greville)
check "$(val atlas_pair_hausdorff "$J")" 'x > 5e-4 && x < 5e-3' "eight.off: Hausdorff holomorphic <-> cone / diag"
check "$(val atlas_pair_rms "$J")" 'x > 1e-5 && x < 3e-3' "eight.off: RMS holomorphic <-> cone / diag"
for k in holomorphic_to_cone_max cone_to_holomorphic_max; do
    check "$(val atlas_pair_$k "$J")" 'x > 0 && x < 5e-3' "eight.off: $k"
done
for s in holomorphic cone; do
    check "$(val atlas_pair_singular_area_fraction_$s "$J")" 'x > 0 && x < 0.05' "eight.off: singular area fraction ($s)"
    check "$(val atlas_pair_abs_mean_curvature_max_near_singular_$s "$J")" 'x > 0 && x < 1e4' "eight.off: max |H| near singular ($s)"
    check "$(val atlas_pair_abs_mean_curvature_p95_sampled_$s "$J")" 'x > 0 && x < 1e4' "eight.off: p95 |H| ($s)"
    check "$(val atlas_pair_near_singular_max_over_p95_$s "$J")" 'x > 0' "eight.off: max |H| near singular / p95 ($s)"
done

# the report: its section and both renders
"$OSDM" compare "$MESHES/eight.off" --cone-vs-holomorphic --samples 500 --rate 1 --no-bench --edge-points 1 \
    --report "$T/rep" >"$T/out" 2>"$T/err" || fail "eight.off --report: $(cat "$T/err")"
H=$T/rep/index.html
grep -q '<h2>Holomorphic atlas vs cone atlas' "$H" || fail "report: no atlas pair section"
for f in atlas_holomorphic.png atlas_cone.png atlas_distance.png; do
    [ -s "$T/rep/$f" ] || fail "report: $f not written"
    grep -q "src=\"$f\"" "$H" || fail "report: $f not referenced"
done
grep -q 'atlas pair (--cone-vs-holomorphic)' "$T/out" || fail "text table: no atlas pair rows"

# fertility.off (genus 4): both sides measured, the cone atlas with one cone of 14 pi
"$OSDM" compare "$MESHES/fertility.off" --cone-vs-holomorphic --json --samples 500 --rate 1 --no-bench \
    --edge-points 1 >"$T/f.json" 2>"$T/err"
rc=$?
J=$T/f.json
[ "$rc" -eq 0 ] || fail "fertility.off: exit $rc: $(cat "$T/err")"
[ "$(val atlas_pair_status "$J")" = ok ] || fail "fertility.off: atlas_pair_status $(val atlas_pair_status "$J")"
check "$(val atlas_pair_built_cone "$J")" 'x == 1' "fertility.off: cone spline built"
check "$(val atlas_pair_built_holomorphic "$J")" 'x == 1' "fertility.off: holomorphic spline built"
check "$(val atlas_pair_singular_points_cone "$J")" 'x == 1' "fertility.off: cone atlas: 1 singular point"
check "$(val atlas_pair_cone_angles_cone "$J")" 'x - 14 * atan2(0, -1) < 1e-8 && 14 * atan2(0, -1) - x < 1e-8' \
    "fertility.off: cone angle 14 pi"
check "$(val atlas_pair_cone_angle_error_cone "$J")" 'x + 0 == x && x < 1e-8' "fertility.off: the atlas realises the cone angle"
check "$(val atlas_pair_singular_points_holomorphic "$J")" 'x == 6' "fertility.off: holomorphic atlas: 6 singular points"
for s in holomorphic cone; do
    check "$(val atlas_pair_evaluable_faces_$s "$J")" 'x == 9000' "fertility.off: every face evaluable ($s)"
    check "$(val atlas_pair_normal_jump_max_$s "$J")" 'x + 0 == x && x < 1e-6' "fertility.off: normal jump ($s)"
done
check "$(val atlas_pair_singular_area_fraction_cone "$J")" 'x > 0 && x <= 0.01' "fertility.off: singular area (cone)"
check "$(val atlas_pair_singular_area_fraction_holomorphic "$J")" 'x > 0 && x < 0.05' "fertility.off: singular area (holomorphic)"
# about 2.6e-3 of the diagonal at these sizes (largest near the cone)
check "$(val atlas_pair_hausdorff "$J")" 'x > 1e-4 && x < 1e-2' "fertility.off: Hausdorff holomorphic <-> cone / diag"
check "$(val hausdorff_spline_loop "$J")" 'x > 0 && x < 0.05' "fertility.off: spline <-> Loop still measured"

# a mesh with boundary has no such pair: exit 2, one line
"$OSDM" compare "$MESHES/face.off" --cone-vs-holomorphic --json --samples 200 --rate 1 --no-bench --edge-points 1 \
    >"$T/b.json" 2>"$T/err"
rc=$?
[ "$rc" -eq 2 ] || fail "face.off: exit $rc, expected 2: $(cat "$T/err")"
grep -q 'atlas pair: needs a closed mesh of genus >= 1' "$T/err" || fail "face.off: stderr: $(cat "$T/err")"
[ "$(val atlas_pair_status "$T/b.json")" = topology ] || fail "face.off: atlas_pair_status"
# the option belongs to compare only
"$OSDM" bench "$MESHES/eight.off" --cone-vs-holomorphic >/dev/null 2>&1
[ $? -eq 1 ] || fail "bench --cone-vs-holomorphic: a usage error expected"
echo "ok"
