#!/usr/bin/env bash
# Hostile and real-world-broken input (issue 10): every file of a generated corpus goes through
# `srmesh info` and `srmesh remesh`. Each run must end with exit code 0 and a correct result, or
# exit code 1 and a message on stderr naming the file and the problem — never a crash (exit
# >= 128), a sanitizer report, a hang (timeout 60), a partial or temporary file left behind, or a
# changed existing output. What is expected of each case is the policy of the README section
# "Robustness". Also: the remesh output is byte-identical across runs and thread counts.
# Usage: bash hostile.sh /path/to/srmesh   (run it with the ASan build's srmesh too)
source "$(dirname "$0")/common.bash" "$@"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
corpus=$tmp/corpus
out=$tmp/outputs # a directory ($tmp/out is expect's stdout file)
mkdir -p "$corpus" "$out"
checks=0

# ---- the corpus ---------------------------------------------------------------------------
python3 - "$corpus" <<'PY' || { echo "FAIL: cannot generate the corpus"; exit 1; }
import struct, sys, os, math
d = sys.argv[1]
def w(name, text):
    with open(os.path.join(d, name), "w") as f: f.write(text)
def wb(name, data):
    with open(os.path.join(d, name), "wb") as f: f.write(data)

# an icosphere subdivided n times, CCW outward
def icosphere(n):
    t = (1 + 5 ** 0.5) / 2
    V = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    F = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
         (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    V = [tuple(c / math.sqrt(sum(x * x for x in v)) for c in v) for v in V]
    for _ in range(n):
        mid = {}
        def m(a, b):
            k = (min(a, b), max(a, b))
            if k not in mid:
                p = [(V[a][i] + V[b][i]) / 2 for i in range(3)]
                l = math.sqrt(sum(x * x for x in p))
                V.append(tuple(x / l for x in p)); mid[k] = len(V) - 1
            return mid[k]
        G = []
        for a, b, c in F:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            G += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        F = G
    return V, F

def obj(V, F, extra=""):
    s = "".join("v %.17g %.17g %.17g\n" % v for v in V)
    s += "".join("f " + " ".join(str(i + 1) for i in f) + "\n" for f in F)
    return s + extra
def off(V, F):
    s = "OFF\n%d %d 0\n" % (len(V), len(F))
    s += "".join("%.17g %.17g %.17g\n" % v for v in V)
    return s + "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in F)
def ply_bin(V, F):
    h = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
         "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n") % (len(V), len(F))
    b = b"".join(struct.pack("<3f", *v) for v in V)
    b += b"".join(struct.pack("<B3i", 3, *f) for f in F)
    return h.encode() + b
def stl_bin(V, F):
    b = b"\0" * 80 + struct.pack("<I", len(F))
    for f in F:
        b += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *V[i]) for i in f) + b"\0\0"
    return b

V, F = icosphere(2)          # 162 vertices, 320 faces
TV = [(1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1)]
TF = [(0, 1, 2), (0, 2, 3), (0, 3, 1), (1, 3, 2)]   # tetrahedron, CCW outward

