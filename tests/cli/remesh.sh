#!/usr/bin/env bash
# End-to-end tests of `srmesh remesh`: exit codes (0 ok, 1 bad input, 2 bad usage), every
# output written (finest level, --all-levels, --save-base, --save-tiles, --stats JSON with its
# documented keys), the level files agreeing with the counts of DESIGN.md §5.7, and failure
# safety: a failed run leaves an existing output untouched and creates no file.
# Usage: bash remesh.sh /path/to/srmesh
source "$(dirname "$0")/common.bash" "$@"

# usage errors
expect 2 remesh
expect 2 remesh @icosphere:3
expect 2 remesh @icosphere:3 -o "$tmp/x.obj" --level 99
expect 2 remesh @icosphere:3 -o "$tmp/x.obj" --base zero
expect 2 remesh @icosphere:3 -o "$tmp/x.obj" --nosuch
expect 2 remesh @icosphere:3 -o "$tmp/x.obj" --delta0 0 # the blending radii: 0 < delta0 < delta1 < 1
expect 2 remesh @icosphere:3 -o "$tmp/x.obj" --delta1 1
expect 2 remesh @icosphere:3 -o "$tmp/x.obj" --delta0 0.8 --delta1 0.7
expect 0 remesh @icosphere:3 -o "$tmp/x.obj" --level 1 --normal-eps 1e-310 -q # a denormal is a number
expect 0 remesh --help
grep -q -- "--all-levels" "$tmp/out" || fail "--help does not list --all-levels"

# a full run with every output
expect 0 remesh @icosphere:3 -o "$tmp/s.obj" --base 20 --level 2 --all-levels \
    --save-base "$tmp/base.off" --save-tiles "$tmp/tiles.ply" --stats "$tmp/stats.json" -q
for f in s.obj s.0.obj s.1.obj s.2.obj base.off tiles.ply stats.json; do
    [ -s "$tmp/$f" ] || fail "remesh did not write $f"
done
python3 - "$tmp" <<'PY' || fail "stats JSON or level files are wrong"
import json, sys, os
d = sys.argv[1]
s = json.load(open(os.path.join(d, "stats.json")))
for key in ("input", "base", "output", "param", "seconds", "peak_rss_mb"):
    assert key in s, key
for key in ("vertices", "faces", "genus", "boundary_loops", "bbox_diagonal"):
    assert key in s["input"], key
for key in ("energy_initial", "energy_final", "flipped_triangles", "uncovered_samples"):
    assert key in s["param"], key
for key in ("read", "chartify", "param_init", "optimize", "resample", "write", "total"):
    assert key in s["seconds"], key
# the parts of a stage lie within it (1 ms for the rounding of the JSON)
t = s["seconds"]
assert min(t["edge_regions"], t["vertex_regions"], t["untangle"], t["snap"]) >= 0, t
assert t["edge_regions"] + t["vertex_regions"] + t["untangle"] <= t["optimize"] + 1e-3, t
assert t["snap"] <= t["resample"] + 1e-3, t
V0, E0, F0 = s["base"]["vertices"], s["base"]["edges"], s["base"]["faces"]
assert V0 - E0 + F0 == 2
def counts(path):
    v = sum(1 for l in open(path) if l.startswith("v "))
    f = sum(1 for l in open(path) if l.startswith("f "))
    return v, f
for l in range(3):
    m = 2 ** l
    v, f = counts(os.path.join(d, "s.%d.obj" % l))
    assert v == V0 + E0 * (m - 1) + F0 * (m - 1) * (m - 2) // 2, (l, v)
    assert f == F0 * 4 ** l, (l, f)
assert counts(os.path.join(d, "s.obj")) == counts(os.path.join(d, "s.2.obj"))
# level-major order: the level-1 file's vertices are the first V_1 of the finest one
v1 = [l for l in open(os.path.join(d, "s.1.obj")) if l.startswith("v ")]
v2 = [l for l in open(os.path.join(d, "s.2.obj")) if l.startswith("v ")]
assert v1 == v2[:len(v1)]
assert s["output"]["vertices"] == counts(os.path.join(d, "s.obj"))[0]
PY

# --json on stdout
expect 0 remesh @icosphere:3 -o "$tmp/j.ply" --base 20 --level 1 --json -q
python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$tmp/out" || fail "--json output is not JSON"

