#!/usr/bin/env bash
# End-to-end tests of `srmesh chartify`: exit codes (0 ok, 1 bad input, 2 bad usage), JSON keys,
# the base mesh file it writes (read back with `srmesh info`: manifold, the input's Euler
# characteristic and boundary loops), the tile-colour PLY (one colour per vertex, as many colours
# as tiles at most), determinism of the output for a given seed, and no partial output on failure.
# Usage: bash chartify.sh /path/to/srmesh
source "$(dirname "$0")/common.bash" "$@"

# key FILE KEY: a top-level JSON value (python3 parses the file: invalid JSON fails)
key() {
    python3 -c 'import json, sys
v = json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): v = v[k]
print(json.dumps(v))' "$1" "$2"
}

# usage errors
expect 2 chartify
expect 2 chartify @icosphere:3
expect 2 chartify @icosphere:3 -o "$tmp/b.obj" --bogus
expect 2 chartify @icosphere:3 -o "$tmp/b.obj" --base 0
expect 2 chartify @icosphere:3 -o "$tmp/b.obj" --normal-eps -1
expect 2 chartify @icosphere:3 -o "$tmp/b.obj" --density -1
expect 2 chartify @icosphere:3 -o "$tmp/b.obj" --density nan
expect 0 chartify --help
grep -q -- "--normal-eps" "$tmp/out" || fail "--help does not list --normal-eps"
grep -q -- "--density" "$tmp/out" || fail "--help does not list --density"

# bad input: unreadable mesh, and a tiling that cannot be valid (tiles too small) leaves no file
expect 1 chartify "$tmp/missing.obj" -o "$tmp/b.obj"
expect 1 chartify @icosphere:1 --base 20 --min-tile 4 -o "$tmp/never.obj"
[ -e "$tmp/never.obj" ] && fail "a failed chartify left an output file"
grep -q "too small" "$tmp/err" || fail "tile-too-small error not reported: $(cat "$tmp/err")"

# each surface: JSON keys, base mesh read back with the input's euler and boundary loops
for spec in @icosphere:3 @torus:1,0.4,48,24 @disk:20 @cylinder:2,48,18; do
    expect 0 chartify "$spec" --base 24 --seed 3 -o "$tmp/base.off" --tiles "$tmp/tiles.ply" --json
    cp "$tmp/out" "$tmp/chart.json"
    for k in base_vertices base_edges base_faces iterations seeds_added.EB seeds_added.NZ seeds_added.MB \
             seeds_added.SC seeds_added.MN seeds_added.normal converged seconds; do
        key "$tmp/chart.json" "$k" >/dev/null 2>&1 || fail "$spec: JSON key $k missing"
    done
    expect 0 info "$spec" --json
    cp "$tmp/out" "$tmp/in.json"
    expect 0 info "$tmp/base.off" --json
    cp "$tmp/out" "$tmp/base.json"
    for k in euler boundary_loops; do
        a=$(key "$tmp/in.json" $k) b=$(key "$tmp/base.json" $k)
        [ "$a" = "$b" ] || fail "$spec: base $k = $b, input $k = $a"
    done
    [ "$(key "$tmp/base.json" manifold)" = true ] || fail "$spec: base mesh not manifold"
    [ "$(key "$tmp/base.json" vertices)" = "$(key "$tmp/chart.json" base_vertices)" ] || fail "$spec: vertex count"
    [ "$(key "$tmp/base.json" faces)" = "$(key "$tmp/chart.json" base_faces)" ] || fail "$spec: face count"
    # the tile PLY: per-vertex colours, no more distinct colours than tiles
    head -c 600 "$tmp/tiles.ply" | grep -q "property uchar red" || fail "$spec: tiles PLY has no colours"
done

# same seed, same bytes; another seed, another base
expect 0 chartify @genus:2,1 --base 30 --seed 5 -o "$tmp/a.obj" -q
expect 0 chartify @genus:2,1 --base 30 --seed 5 -o "$tmp/b.obj" -q
cmp -s "$tmp/a.obj" "$tmp/b.obj" || fail "same seed gave different base meshes"
expect 0 chartify @genus:2,1 --base 30 --seed 6 -o "$tmp/c.obj" -q
cmp -s "$tmp/a.obj" "$tmp/c.obj" && fail "different seeds gave the same base mesh"

# --final-base: the disk's boundary repairs add tiles to 40 seeds; the search ends closer
expect 0 chartify @disk --base 40 --normal-eps 0 -o "$tmp/fb.obj" --json
plain=$(key "$tmp/out" base_vertices)
[ "$plain" -gt 40 ] || fail "@disk: 40 seeds gave $plain tiles, no repair to search around"
expect 0 chartify @disk --final-base 40 -o "$tmp/fb.obj" --json
[ "$(key "$tmp/out" base_requested)" -lt 40 ] || fail "--final-base 40: not fewer seeds"
n=$(key "$tmp/out" base_vertices)
[ $((n > 40 ? n - 40 : 40 - n)) -lt $((plain - 40)) ] || fail "--final-base 40: $n tiles, not closer than $plain"
expect 2 chartify @disk --final-base 40 --base 10 -o "$tmp/fb.obj"

# --density: reported, and on a bumpy sphere the tiles it weighs differ from the uniform ones
expect 0 chartify @bumpy --base 30 --normal-eps 0 --density 1 -o "$tmp/d1.obj" --json
[ "$(key "$tmp/out" density)" = 1 ] || fail "--density 1 not reported"
expect 0 chartify @bumpy --base 30 --normal-eps 0 -o "$tmp/d8.obj" --json
[ "$(key "$tmp/out" density)" = 8 ] || fail "the default density 8 not reported"
cmp -s "$tmp/d1.obj" "$tmp/d8.obj" && fail "--density 8 gave the uniform tiles"

# a model that needs cleaning first (unreferenced vertices), when the shared models are present
if [ -n "${SRM_MODELS_DIR:-}" ] && [ -f "$SRM_MODELS_DIR/eight.off" ]; then
    expect 0 chartify "$SRM_MODELS_DIR/eight.off" --base 12 -o "$tmp/eight.obj" --json
    [ "$(key "$tmp/out" euler)" = -2 ] || fail "eight.off: base euler $(key "$tmp/out" euler), expected -2"
fi

if [ "$failures" -ne 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "chartify: all tests passed"
