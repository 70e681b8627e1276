#!/usr/bin/env bash
# End-to-end tests of `srmesh compare` and `srmesh quality`: exit codes, analytic distances
# between hand-written planar meshes, JSON keys, determinism across thread counts, the quality
# PNG. Usage: bash compare.sh /path/to/srmesh
source "$(dirname "$0")/common.bash" "$@"

# top KEY FILE: the value of a top-level (two-space indented) JSON key
top() {
    awk -v k="\"$1\":" '$1 == k && /^  "/ { v = $2; sub(/,$/, "", v); print v; exit }' "$2"
}

# near A B TOL: true when |A - B| <= TOL
near() {
    awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'
}

# The unit square at z = 0, and the same square lifted to z = 0.5 and tilted (z = 0.2 x).
cat >"$tmp/square.off" <<'MESH'
OFF
4 2 0
0 0 0
1 0 0
1 1 0
0 1 0
3 0 1 2
3 0 2 3
MESH
sed 's/^\([01]\) \([01]\) 0$/\1 \2 0.5/' "$tmp/square.off" >"$tmp/lifted.off"
cat >"$tmp/tilted.off" <<'MESH'
OFF
4 2 0
0 0 0
1 0 0.2
1 1 0.2
0 1 0
3 0 1 2
3 0 2 3
MESH

# ---- usage errors ----
expect 0 compare --help
grep -q -- "--samples" "$tmp/out" || fail "compare --help does not list --samples"
expect 2 compare "$tmp/square.off"
expect 2 compare "$tmp/square.off" "$tmp/lifted.off" --bogus
expect 2 compare "$tmp/square.off" "$tmp/lifted.off" --samples 0
expect 2 compare "$tmp/square.off" "$tmp/lifted.off" --samples many
expect 2 compare "$tmp/square.off" "$tmp/lifted.off" --samples 1000000001 # hours of sampling: refused
expect 2 compare "$tmp/square.off" "$tmp/lifted.off" --threads
expect 1 compare "$tmp/square.off" "$tmp/missing.off"
grep -q "missing.off" "$tmp/err" || fail "compare: the error does not name the missing file"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\n' >"$tmp/nofaces.obj"
expect 1 compare "$tmp/square.off" "$tmp/nofaces.obj"
grep -q "mesh B has no faces (A: .*square.off, B: .*nofaces.obj)" "$tmp/err" ||
    fail "compare: a mesh without faces is not named: $(cat "$tmp/err")"

# ---- constant offset: every distance is 0.5 ----
expect 0 compare "$tmp/square.off" "$tmp/lifted.off" --json --samples 5000
cp "$tmp/out" "$tmp/lift.json"
for k in max mean rms; do
    v=$(top $k "$tmp/lift.json")
    near "$v" 0.5 1e-12 || fail "lifted square: $k = $v, expected 0.5"
done
near "$(top diag "$tmp/lift.json")" 1.4142135623730951 1e-12 || fail "lifted square: diag"
near "$(top max_rel "$tmp/lift.json")" 0.35355339059327373 1e-12 || fail "lifted square: max_rel"
near "$(top psnr "$tmp/lift.json")" 9.0309 1e-3 || fail "lifted square: psnr = 20 log10(sqrt2/0.5)"
[ "$(top samples "$tmp/lift.json")" = 10000 ] || fail "lifted square: samples should be 2 x 5000"
for k in forward backward mean_rel rms_rel; do
    grep -q "\"$k\"" "$tmp/lift.json" || fail "compare --json has no key $k"
done

# ---- tilt z = 0.2 x: the backward (tilted -> flat) maximum is 0.2, at x = 1 ----
expect 0 compare "$tmp/square.off" "$tmp/tilted.off" --json --samples 20000
v=$(top max "$tmp/out")
near "$v" 0.2 1e-12 || fail "tilted square: max = $v, expected 0.2"
v=$(top mean "$tmp/out")
near "$v" 0.1 0.002 || fail "tilted square: mean = $v, expected 0.1"

# ---- identical meshes, determinism across thread counts ----
expect 0 compare @icosphere:2 @icosphere:2 --json
v=$(top max "$tmp/out")
near "$v" 0 1e-12 || fail "identical meshes: max = $v"
expect 0 compare @bumpy @icosphere:3 --json --samples 20000 --threads 1 --seed 5
grep -v seconds "$tmp/out" | sed 's/ *"[ab]": .*//' >"$tmp/t1"
expect 0 compare @bumpy @icosphere:3 --json --samples 20000 --threads 2 --seed 5
grep -v seconds "$tmp/out" | sed 's/ *"[ab]": .*//' >"$tmp/t2"
cmp -s "$tmp/t1" "$tmp/t2" || fail "compare: --threads 1 and 2 give different numbers"
expect 0 compare @bumpy @icosphere:3 --samples 2000
grep -q "A->B" "$tmp/out" || fail "compare text output has no A->B row"

# ---- quality ----
expect 0 quality --help
expect 2 quality
expect 2 quality @icosphere:2 --png
expect 1 quality "$tmp/missing.off"
expect 0 quality @icosphere:2 --json
[ "$(top vertices "$tmp/out")" = 162 ] || fail "quality: icosphere:2 should have 162 vertices"
near "$(top regular_fraction "$tmp/out")" 0.9259259259 1e-9 ||
    fail "quality: icosphere:2 has 150 of 162 vertices of valence 6"
[ "$(top degenerate_faces "$tmp/out")" = 0 ] || fail "quality: icosphere has no degenerate faces"
expect 0 quality "$tmp/square.off" --png "$tmp/q.png" --quiet
[ -s "$tmp/q.png" ] || fail "quality --png wrote nothing"
sig=$(od -An -tx1 -N8 "$tmp/q.png" | tr -d ' \n')
[ "$sig" = 89504e470d0a1a0a ] || fail "quality --png did not write a PNG"
expect 0 quality "$tmp/square.off"
grep -q "roundness" "$tmp/out" || fail "quality text output has no roundness line"

if [ "$failures" -ne 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "compare.sh: all passed"