# --snap: on by default and counted; 0 turns it off; a radius beyond 1 grid step is refused
expect 0 remesh @bumpy -o "$tmp/sn.ply" --base 20 --level 3 --json -q
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(not (s["output"]["snapped_vertices"] > 0 and s["options"]["snap"] > 0.5))' \
    "$tmp/out" || fail "default remesh snapped no output vertex"
expect 0 remesh @bumpy -o "$tmp/sn0.ply" --base 20 --level 3 --snap 0 --json -q
python3 -c 'import json,sys; sys.exit(json.load(open(sys.argv[1]))["output"]["snapped_vertices"] != 0)' \
    "$tmp/out" || fail "--snap 0 still snapped"
expect 2 remesh @bumpy -o "$tmp/sn2.ply" --snap 2
expect 0 remesh @bumpy -o "$tmp/sne.ply" --base 20 --level 3 --snap-edges 0.5 --json -q
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(not (s["output"]["snapped_to_edges"] > 0 and s["options"]["snap_edges"] == 0.5))' \
    "$tmp/out" || fail "--snap-edges moved no output vertex onto an edge"
expect 2 remesh @bumpy -o "$tmp/sne2.ply" --snap-edges -1

# --density: reported in the statistics; a negative or huge ratio is refused; 1 (uniform)
# gives another output than the default
expect 0 remesh @bumpy -o "$tmp/d1.ply" --base 20 --level 2 --density 1 --json -q
python3 -c 'import json,sys; sys.exit(json.load(open(sys.argv[1]))["options"]["density"] != 1)' \
    "$tmp/out" || fail "--density 1 is not in the statistics"
expect 0 remesh @bumpy -o "$tmp/d8.ply" --base 20 --level 2 -q
cmp -s "$tmp/d1.ply" "$tmp/d8.ply" && fail "--density 1 changed nothing"
expect 2 remesh @bumpy -o "$tmp/d2.ply" --density -1
expect 2 remesh @bumpy -o "$tmp/d2.ply" --density 1e4

# the fit (the default; --fit says so, --no-fit turns it off): in the statistics (every vertex
# moved, the fit's time within resample), the same connectivity as without, and closer to the
# input by `srmesh compare`
expect 0 remesh @bumpy -o "$tmp/f1.obj" --base 20 --level 2 --json -q
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(not (s["options"]["fit"] is True and s["fit"]["moved"] == s["output"]["vertices"] and 0 < s["seconds"]["fit"] <= s["seconds"]["resample"] + 1e-3 and s["fit"]["offset_max_rel"] > 0))' \
    "$tmp/out" || fail "the fit: the statistics are wrong"
expect 0 remesh @bumpy -o "$tmp/f2.obj" --base 20 --level 2 --fit -q
cmp -s "$tmp/f1.obj" "$tmp/f2.obj" || fail "--fit differs from the default"
expect 0 remesh @bumpy -o "$tmp/f0.obj" --base 20 --level 2 --no-fit --json -q
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(not (s["options"]["fit"] is False and s["fit"]["moved"] == 0))' \
    "$tmp/out" || fail "with --no-fit: the statistics are wrong"
cmp -s <(grep "^f " "$tmp/f0.obj") <(grep "^f " "$tmp/f1.obj") || fail "--fit changed the connectivity"
expect 0 compare @bumpy "$tmp/f0.obj" --json -q
cp "$tmp/out" "$tmp/c0.json"
expect 0 compare @bumpy "$tmp/f1.obj" --json -q
python3 -c 'import json,sys; a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2])); sys.exit(not b["rms_rel"] < 0.9 * a["rms_rel"])' \
    "$tmp/c0.json" "$tmp/out" || fail "--fit did not bring the output closer to the input"

# --final-base: the disk's boundary repairs add tiles to 40 seeds; the searched seed count
# ends closer to 40; it excludes --base
expect 0 remesh @disk -o "$tmp/fb.obj" --base 40 --normal-eps 0 --level 1 --json
cp "$tmp/out" "$tmp/plain.json"
expect 0 remesh @disk -o "$tmp/fb.obj" --final-base 40 --level 1 --json
grep -q -- "--final-base 40: .* initial seeds end with" "$tmp/err" || fail "--final-base: no report of the search"
python3 -c 'import json,sys; p=json.load(open(sys.argv[1]))["base"]["vertices"]; s=json.load(open(sys.argv[2])); sys.exit(not (p > 40 and s["options"]["final_base"] == 40 and s["options"]["normal_eps"] == 0 and s["options"]["base"] < 40 and abs(s["base"]["vertices"] - 40) < p - 40))' \
    "$tmp/plain.json" "$tmp/out" || fail "--final-base: the base count is not closer to 40"
