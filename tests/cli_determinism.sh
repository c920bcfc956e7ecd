#!/bin/sh
# cli_determinism.sh: the same input gives byte-identical output from run to run and for
# any --threads (1, 2, 4): `osdm info --json --no-timings` (--no-timings leaves out the
# "timings" object, stage seconds, the one part of info that is not meant to repeat),
# `osdm eval` (3 points on every face that does not touch a singular point: inside, on
# an edge, at a corner) and `osdm tessellate` (the OBJ written, or the failure: exit
# status and message) on data/torus.off and data/eight.off (genus 2).
# Arguments: $1 the osdm program, $2 the shared meshes directory, $3 the source directory.
OSDM=$1
SRC=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/osdm_cli_determinism.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT

# same FILE...: all files byte-identical to the first
same() {
    first=$1
    shift
    for f in "$@"; do
        cmp -s "$first" "$f" || fail "$(basename "$f") differs from $(basename "$first"): $(cmp "$first" "$f")"
    done
}

for name in torus eight; do
    M="$SRC/data/$name.off"
    [ -f "$M" ] || fail "missing $M"

    # --- info: timings present by default, absent with --no-timings; the rest identical
    "$OSDM" info "$M" --json >"$T/info_timed" || fail "info $name"
    grep -q '"timings"' "$T/info_timed" || fail "info $name: no timings by default"
    for t in 1 2 4; do
        "$OSDM" info "$M" --json --no-timings --threads "$t" >"$T/info.$t" || fail "info $name --threads $t"
    done
    grep -q '"timings"' "$T/info.1" && fail "info $name --no-timings: timings still there"
    grep -q '"control_points"' "$T/info.1" || fail "info $name: no spline figures"
    same "$T/info.1" "$T/info.2" "$T/info.4"

    # --- eval: every face without a singular corner (the singular points' vertex ids from info)
    tr -d ' \t\n' <"$T/info.1" | grep -o '"vertex":[0-9]*' | cut -d: -f2 >"$T/singular"
    awk -v sing="$(tr '\n' ' ' <"$T/singular")" '
         BEGIN { n = split(sing, a, " "); for (i = 1; i <= n; i++) s[a[i]] = 1 }
         /^#/ || NF == 0 { next }
         hdr == 0 { hdr = 1; next }                   # OFF
         hdr == 1 { nv = $1; nf = $2; hdr = 2; next } # counts
         nv > 0 { nv--; next }                        # vertices
         { if ($1 != 3) { print "not a triangle mesh" > "/dev/stderr"; exit 1 }
           if (!($2 in s) && !($3 in s) && !($4 in s))
               printf "%d 0.2 0.3\n%d 0.5 0\n%d 0 0\n", f, f, f
           f++ }' "$M" >"$T/coords" || fail "coords for $name"
    [ -s "$T/coords" ] || fail "no coordinates for $name"
    for t in 1 2 4; do
        "$OSDM" eval "$M" --coords "$T/coords" --threads "$t" >"$T/eval.$t" 2>"$T/eval_err" ||
            fail "eval $name --threads $t: $(cat "$T/eval_err")"
    done
    [ "$(wc -l <"$T/eval.1")" -eq "$(wc -l <"$T/coords")" ] || fail "eval $name: one line per point expected"
    same "$T/eval.1" "$T/eval.2" "$T/eval.4"

    # --- tessellate: the same file, or the same failure
    for t in 1 2 4; do
        "$OSDM" tessellate "$M" --rate 3 --threads "$t" -o "$T/tess.$t.obj" >"$T/tess.$t.out" 2>"$T/tess.$t.err"
        echo "exit $?" >>"$T/tess.$t.err"
        [ -f "$T/tess.$t.obj" ] || echo "no file" >"$T/tess.$t.obj"
    done
    same "$T/tess.1.err" "$T/tess.2.err" "$T/tess.4.err"
    same "$T/tess.1.out" "$T/tess.2.out" "$T/tess.4.out"
    same "$T/tess.1.obj" "$T/tess.2.obj" "$T/tess.4.obj"
    [ "$name" = torus ] && { grep -q '^exit 0$' "$T/tess.1.err" || fail "tessellate torus: $(cat "$T/tess.1.err")"; }
    echo "$name: info, eval ($(wc -l <"$T/coords") points), tessellate ($(head -1 "$T/tess.1.err")) identical for --threads 1, 2, 4"
done
exit 0
