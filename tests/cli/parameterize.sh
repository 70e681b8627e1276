#!/usr/bin/env bash
# End-to-end tests of `srmesh parameterize`: usage errors, the JSON keys and the invariants they
# report (no triangle flipped in its tile's chart, every vertex with a valid parameter), the OBJ
# (one position and one texture coordinate per vertex, faces referencing both, one group per
# tile, every face written once) and determinism across thread counts.
# Usage: bash parameterize.sh /path/to/srmesh
source "$(dirname "$0")/common.bash" "$@"

# top KEY FILE: the value of a top-level (two-space indented) JSON key
top() {
    awk -v k="\"$1\":" '$1 == k && /^  "/ { v = $2; sub(/,$/, "", v); print v; exit }' "$2"
}

# ---- usage ----
expect 0 parameterize --help
grep -q "usage: srmesh parameterize" "$tmp/out" || fail "--help does not print the usage"
expect 2 parameterize @torus -o "$tmp/x.obj"
expect 2 parameterize @torus --base 30
expect 2 parameterize --base 30 -o "$tmp/x.obj"
expect 2 parameterize @torus --base 0 -o "$tmp/x.obj"
expect 2 parameterize @torus --base 30 --h 2 -o "$tmp/x.obj"
expect 2 parameterize @torus --base 30 --density -2 -o "$tmp/x.obj"
expect 2 parameterize @torus --base 30 --bogus -o "$tmp/x.obj"
expect 1 parameterize "$tmp/missing.obj" --base 30 -o "$tmp/x.obj"
[ -e "$tmp/x.obj" ] && fail "a failed run left an output file"

# ---- a closed surface and a disk ----
for spec in @torus @disk; do
    name=${spec#@}
    expect 0 parameterize "$spec" --base 20 -o "$tmp/$name.obj" --json
    cp "$tmp/out" "$tmp/$name.json"
    for key in tiles flipped_triangles degenerate_triangles tile_flipped_triangles seconds; do
        [ -n "$(top "$key" "$tmp/$name.json")" ] || fail "$spec: JSON key '$key' missing"
    done
    [ "$(top flipped_triangles "$tmp/$name.json")" = 0 ] || fail "$spec: triangles flipped in a chart after the optimization"
    # the initialization's invariant (the optimization may move vertices into other tiles)
    expect 0 parameterize "$spec" --base 20 --passes 0 -o "$tmp/$name.init.obj" --json
    [ "$(top tile_flipped_triangles "$tmp/out")" = 0 ] || fail "$spec: triangles flipped in their tile's chart"
    [ "$(top invalid_vertices "$tmp/$name.json")" = 0 ] || fail "$spec: vertices with an invalid parameter"
    tiles=$(top tiles "$tmp/$name.json")
    [ "$tiles" -ge 20 ] || fail "$spec: $tiles tiles, asked for at least 20"
    nv=$(top vertices "$tmp/$name.json")
    nf=$(top faces "$tmp/$name.json")
    obj="$tmp/$name.obj"
    [ "$(grep -c '^v ' "$obj")" = "$nv" ] || fail "$spec: OBJ vertex count differs from $nv"
    [ "$(grep -c '^vt ' "$obj")" = "$nv" ] || fail "$spec: OBJ texture coordinate count differs from $nv"
    [ "$(grep -c '^f ' "$obj")" = "$nf" ] || fail "$spec: OBJ face count differs from $nf"
    groups=$(grep -c '^g tile_' "$obj")
    [ "$groups" -ge 1 ] && [ "$groups" -le "$tiles" ] || fail "$spec: $groups groups for $tiles tiles"
    [ "$(grep -c '^usemtl tile_' "$obj")" = "$groups" ] || fail "$spec: usemtl lines differ from groups"
    # every face corner references the same position and texture coordinate, within range
    awk -v n="$nv" '/^f / { for (i = 2; i <= 4; i++) { split($i, p, "/"); if (p[1] != p[2] || p[1] < 1 || p[1] > n) bad++ } }
        END { exit bad > 0 }' "$obj" || fail "$spec: malformed face corners"
    # texture coordinates: finite and within the chart scale (|rho| < 1, so |vt - 0.5| < 4)
    awk '/^vt / { for (i = 2; i <= 3; i++) if (!($i > -3.5 && $i < 4.5)) bad++ } END { exit bad > 0 }' "$obj" ||
        fail "$spec: texture coordinates out of range"
done

# ---- determinism across thread counts ----
OMP_NUM_THREADS=1 "$bin" parameterize @genus:2 --base 20 -o "$tmp/g1.obj" -q || fail "genus:2 with 1 thread"
OMP_NUM_THREADS=2 "$bin" parameterize @genus:2 --base 20 -o "$tmp/g2.obj" -q || fail "genus:2 with 2 threads"
cmp -s "$tmp/g1.obj" "$tmp/g2.obj" || fail "the OBJ depends on the thread count"

if [ "$failures" -ne 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "parameterize: all tests passed"
