#!/bin/sh
# cli_errors.sh: osdm's exit codes and one-line errors on bad usage and bad input
# (DESIGN section 6): 1 usage, 2 invalid input, never a signal.
osdm=$1 meshes=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
# expect CODE PATTERN ARGS...: exit status CODE, stderr one line matching PATTERN
expect() {
    code=$1 pattern=$2
    shift 2
    "$osdm" "$@" >"$tmp/out" 2>"$tmp/err"
    got=$?
    lines=$(wc -l <"$tmp/err")
    if [ "$got" -ne "$code" ] || ! grep -q -- "$pattern" "$tmp/err" || [ "$lines" -ne 1 ]; then
        echo "FAIL: osdm $* -> exit $got (want $code), stderr:"; cat "$tmp/err"
        fails=$((fails + 1))
    else
        echo "ok: osdm $* -> $got: $(cat "$tmp/err")"
    fi
}
"$osdm" >/dev/null 2>"$tmp/err"
[ $? -eq 1 ] && grep -q "usage: osdm" "$tmp/err" || { echo "FAIL: osdm without a command"; fails=$((fails + 1)); }
expect 1 "unknown command" bogus
expect 1 "no mesh given" info
expect 1 "unknown option" info "$meshes/eight.off" --frobnicate
expect 2 "osdm: error: .*No such file" info "$tmp/missing.obj"
expect 2 "osdm: error: " info "$tmp"
: >"$tmp/mesh.xyz"
expect 2 "osdm: error: .*extension" info "$tmp/mesh.xyz"
expect 2 "non-orientable" info "$meshes/bad/moebius.obj"
expect 2 "non-manifold vertex" info "$meshes/bad/hourglass_ico.obj"
expect 2 "non-manifold vertex" info "$meshes/bad/cow-pinched.obj"
expect 2 "holomorphic atlas needs a closed surface of genus >= 1" info --atlas holomorphic "$meshes/spot.obj"
printf 'OFF\n1000000000000 1 0\n0 0 0\n' >"$tmp/huge.off"
expect 2 "osdm: error: " info "$tmp/huge.off"
head -n 500 "$meshes/eight.off" >"$tmp/truncated.off"
expect 2 "truncated" info "$tmp/truncated.off"
head -c 3000 /dev/urandom >"$tmp/garbage.obj"
"$osdm" info "$tmp/garbage.obj" >/dev/null 2>&1
g=$?
if [ "$g" -ge 128 ] || [ "$g" -eq 0 ] && [ -s "$tmp/garbage.obj" ]; then
    # random bytes almost never form a valid mesh; a signal is always a failure
    if [ "$g" -ge 128 ]; then echo "FAIL: garbage input killed osdm ($g)"; fails=$((fails + 1)); fi
fi
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n' >"$tmp/range.obj"
expect 2 "out of range" info "$tmp/range.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n' >"$tmp/nan.obj"
expect 2 "non-finite" info "$tmp/nan.obj"
expect 1 "2 needed" info "$meshes/torus.off" --form-coefficients 1,0,3
expect 1 "form-coefficients" info "$meshes/torus.off" --form-coefficients 1,x
# Explicit coefficients select that form (info echoes them).
"$osdm" info "$meshes/torus.off" --json --form-coefficients 0.6,-0.8 >"$tmp/out" &&
    tr -d ' \t\n' <"$tmp/out" | grep -q '"coefficients":\[0.6,-0.8\]' || { echo "FAIL: explicit coefficients"; fails=$((fails + 1)); }
"$osdm" uv "$meshes/torus.off" -o "$tmp/uv.obj" --checker 8 --form-coefficients 1,0 &&
    [ "$(grep -c '^vt ' "$tmp/uv.obj")" -eq 7200 ] || { echo "FAIL: uv output"; fails=$((fails + 1)); }
# A valid mesh: the JSON carries the topology.
"$osdm" info "$meshes/eight.off" --json >"$tmp/out" || { echo "FAIL: info eight.off"; fails=$((fails + 1)); }
grep -q '"genus":[[:space:]]*2' "$tmp/out" || { echo "FAIL: genus of eight.off"; fails=$((fails + 1)); }
grep -q '"singular_order_sum":[[:space:]]*2' "$tmp/out" || { echo "FAIL: singular order sum of eight.off"; fails=$((fails + 1)); }
echo "$fails failures"
[ "$fails" -eq 0 ]