expect 2 remesh @disk -o "$tmp/fb.obj" --final-base 40 --base 20
# where no chartification of that count succeeds without refining (a tube four vertices
# around), remesh starts from the count with a warning, and refines
expect 0 remesh @torus:1,0.1,48,4 -o "$tmp/fb.obj" --final-base 12 --level 1
grep -q "warning: @torus:1,0.1,48,4: --final-base 12: no search" "$tmp/err" || fail "--final-base: no warning when the search fails"
# the search sees the input as remeshed: @icosphere:2's edges are longer than a third of the
# tiles of 30 base vertices, so they are split first, and its 162 vertices become 642, which
# hold 30 tiles
expect 0 remesh @icosphere:2 -o "$tmp/fb.obj" --final-base 30 --level 1 --json
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(not (s["input"]["long_edges_split"] == 480 and abs(s["base"]["vertices"] - 30) <= 2))' \
    "$tmp/out" || fail "--final-base 30 on @icosphere:2: not about 30 base vertices after splitting its 480 edges"

# --remove-handles: the torus's one handle is cut and capped, so the output is a sphere
expect 2 remesh @torus -o "$tmp/h.obj" --remove-handles -1
expect 0 remesh @torus -o "$tmp/h.obj" --base 30 --level 1 --remove-handles 0.35 --stats "$tmp/h.json"
grep -q "removed 1 handles (Euler characteristic 0 -> 2)" "$tmp/err" || fail "--remove-handles: no report of the handle"
"$bin" info "$tmp/h.obj" >"$tmp/out" 2>&1
grep -q "Euler characteristic *2" "$tmp/out" || fail "--remove-handles: the output is not a sphere"

# a tube four vertices around: chartify alone refuses it (tiles of one vertex), remesh refines
# the input there, says so, and keeps the genus
expect 1 chartify @torus:1,0.1,48,4 --base 12 -o "$tmp/thin.obj"
expect 0 remesh @torus:1,0.1,48,4 -o "$tmp/thin.obj" --base 12 --level 2 --stats "$tmp/thin.json"
grep -q "the input was refined there" "$tmp/err" || fail "thin tube: no report of the local refinement"
python3 -c 'import json,sys; c=json.load(open(sys.argv[1]))["chart"]; sys.exit(not (c["refine_rounds"] >= 1 and c["refined_vertices"] > 0))' \
    "$tmp/thin.json" || fail "thin tube: the stats do not record the refinement"
"$bin" info "$tmp/thin.obj" >"$tmp/out" 2>&1
grep -q "Euler characteristic *0" "$tmp/out" || fail "thin tube: the output is not a torus"

# failure safety: bad input keeps an existing output untouched and writes nothing new
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' >"$tmp/broken.off"
echo "keep me" >"$tmp/keep.obj"
expect 1 remesh "$tmp/broken.off" -o "$tmp/keep.obj" --stats "$tmp/never.json"
grep -q "broken.off" "$tmp/err" || fail "the error does not name the input file"
[ "$(cat "$tmp/keep.obj")" = "keep me" ] || fail "a failed run changed an existing output"
[ -e "$tmp/never.json" ] && fail "a failed run wrote a stats file"
ls "$tmp" | grep -q tmp && fail "a temporary file was left behind: $(ls "$tmp")"

# a non-manifold input is refused with a clear message
printf 'OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n' >"$tmp/nm.off"
expect 1 remesh "$tmp/nm.off" -o "$tmp/nm.obj"
grep -qi "manifold" "$tmp/err" || fail "non-manifold input: message does not say why"
[ -e "$tmp/nm.obj" ] && fail "a failed run wrote its output"
# ... in the file's numbering, though the remesher numbers the cleaned mesh (unused vertex 0
# dropped: its edge 0-1 is the file's 1-2)
printf 'v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 2 3 4\nf 3 2 5\nf 2 3 6\n' >"$tmp/nm2.obj"
expect 1 remesh "$tmp/nm2.obj" -o "$tmp/nm2.off"
grep -q "in the file's numbering (from 0; add 1 for the OBJ's numbering): edge 1-2 (faces 0, 1, 2)" "$tmp/err" ||
    fail "non-manifold input: the edge is not named in the file's numbering: $(cat "$tmp/err")"
