#!/usr/bin/env bash
# End-to-end tests of `srmesh smooth` and `srmesh exaggerate`: exit codes, a = 0 writes the
# positions unchanged, a sphere shrinks under the flow (r^2 = r0^2 - 4t in unit-diagonal time)
# and grows under exaggeration, a flat disk does not move, JSON report, determinism.
# Usage: bash aniso.sh /path/to/srmesh
source "$(dirname "$0")/common.bash" "$@"

# radius FILE.off: mean distance of the vertices to the origin
radius() {
    awk 'NR == 2 { n = $1 } NR > 2 && NR <= 2 + n { s += sqrt($1 * $1 + $2 * $2 + $3 * $3) }
         END { printf "%.12g\n", s / n }' "$1"
}

# maxdiff A.off B.off: largest coordinate difference between two OFF files of one mesh
maxdiff() {
    paste -d' ' <(awk 'NR > 2' "$1") <(awk 'NR > 2' "$2") |
        awk '$1 == 3 { next } { for (i = 1; i <= 3; i++) { d = $i - $(i + 3); if (d < 0) d = -d; if (d > m) m = d } }
             END { printf "%.17g\n", m + 0 }'
}

# --- usage errors (exit 2) and bad input (exit 1) ---
expect 0 smooth --help
grep -q -- "--time" "$tmp/out" || fail "smooth --help does not list --time"
expect 0 exaggerate --help
grep -q -- "--aniso" "$tmp/out" || fail "exaggerate --help does not list --aniso"
expect 2 smooth @icosphere:2 -o "$tmp/a.off"
expect 2 smooth @icosphere:2 --time 0.01
expect 2 smooth @icosphere:2 -o "$tmp/a.off" --time -1
expect 2 smooth @icosphere:2 -o "$tmp/a.off" --time 0.01 --steps 0
expect 2 smooth @icosphere:2 -o "$tmp/a.xyz" --time 0.01
expect 2 smooth @icosphere:2 -o "$tmp/a.off" --time 0.01 --bogus
expect 2 exaggerate @icosphere:2 -o "$tmp/a.off"
expect 2 exaggerate @icosphere:2 -o "$tmp/a.off" --aniso nan
expect 2 exaggerate @icosphere:2 -o "$tmp/a.off" --aniso 0.1 --time-scale 0
expect 1 smooth "$tmp/missing.off" -o "$tmp/a.off" --time 0.01
[ -e "$tmp/a.off" ] && fail "a failed run left an output file"

# non-manifold input: three triangles on one edge
cat >"$tmp/fin.off" <<'MESH'
OFF
5 3 0
0 0 0
1 0 0
0 1 0
0 -1 0
0 0 1
3 0 1 2
3 1 0 3
3 0 1 4
MESH
expect 1 smooth "$tmp/fin.off" -o "$tmp/a.off" --time 0.01
grep -q "manifold" "$tmp/err" || fail "non-manifold input: message does not say why"

# --- a = 0 is the identity, byte for byte ---
expect 0 convert @bumpy:2 "$tmp/bumpy.off"
expect 0 exaggerate "$tmp/bumpy.off" -o "$tmp/bumpy0.off" --aniso 0 --quiet
cmp -s "$tmp/bumpy.off" "$tmp/bumpy0.off" || fail "exaggerate --aniso 0 changed the mesh"

# --- a sphere shrinks by the law r^2 = r0^2 - 4t (unit-diagonal time) ---
# @icosphere is the unit sphere; its bounding box is the cube [-1,1]^3 (diagonal 2 sqrt 3).
expect 0 convert @icosphere:3 "$tmp/sphere.off"
expect 0 smooth "$tmp/sphere.off" -o "$tmp/small.off" --time 0.005 --steps 100 --json
grep -q '"clamped_edges": 0' "$tmp/out" || fail "smooth --json: no clamped_edges 0 on a sphere"
r=$(radius "$tmp/small.off")
awk -v r="$r" 'BEGIN { d = 2 * sqrt(3); r0 = 1 / d; want = sqrt(r0 * r0 - 4 * 0.005) * d;
                       e = r / want - 1; if (e < 0) e = -e; exit !(e < 2e-3) }' ||
    fail "smoothed sphere radius $r does not follow r^2 = r0^2 - 4t"

# --- exaggeration pushes the sphere out ---
expect 0 exaggerate "$tmp/sphere.off" -o "$tmp/big.off" --aniso 0.5 --time-scale 0.01
r=$(radius "$tmp/big.off")
awk -v r="$r" 'BEGIN { exit !(r > 1.01) }' || fail "exaggerated sphere radius $r is not > 1"

# --- a flat disk does not move ---
expect 0 convert @disk:8 "$tmp/disk.off"
expect 0 smooth "$tmp/disk.off" -o "$tmp/disk2.off" --time 0.01 --quiet
d=$(maxdiff "$tmp/disk.off" "$tmp/disk2.off")
awk -v d="$d" 'BEGIN { exit !(d <= 1e-12) }' || fail "flat disk moved by $d"

# --- deterministic: the same run twice gives the same bytes ---
expect 0 exaggerate "$tmp/bumpy.off" -o "$tmp/e1.off" --aniso 0.005 --quiet
expect 0 exaggerate "$tmp/bumpy.off" -o "$tmp/e2.off" --aniso 0.005 --quiet
cmp -s "$tmp/e1.off" "$tmp/e2.off" || fail "exaggerate is not deterministic"
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 "$bin" exaggerate "$tmp/bumpy.off" -o "$tmp/e3.off" --aniso 0.005 --quiet
cmp -s "$tmp/e1.off" "$tmp/e3.off" || fail "exaggerate depends on the thread count"

if [ "$failures" -ne 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "aniso.sh: all passed"
