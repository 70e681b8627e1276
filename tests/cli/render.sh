#!/usr/bin/env bash
# End-to-end tests of `srmesh render`: exit codes, PNG header and size, every option on small
# built-in and hand-written meshes. Usage: bash render.sh /path/to/srmesh
source "$(dirname "$0")/common.bash" "$@"

# png_size FILE: prints "W H" from the IHDR chunk after checking the signature
png_size() {
    local sig
    sig=$(od -An -tx1 -N8 "$1" | tr -d ' \n')
    if [ "$sig" != "89504e470d0a1a0a" ]; then
        echo "bad-signature"
        return
    fi
    local w h
    w=$(od -An -tu1 -j16 -N4 "$1" | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}')
    h=$(od -An -tu1 -j20 -N4 "$1" | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}')
    echo "$w $h"
}

expect_png() { # FILE W H
    [ -f "$1" ] || { fail "$1 was not written"; return; }
    local got
    got=$(png_size "$1")
    [ "$got" = "$2 $3" ] || fail "$1: PNG size '$got', expected '$2 $3'"
}

# --- help and usage errors ---
expect 0 render --help
grep -q -- "--color" "$tmp/out" || fail "--help does not list --color"
grep -q "default 1024x1024" "$tmp/out" || fail "--help does not give the default size"
for opt in --size --view --azimuth --elevation --grid --reference --texture --checker-scale \
    --wireframe --overlay --overlay-straight --overlay-color --flat --crease --line-width --supersample --no-legend; do
    grep -q -- "$opt" "$tmp/out" || fail "--help does not list $opt"
done
expect 2 render
expect 2 render @icosphere:1
expect 2 render @icosphere:1 -o "$tmp/x.png" --size 10
expect 2 render @icosphere:1 -o "$tmp/x.png" --size 0x10
expect 2 render @icosphere:1 -o "$tmp/x.png" --view sideways
expect 2 render @icosphere:1 -o "$tmp/x.png" --color rainbow
expect 2 render @icosphere:1 -o "$tmp/x.png" --color distance
expect 2 render @icosphere:1 -o "$tmp/x.png" --texture marble
expect 2 render @icosphere:1 -o "$tmp/x.png" --supersample 7
expect 2 render @icosphere:1 -o "$tmp/x.png" --azimuth north
expect 2 render @icosphere:1 -o "$tmp/x.png" --view top --azimuth 10
expect 2 render @icosphere:1 -o "$tmp/x.png" --bogus
expect 2 render @icosphere:1 @icosphere:2 -o "$tmp/x.png"
expect 2 render @icosphere:1 -o
[ -e "$tmp/x.png" ] && fail "a usage error wrote the output"

# --- input errors ---
expect 1 render "$tmp/missing.off" -o "$tmp/x.png"
expect 1 render @icosphere:1 -o "$tmp/x.png" --color tiles
expect 1 render @icosphere:1 -o "$tmp/x.png" --color vertex
expect 1 render @icosphere:1 -o "$tmp/x.png" --texture checker
expect 1 render @icosphere:1 -o "$tmp/x.png" --overlay "$tmp/missing.off"
expect 1 render @icosphere:1 -o "$tmp/no-such-dir/x.png"
[ -e "$tmp/x.png" ] && fail "a failed render wrote the output"

# --- pictures ---
expect 0 render @icosphere:2 -o "$tmp/a.png" --size 64x48 -q
expect_png "$tmp/a.png" 64 48
[ -s "$tmp/err" ] && fail "-q still printed: $(cat "$tmp/err")"
expect 0 render @icosphere:2 -o "$tmp/b.png"
expect_png "$tmp/b.png" 1024 1024
for view in front back left right top bottom iso; do
    expect 0 render @bumpy:2 -o "$tmp/v.png" --size 40x40 --view "$view"
    expect_png "$tmp/v.png" 40 40
done
expect 0 render @torus -o "$tmp/c.png" --size 120x90 --grid --wireframe --flat --line-width 2
expect 0 render @torus -o "$tmp/c.png" --size 120x90 --crease 30
expect 2 render @torus -o "$tmp/c.png" --crease 200
expect_png "$tmp/c.png" 120 90
expect 0 render @torus -o "$tmp/d.png" --size 100x100 --azimuth 30 --elevation=-20 --supersample 1
expect_png "$tmp/d.png" 100 100
expect 0 render @bumpy:2 -o "$tmp/e.png" --size 200x150 --color valence
expect_png "$tmp/e.png" 200 150
expect 0 render @bumpy:2 -o "$tmp/f.png" --size 200x150 --color distance --reference @icosphere:3
expect_png "$tmp/f.png" 200 150
expect 0 render @bumpy:2 -o "$tmp/f.png" --size 200x150 --color distance --reference @icosphere:3 \
    --range 0.5 --no-legend
expect 0 render @bumpy:3 -o "$tmp/g.png" --size 80x80 --overlay @icosphere:0
expect 0 render @bumpy:3 -o "$tmp/g.png" --size 80x80 --overlay @icosphere:0 --overlay-straight
expect_png "$tmp/g.png" 80 80

# per-vertex colours and texture coordinates from a hand-written PLY
cat >"$tmp/quad.ply" <<'PLY'
ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
property float s
property float t
property uchar red
property uchar green
property uchar blue
element face 2
property list uchar int vertex_indices
end_header
0 0 0 0 0 255 0 0
1 0 0 1 0 0 255 0
1 1 0 1 1 0 0 255
0 1 0 0 1 255 255 0
3 0 1 2
3 0 2 3
PLY
expect 0 render "$tmp/quad.ply" -o "$tmp/h.png" --size 50x50 --color tiles
expect 0 render "$tmp/quad.ply" -o "$tmp/h.png" --size 50x50 --color vertex --overlay "$tmp/quad.ply"
expect 0 render "$tmp/quad.ply" -o "$tmp/h.png" --size 50x50 --overlay "$tmp/quad.ply" \
    --overlay-color 0,128,255
expect 2 render "$tmp/quad.ply" -o "$tmp/h.png" --overlay-color 0,128
expect 2 render "$tmp/quad.ply" -o "$tmp/h.png" --overlay-color 0,128,256
expect_png "$tmp/h.png" 50 50
expect 0 render "$tmp/quad.ply" -o "$tmp/i.png" --size 50x50 --texture checker --checker-scale 4
expect_png "$tmp/i.png" 50 50

# the same input and options give the same bytes
expect 0 render @bumpy:2 -o "$tmp/j1.png" --size 90x90 --wireframe --view iso
expect 0 render @bumpy:2 -o "$tmp/j2.png" --size 90x90 --wireframe --view iso
cmp -s "$tmp/j1.png" "$tmp/j2.png" || fail "two identical renders differ"

if [ "$failures" -ne 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "render.sh: all passed"