# an octahedron whose file face 6 is flipped against face 2, behind a dropped face (0, repeating
# a vertex) and an unused vertex (0): the cleaned mesh calls them faces 1 and 5, edge 2->1
printf 'v 0 0 0\nv 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\nf 2 2 3\nf 2 4 6\nf 4 3 6\nf 3 5 6\nf 5 2 6\nf 4 2 7\nf 3 7 4\nf 5 3 7\nf 2 5 7\n' >"$tmp/flip.obj"
expect 1 remesh "$tmp/flip.obj" -o "$tmp/flip.off"
grep -q "edge 3->2 (faces 2, 6)" "$tmp/err" ||
    fail "inconsistent input: the edge and its faces are not named in the file's numbering: $(cat "$tmp/err")"

# outputs are checked before the run: two of them one file, an unknown mesh format, --save-tiles
# not PLY, a level file that is a directory; none is written
expect 2 remesh @icosphere:3 -o "$tmp/same.obj" --level 1 --stats "$tmp/../$(basename "$tmp")/same.obj"
grep -q "two outputs are the same file" "$tmp/err" || fail "-o and --stats on one file: not refused"
expect 1 remesh @icosphere:3 -o "$tmp/fmt.obj" --level 1 --save-base "$tmp/b.xyz"
grep -q "unknown mesh format" "$tmp/err" || fail "--save-base .xyz: no clear refusal"
expect 1 remesh @icosphere:3 -o "$tmp/fmt.obj" --level 1 --save-tiles "$tmp/t.obj"
mkdir "$tmp/lv.1.obj"
expect 1 remesh @icosphere:3 -o "$tmp/lv.obj" --level 1 --all-levels
grep -q "lv.1.obj: cannot write the output: it is a directory" "$tmp/err" || fail "--all-levels: a level file that is a directory: not refused"
ls "$tmp" | grep -q -e "^fmt" -e "^lv.obj" -e "^lv.0" && fail "a refused run wrote outputs: $(ls "$tmp")"
# a write that fails late (the tiles file over the size limit; SIGXFSZ ignored, so that the write
# returns EFBIG) takes the outputs written before it
(trap '' XFSZ; ulimit -f 200; "$bin" remesh @icosphere:6 -o "$tmp/late.obj" --base 20 --level 0 --save-tiles "$tmp/late.ply" -q) 2>"$tmp/err"
[ $? -ne 0 ] || fail "a write over the file size limit succeeded"
[ -e "$tmp/late.obj" ] && fail "a late write failure left the earlier output"
[ -e "$tmp/late.ply" ] && fail "a late write failure left a partial file"

# a result far from the input says so: a cylinder far thinner than long folds a third of its
# faces (the real test models leave at most 1 in 4·10⁴)
expect 0 remesh @cylinder:0.003 -o "$tmp/cyl.obj" --level 2
grep -q "warning: @cylinder:0.003: [0-9]* of [0-9]* output faces (.* %) are folded against the input" "$tmp/err" ||
    fail "a mostly folded output is not warned about: $(cat "$tmp/err")"
# ... and why: all its 10176 edges (0.065 around, 0.033 across its staggered rings) are longer
# than 0.35 √(A / 100) = 0.0121 (A = 0.1192, the area of its 6720 slanted faces, 100 base
# vertices); splitting them that short would take some 10⁵ vertices, over 10 times its 3456
# and 400 per base vertex, so the library left them
grep -q "10176 input edges are longer than 0.0121, a third of a tile, .* would take too many vertices" "$tmp/err" ||
    fail "the fold warning does not name the long input edges: $(cat "$tmp/err")"

# an output beyond the memory limit is refused at once, naming the level that fits
expect 1 remesh @icosphere:3 -o "$tmp/big.obj" --base 20 --level 8 --memory 0.002
grep -q "@icosphere:3: level 8 on .* more than the limit of 0.002 GB; level [0-9] fits" "$tmp/err" ||
    fail "--memory: no clear refusal: $(cat "$tmp/err")"
[ -e "$tmp/big.obj" ] && fail "a refused level wrote its output"
expect 2 remesh @icosphere:3 -o "$tmp/big.obj" --memory -1

if [ "$failures" -ne 0 ]; then
    echo "remesh CLI: $failures failure(s)"
    exit 1
fi
echo "remesh CLI: all checks passed"