w("empty.obj", ""); w("empty.off", ""); w("empty.ply", ""); w("empty.stl", "")
w("blank.obj", "\n\n   \n# nothing\n")
p = ply_bin(V, F); wb("truncated.ply", p[: len(p) * 2 // 3])
wb("truncated_header.ply", p[:60])
s = stl_bin(V, F); wb("truncated.stl", s[: len(s) // 2])
wb("truncated_short.stl", s[:50])
w("nan.obj", obj(V[:5] + [(float("nan"), 0.0, 0.0)] + V[6:], F).replace("nan", "nan"))
w("inf.obj", obj(V[:5] + [(float("inf"), 0.0, 0.0)] + V[6:], F))
w("huge.obj", obj(V, F).replace("v 0 ", "v 1e999 ", 1))
sn = bytearray(stl_bin(V, F)); struct.pack_into("<f", sn, 84 + 12, float("nan")); wb("nan.stl", bytes(sn))
pn = bytearray(ply_bin(V, F)); hl = p.index(b"end_header\n") + 11; struct.pack_into("<f", pn, hl + 4, float("inf")); wb("inf.ply", bytes(pn))
w("index_range.off", off(TV, TF[:3] + [(1, 3, 7)]))
w("index_negative.off", off(TV, TF[:3] + [(1, 3, -2)]))
w("index_negative.obj", obj(TV, TF[:3]) + "f 2 4 -9\n")
w("index_zero.obj", obj(TV, TF[:3]) + "f 2 4 0\n")
w("index_relative.obj", obj(TV, TF[:3]) + "f -3 -1 -2\n")   # valid: relative indices 2 4 3
pi = bytearray(ply_bin(TV, TF)); struct.pack_into("<i", pi, len(pi) - 4, -5); wb("index_negative.ply", bytes(pi))
pi = bytearray(ply_bin(TV, TF)); struct.pack_into("<i", pi, len(pi) - 4, 1 << 30); wb("index_range.ply", bytes(pi))
# non-manifold edge: a tetrahedron plus a fin on edge 0-1
w("nonmanifold_edge.off", off(TV + [(2, 2, 0)], TF + [(0, 1, 4)]))
# pinched vertex: two tetrahedra sharing vertex 0
TV2 = TV + [(3, 3, 3), (1, 3, 3), (3, 1, 3)]
w("pinched.off", off(TV2, TF + [(0, 5, 4), (0, 4, 6), (0, 6, 5), (4, 5, 6)]))
# pinched vertex on a sphere: two spheres touching at one shared vertex
# inconsistent orientation: one face of the sphere flipped
Fi = list(F); Fi[7] = (Fi[7][0], Fi[7][2], Fi[7][1]); w("inconsistent.obj", obj(V, Fi))
# degenerate faces: a repeated index face added and a zero-area sliver spliced into the sphere
w("degenerate_repeated.obj", obj(V, F + [(3, 3, 5)]))
a, b, c = F[0]; ab = None
for f in F[1:]:
    if a in f and b in f: other = f
m = tuple((V[a][i] + V[b][i]) / 2 for i in range(3)); Vd = V + [m]; mi = len(Vd) - 1
Fd = [f for f in F[1:]] + [(a, mi, c), (mi, b, c), (a, b, mi)]
w("degenerate_sliver.obj", obj(Vd, Fd))
# (a, b, mi) and the other face (b, a, d): a flat fold; a zero-area cap instead
w("duplicate.obj", obj(V, F + [F[10], F[11][::-1]]))
w("unreferenced.obj", obj(V + [(5, 5, 5), (6, 6, 6)], F))
# two components: the sphere and a smaller one shifted along x
V2 = V + [(0.5 * x + 3, 0.5 * y, 0.5 * z) for x, y, z in V]
F2 = F + [tuple(i + len(V) for i in f) for f in F]
w("two_components.obj", obj(V2, F2))
w("tetra.off", off(TV, TF))
w("inward.obj", obj(V, [f[::-1] for f in F]))
# polygons: a cube of quads (OBJ) and a pentagonal prism with an n-gon (OFF)
CV = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
CQ = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
w("cube_quads.obj", "".join("v %d %d %d\n" % v for v in CV) + "".join("f " + " ".join(str(i + 1) for i in q) + "\n" for q in CQ))
w("cube_quads.off", "OFF\n8 6 0\n" + "".join("%d %d %d\n" % v for v in CV) + "".join("4 " + " ".join(map(str, q)) + "\n" for q in CQ))
w("polygon_2.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n")
w("single.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
w("single.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n")
w("no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")
N40 = 1 << 40
w("huge_header.ply", "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
  "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n" % N40)
wb("huge_header_bin.ply", ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
  "element face 1\nproperty list uchar int vertex_indices\nend_header\n" % N40).encode() + b"\0" * 64)
w("huge_header.off", "OFF\n%d 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n" % N40)
w("huge_faces.off", "OFF\n3 %d 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n" % N40)
wb("huge_count.stl", b"\0" * 80 + struct.pack("<I", 0xFFFFFFFF) + b"\0" * 100)
wb("garbage.ply", bytes(range(256)) * 4)
wb("garbage.stl", bytes((i * 37) & 255 for i in range(1000)))
w("long_line.obj", "v " + "1" * 100000 + " 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
# a tiny tunnel: a sphere with a handle between two faces about 0.25 apart (topological noise)
V3, F3 = icosphere(3)
cen = lambda f: [sum(V3[i][k] for i in f) / 3 for k in range(3)]
f1 = max(range(len(F3)), key=lambda f: cen(F3[f])[2])
c1 = cen(F3[f1])
dist = lambda f: sum((x - y) ** 2 for x, y in zip(cen(F3[f]), c1))
adj = {}
for f in F3:
    for i in range(3): adj.setdefault(f[i], set()).update(f)
near = set().union(*(adj[i] for i in F3[f1]))
f2 = min((f for f in range(len(F3)) if not set(F3[f]) & near), key=dist)
(A0, A1, A2), (D, E, Fv) = F3[f1], F3[f2]
Ft = [f for i, f in enumerate(F3) if i not in (f1, f2)]
for q in ((A0, A1, D, E), (A1, A2, Fv, D), (A2, A0, E, Fv)):
    Ft += [(q[0], q[1], q[2]), (q[0], q[2], q[3])]
w("tiny_tunnel.obj", obj(V3, Ft))
# two spheres touching at one vertex (a closed pinch)
top = max(range(len(V)), key=lambda i: V[i][2])
Vp = V + [(x, y, 2 * V[top][2] - z) for x, y, z in V]
remap = lambda i: top if i == top else i + len(V)
Fp = F + [tuple(remap(i) for i in f[::-1]) for f in F]
w("pinched_spheres.obj", obj(Vp, Fp))
# polygons: a cube of 6x6 quads per side projected on the sphere (OBJ quads, OFF quads)
n = 6; idx = {}; QV = []; QF = []
def qv(p):
    if p not in idx:
        l = math.sqrt(sum((2 * c / n - 1) ** 2 for c in p))
        idx[p] = len(QV); QV.append(tuple((2 * c / n - 1) / l for c in p))
    return idx[p]
for a in range(3):
    b, c = (a + 1) % 3, (a + 2) % 3
    for side in (0, n):
        for u in range(n):
            for v in range(n):
                q = []
                for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                    p = [0, 0, 0]; p[a] = side; p[b] = u + du; p[c] = v + dv; q.append(qv(tuple(p)))
                QF.append(q if side == n else q[::-1])
w("sphere_quads.obj", "".join("v %.17g %.17g %.17g\n" % v for v in QV) + "".join("f " + " ".join(str(i + 1) for i in q) + "\n" for q in QF))
w("sphere_quads.off", "OFF\n%d %d 0\n" % (len(QV), len(QF)) + "".join("%.17g %.17g %.17g\n" % v for v in QV) + "".join("4 " + " ".join(map(str, q)) + "\n" for q in QF))
# a sphere with a tetrahedron floating beside it: a component too small to remesh
w("small_component.obj", obj(V + [(x + 3, y, z) for x, y, z in TV], F + [tuple(i + len(V) for i in f) for f in TF]))
# the same sphere in extreme units: 1e30 and 1e-30 remesh, 1e200 overflows (areas, diagonal)
for s in (1e30, 1e-30, 1e200):
    w("scaled_%g.obj" % s, obj([tuple(c * s for c in v) for v in V], F))
# a triangle soup: every face with its own three corners (an unwelded export)
w("soup.obj", obj([V[i] for f in F for i in f], [(3 * k, 3 * k + 1, 3 * k + 2) for k in range(len(F))]))
# a Moebius strip: manifold edges, but not orientable
n = 40; MV = []; MF = []
for i in range(n):
    t = 2 * math.pi * i / n
    for s in (-0.3, 0.3):
        MV.append(((1 + s * math.cos(t / 2)) * math.cos(t), (1 + s * math.cos(t / 2)) * math.sin(t), s * math.sin(t / 2)))
for i in range(n):
    a, b, c, e = 2 * i, 2 * i + 1, (2 * i + 2) % (2 * n), (2 * i + 3) % (2 * n)
    if i == n - 1: c, e = 1, 0
    MF += [(a, c, b), (b, c, e)]
w("moebius.obj", obj(MV, MF))
# a UTF-8 byte-order mark before the first statement (Windows editors)
wb("bom.obj", b"\xef\xbb\xbf" + obj(V, F).encode())
wb("bom.off", b"\xef\xbb\xbf" + off(V, F).encode())
# sharp features: a double cone (two apexes of valence 400) and a sphere with one long spike
nc = 400
CV2 = [(math.cos(2 * math.pi * i / nc), math.sin(2 * math.pi * i / nc), 0) for i in range(nc)] + [(0, 0, 1), (0, 0, -1)]
w("double_cone.obj", obj(CV2, [(i, (i + 1) % nc, nc) for i in range(nc)] + [((i + 1) % nc, i, nc + 1) for i in range(nc)]))
SV3 = list(V3); SV3[5] = tuple(20 * c for c in V3[5])
w("spike.obj", obj(SV3, F3))
# every vertex at the same point: no area at all
w("zero_area.off", off([(1, 2, 3)] * len(V), F))
PY

# ---- runners ------------------------------------------------------------------------------
# run CMD ARGS...: runs srmesh with a time limit; $rc, $tmp/stdout, $tmp/stderr; fails on a
# crash, hang or sanitizer report whatever the expectation.
run() {
    checks=$((checks + 1))
    timeout 60 "$bin" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    if [ "$rc" -eq 124 ]; then
        fail "srmesh $* hung (killed after 60 s)"
    elif [ "$rc" -ge 128 ]; then
        fail "srmesh $* crashed (exit $rc)"
    fi
    if grep -qE "Sanitizer|runtime error:|AddressSanitizer|LeakSanitizer" "$tmp/stderr"; then
        fail "srmesh $*: sanitizer report"
    fi
    if [ "$rc" -ge 124 ] || grep -qE "Sanitizer|runtime error:" "$tmp/stderr"; then
        sed 's/^/  | /' "$tmp/stderr" | head -30 >&2
    fi
}
show() { sed 's/^/  | /' "$tmp/stderr" | head -10 >&2; }

# error_expected WHAT FILE PATTERN: exit 1, a message naming the file and matching PATTERN.
error_expected() {
    local what=$1 name=$2 pattern=$3
    if [ "$rc" -ne 1 ]; then
        fail "$what $name: exit $rc, expected 1 (a clear error)"
        show
    elif ! grep -q -- "$name" "$tmp/stderr"; then
        fail "$what $name: the error does not name the file"
        show
    elif ! grep -qiE -- "$pattern" "$tmp/stderr"; then
        fail "$what $name: the error does not say '$pattern'"
        show
    fi
}

info_ok() { # NAME
    run info "$corpus/$1"
    [ "$rc" -eq 0 ] || { fail "info $1: exit $rc, expected 0"; show; }
}
info_error() { # NAME PATTERN
    run info "$corpus/$1"
    error_expected info "$1" "$2"
}

# remesh_error NAME PATTERN [ARGS]: refused; an existing output stays as it was, no new file.
remesh_error() {
    local name=$1 pattern=$2
    shift 2
    echo "keep me" >"$out/keep.ply"
    run remesh "$corpus/$name" -o "$out/keep.ply" --stats "$out/never.json" --base 20 --level 2 "$@"
    error_expected remesh "$name" "$pattern"
    [ "$(cat "$out/keep.ply")" = "keep me" ] || fail "remesh $name: a failed run changed the existing output"
    [ -e "$out/never.json" ] && fail "remesh $name: a failed run wrote its stats file"
    rm -f "$out/keep.ply" "$out/never.json"
    left=$(ls -A "$out")
    [ -z "$left" ] || fail "remesh $name: a failed run left files behind: $left"
    rm -rf "${out:?}"/*
}

# check_output NAME COMPONENTS GENUS: $out/r.ply is a manifold, oriented, closed mesh that faces
# outward with the given component count and genus (per component), with the counts of the
# stats $out/r.json.
check_output() {
    local name=$1 comps=$2 genus=$3
    if ! "$bin" info "$out/r.ply" --json >"$out/info.json" 2>"$tmp/stderr"; then
        fail "remesh $name: srmesh info cannot read the output"
    else
        python3 - "$out/info.json" "$out/r.json" "$comps" "$genus" <<'PY' || fail "remesh $name: the output is not what it should be"
import json, sys
i, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
comps, genus = int(sys.argv[3]), int(sys.argv[4])
def check(ok, what):
    if not ok:
        print("  output check failed: %s" % what, file=sys.stderr)
        sys.exit(1)
check(i["manifold"] and i["oriented"] and i["closed"], "manifold, oriented, closed: %s" % i)
check(i["orientation"] == "out", "faces outward (%s)" % i["orientation"])
check(i["components"] == comps, "%d components, expected %d" % (i["components"], comps))
check(all(g == genus for g in i["component_genus"]), "genus %s, expected %d" % (i["component_genus"], genus))
check(i["degenerate_faces"] == 0 and i["duplicate_faces"] == 0 and i["nonfinite_vertices"] == 0, "clean")
check(i["vertices"] == s["output"]["vertices"] and i["faces"] == s["output"]["faces"], "counts match the stats")
V0, E0, F0 = s["base"]["vertices"], s["base"]["edges"], s["base"]["faces"]
check(V0 - E0 + F0 == comps * (2 - 2 * genus), "base Euler characteristic")
check(s["input"]["components"] == comps, "input components in the stats")
check(i["faces"] == F0 * 4 ** s["output"]["level"], "faces = base faces * 4^level")
PY
    fi
}

# remesh_ok NAME WARNING COMPONENTS GENUS [ARGS]: exit 0, stderr matches WARNING (or is free of
# warnings when it is '-'), and check_output.
remesh_ok() {
    local name=$1 warning=$2 comps=$3 genus=$4
    shift 4
    run remesh "$corpus/$name" -o "$out/r.ply" --stats "$out/r.json" --base 20 --level 2 "$@"
    if [ "$rc" -ne 0 ]; then
        fail "remesh $name: exit $rc, expected 0"
        show
        rm -rf "${out:?}"/*
        return
    fi
    if [ "$warning" = "-" ]; then
        grep -q "warning" "$tmp/stderr" && fail "remesh $name: unexpected warning: $(cat "$tmp/stderr")"
    elif ! grep -qiE -- "$warning" "$tmp/stderr"; then
        fail "remesh $name: no warning saying '$warning'"
        show
    fi
    check_output "$name" "$comps" "$genus"
    rm -rf "${out:?}"/*
}

# ---- unreadable files: a reader error naming the file and the place -----------------------
for f in empty.obj empty.off empty.ply empty.stl; do
    info_error "$f" "empty"
    remesh_error "$f" "empty"
done
info_error blank.obj "no vertex"
remesh_error blank.obj "no vertex"
for f in truncated.ply truncated.stl; do
    info_error "$f" "truncated"
    remesh_error "$f" "truncated"
done
info_error truncated_header.ply "header keyword"
info_error truncated_short.stl "truncated"
info_error garbage.ply "not a PLY file"
info_error garbage.stl "truncated"
for f in nan.obj inf.obj huge.obj nan.stl inf.ply; do
    info_error "$f" "non-finite|not a finite"
    remesh_error "$f" "non-finite|not a finite"
done
for f in index_range.off index_negative.off index_negative.obj index_negative.ply index_range.ply; do
    info_error "$f" "out of range"
    remesh_error "$f" "out of range"
done
info_error index_zero.obj "index 0 is invalid"
info_error long_line.obj "not a finite"
info_error polygon_2.off "faces"
# headers claiming 2^40 elements (or 2^32-1 STL triangles): refused before any allocation
for f in huge_header.ply huge_header_bin.ply huge_header.off huge_faces.off huge_count.stl; do
    info_error "$f" "1099511627776|4294967295|too many"
    remesh_error "$f" "1099511627776|4294967295|too many"
done

# ---- readable but not remeshable: info reports, remesh refuses naming the first defect ------
for f in nonmanifold_edge.off pinched.off pinched_spheres.obj inconsistent.obj tiny_tunnel.obj \
    double_cone.obj spike.obj tetra.off single.obj single.stl no_faces.obj zero_area.off small_component.obj cube_quads.obj \
    index_relative.obj degenerate_repeated.obj degenerate_sliver.obj duplicate.obj unreferenced.obj \
    two_components.obj inward.obj sphere_quads.obj scaled_1e+30.obj scaled_1e-30.obj \
    scaled_1e+200.obj soup.obj moebius.obj; do
    info_ok "$f"
done
run info "$corpus/nonmanifold_edge.off" --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["non_manifold_edges"] == 1 and not d["manifold"]' \
    "$tmp/stdout" || fail "info does not report the non-manifold edge"
remesh_error nonmanifold_edge.off "edge \(0, 1\) is shared by 3 faces"
remesh_error pinched.off "vertex 0 is pinched"
remesh_error pinched_spheres.obj "pinched"
remesh_error inconsistent.obj "inconsistent orientation"
# topological noise: the chart repairs squeeze the tiles around the tiny tunnel to a vertex or
# two; remesh refines the input there, says so, and keeps the handle (chartify alone refuses,
# naming the tile's seed vertex and its position in the file's units)
remesh_ok tiny_tunnel.obj "the input was refined there" 1 1 --base 30
run chartify "$corpus/tiny_tunnel.obj" -o "$out/t.obj" --base 30
error_expected chartify tiny_tunnel.obj "seed vertex [0-9]+ at \("
python3 - "$tmp/stderr" "$corpus/tiny_tunnel.obj" <<'PY' || fail "chartify tiny_tunnel.obj: the message does not give the seed vertex's position"
import re, sys
m = re.search(r"seed vertex (\d+) at \(([^,]+), ([^,]+), ([^)]+)\)", open(sys.argv[1]).read())
v = [l.split()[1:4] for l in open(sys.argv[2]) if l.startswith("v ")][int(m.group(1))]
assert all(abs(float(a) - float(b)) <= 1e-5 for a, b in zip(m.groups()[1:], v)), (m.groups(), v)
PY
rm -rf "${out:?}"/*
# too coarse for a base mesh (at least 3 tiles of 4 vertices): one closed component is split
# 1-to-4 first and remeshed (a tetrahedron, a cube); an open one or several are refused
remesh_ok tetra.off "4 vertices are too few for a base mesh; the input was split 1-to-4 2 times first" 1 0
remesh_ok cube_quads.obj "8 vertices are too few for a base mesh" 1 0
remesh_error single.obj "only 3 vertices"
remesh_error single.stl "only 3 vertices"
remesh_ok index_relative.obj "4 vertices are too few for a base mesh" 1 0 # the tetrahedron by relative indices
remesh_error small_component.obj "component 1 has only 4 vertices.*--small-components"
remesh_error no_faces.obj "no faces"
remesh_error zero_area.off "no area"
remesh_error moebius.obj "inconsistent orientation"
# a triangle soup is 320 components of one face; the message points at welding, --weld does it
remesh_error soup.obj "weld them first"
remesh_ok soup.obj "welded 798 vertices" 1 0 --base 8 --weld
# units: the remesher works on the mesh scaled to unit size; 1e200 overflows and is refused
run info "$corpus/scaled_1e+200.obj" --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["orientation"] == "unknown", d["orientation"]' \
    "$tmp/stdout" || fail "info: an overflowing volume must not decide the orientation"
remesh_error scaled_1e+200.obj "rescale the mesh"
remesh_ok scaled_1e+30.obj - 1 0 --base 8
remesh_ok scaled_1e-30.obj - 1 0 --base 8

# sharp features: the apexes squeeze their tiles to one vertex; remesh refines there (the
# midpoints do not count towards the normal condition's exemption, so it does not split them
# again); the spike's tiles are large enough without it
remesh_ok double_cone.obj "the input was refined there" 1 0
remesh_ok spike.obj - 1 0

# ---- cleaned with a warning, then remeshed ------------------------------------------------
remesh_ok degenerate_repeated.obj "dropped 1 faces that repeat a vertex" 1 0 --base 8
remesh_ok degenerate_sliver.obj - 1 0 --base 8
remesh_ok duplicate.obj "dropped 2 duplicate faces" 1 0 --base 8
remesh_ok unreferenced.obj "dropped 2 vertices no face uses" 1 0 --base 8
remesh_ok inward.obj "faced inward" 1 0 --base 8
remesh_ok sphere_quads.obj - 1 0 --base 10
remesh_ok sphere_quads.off - 1 0 --base 10
remesh_ok bom.obj - 1 0 --base 8
remesh_ok bom.off - 1 0 --base 8
# two components: one output, the base vertices distributed by area (each gets some)
remesh_ok two_components.obj - 2 0 --base 16
# small components set aside: dropped, or copied unchanged after the remeshed ones
remesh_ok small_component.obj "1 of 2 connected components have fewer than 64 vertices.*left out" 1 0 \
    --base 8 --small-components drop
run remesh "$corpus/small_component.obj" -o "$out/k.obj" --base 8 --level 1 --small-components keep \
    --all-levels --stats "$out/k.json"
[ "$rc" -eq 0 ] || { fail "remesh --small-components keep: exit $rc"; show; }
python3 - "$out" "$corpus/small_component.obj" <<'PY' || fail "remesh --small-components keep: wrong output"
import json, os, sys
d, src = sys.argv[1], sys.argv[2]
s = json.load(open(os.path.join(d, "k.json")))
assert s["small_components"] == {"mode": "keep", "min_vertices": 64, "components": 1, "vertices": 4, "faces": 4}, s
def read(path):
    lines = open(path).read().split("\n")
    v = [tuple(float(x) for x in l.split()[1:4]) for l in lines if l.startswith("v ")]
    f = [tuple(int(x.split("/")[0]) for x in l.split()[1:]) for l in lines if l.startswith("f ")]
    return v, f
tv, tf = read(src)
for name in ("k.obj", "k.0.obj", "k.1.obj"):
    v, f = read(os.path.join(d, name))
    assert v[-4:] == tv[-4:], name                      # the tetrahedron, bit for bit, at the end
    n = len(v) - 4
    assert [tuple(i - n for i in t) for t in f[-4:]] == [tuple(i - len(tv) + 4 for i in t) for t in tf[-4:]], name
    assert all(max(t) <= n for t in f[:-4]), name       # the remeshed part does not use them
PY
rm -rf "${out:?}"/*
run remesh "$corpus/small_component.obj" -o "$out/x.ply" --small-components sometimes
[ "$rc" -eq 2 ] || fail "--small-components with a bad mode: exit $rc, expected 2"
run remesh "$corpus/tetra.off" -o "$out/x.ply" --small-components drop
error_expected remesh tetra.off "fewer than 64 vertices: nothing to remesh"
[ -z "$(ls -A "$out")" ] || fail "remesh with nothing to remesh wrote $(ls -A "$out")"
# more base vertices than the mesh can hold, even with its long edges split (that would take
# over 2·10⁵ vertices): lowered to one per 16 vertices, with a warning
remesh_ok unreferenced.obj "--base 100000 is too many for 162 vertices; started from 10" 1 0 --base 100000
# fewer than the topology needs: the chart repairs add seeds (the stats count them)
run remesh @torus:1,0.4,48,24 -o "$out/t.ply" --base 1 --level 1 --stats "$out/t.json" -q
[ "$rc" -eq 0 ] || { fail "remesh of a torus with --base 1: exit $rc"; show; }
[ "$rc" -eq 0 ] && { python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["base"]["vertices"] > 1 and sum(s["chart"]["seeds_added"].values()) == s["base"]["vertices"] - s["chart"]["initial_seeds"], s' \
    "$out/t.json" || fail "torus --base 1: the stats do not account for the added seeds"; }
rm -rf "${out:?}"/*

# ---- outputs that cannot be written --------------------------------------------------------
run remesh "$corpus/unreferenced.obj" -o "$tmp/no/such/dir/x.ply" --base 8 --level 1 -q
error_expected remesh "no/such/dir/x.ply" "."
# one unwritable output among several: refused before remeshing, so nothing at all is written
run remesh "$corpus/unreferenced.obj" -o "$out/x.ply" --stats "$tmp/no/such/dir/s.json" --base 8 --level 1 -q
error_expected remesh "no/such/dir/s.json" "cannot write"
[ -z "$(ls -A "$out")" ] || fail "remesh with an unwritable --stats wrote $(ls -A "$out")"
mkdir "$out/adir"
run remesh "$corpus/unreferenced.obj" -o "$out/adir" --base 8 --level 1 -q
[ "$rc" -eq 1 ] || { fail "remesh onto a directory: exit $rc, expected 1"; show; }
[ -d "$out/adir" ] && [ -z "$(ls -A "$out/adir")" ] || fail "remesh onto a directory changed it"
[ "$(ls -A "$out")" = "adir" ] || fail "remesh onto a directory left files: $(ls -A "$out")"
rm -rf "${out:?}"/*

# ---- other commands over the whole corpus: exit 0 or 1, never a crash --------------------
for f in "$corpus"/*; do
    for cmd in quality convert; do
        if [ "$cmd" = convert ]; then run convert "$f" "$out/c.ply"; else run quality "$f"; fi
        [ "$rc" -le 1 ] || fail "srmesh $cmd $(basename "$f"): exit $rc"
    done
done
rm -rf "${out:?}"/*

# ---- determinism: same seed, same bytes, whatever the run or thread count -------------------
for model in @icosphere:3 @torus:1,0.4,48,24; do
    for t in 1 1b 2; do
        run remesh "$model" -o "$out/d$t.ply" --base 20 --level 2 --seed 7 --threads "${t%b}" -q
        [ "$rc" -eq 0 ] || { fail "remesh $model --threads ${t%b}: exit $rc"; show; }
    done
    cmp -s "$out/d1.ply" "$out/d1b.ply" || fail "remesh $model: two runs differ"
    cmp -s "$out/d1.ply" "$out/d2.ply" || fail "remesh $model: --threads 1 and --threads 2 differ"
    rm -rf "${out:?}"/*
done

if [ "$failures" -ne 0 ]; then
    echo "hostile input: $failures failure(s) in $checks runs"
    exit 1
fi
echo "hostile input: all $checks runs behaved"
