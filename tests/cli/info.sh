#!/usr/bin/env bash
# End-to-end tests of `srmesh info`: exit codes (0 ok, 1 unreadable mesh, 2 bad usage), valid
# JSON with every documented key, analytic values for built-in models and hand-written files
# with known defects, the reader's message for a broken file, and `srmesh --help` listing the
# built-in models. Usage: bash info.sh /path/to/srmesh
source "$(dirname "$0")/common.bash" "$@"

# parse: validates $tmp/out as JSON (python3) and writes one "KEY<TAB>JSON-VALUE" line per
# top-level key into $tmp/kv (one python run per output: python starts slowly on a busy machine)
parse() {
    python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
with open(sys.argv[2], "w") as f:
    for k, v in d.items(): f.write(k + "\t" + json.dumps(v) + "\n")' "$tmp/out" "$tmp/kv" ||
        { fail "not valid JSON ($label): $(head -c 200 "$tmp/out")"; : >"$tmp/kv"; }
}

# json KEY: the JSON-encoded value of a top-level key of the last parsed output
json() {
    awk -F'\t' -v k="$1" '$1 == k { print $2; found = 1 } END { exit !found }' "$tmp/kv"
}

# is KEY VALUE: the JSON key has exactly this (JSON-encoded) value
is() {
    local got
    got=$(json "$1") || { fail "key $1 missing ($label)"; return; }
    [ "$got" = "$2" ] || fail "$1 = $got, expected $2 ($label)"
}

# near KEY VALUE TOL: the JSON number is within TOL of VALUE
near() {
    local got
    got=$(json "$1") || { fail "key $1 missing ($label)"; return; }
    awk -v a="$got" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }' ||
        fail "$1 = $got, expected $2 within $3 ($label)"
}

label=
# ---- usage and help ----
expect 2 info
expect 2 info @icosphere @torus
expect 2 info @icosphere --no-such-option
expect 0 info --help
grep -q "usage: srmesh info" "$tmp/out" || fail "info --help prints no usage"
expect 0 --help
for m in @icosphere @torus @genus @disk @cylinder @bumpy; do
    grep -q -- "$m" "$tmp/out" || fail "srmesh --help does not list $m"
done

# ---- unreadable input: the reader's or the model parser's message, exit 1 ----
expect 1 info "$tmp/missing.off"
grep -q "missing.off" "$tmp/err" || fail "no file name in the error for a missing file"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' >"$tmp/truncated.off"
expect 1 info "$tmp/truncated.off"
grep -q "truncated.off" "$tmp/err" || fail "no file name in the error for a truncated file"
expect 1 info @nosuch
grep -q "@nosuch" "$tmp/err" || fail "no model name in the error for @nosuch"
expect 1 info @icosphere:20
expect 1 info @genus:-1 --json
[ -s "$tmp/out" ] && fail "output on stdout for a failed read"

# ---- JSON: valid, every documented key present ----
expect 0 info @icosphere --json
python3 -m json.tool "$tmp/out" >/dev/null || fail "info --json is not valid JSON"
parse
for key in vertices faces edges components boundary_loops genus euler manifold non_manifold_edges \
    non_manifold_vertices oriented degenerate_faces duplicate_faces unreferenced_vertices \
    bbox_diagonal used_vertices orientation signed_volume bbox_min bbox_max nonfinite_vertices \
    component_genus; do
    json "$key" >/dev/null || fail "key $key missing from info --json"
done

# ---- analytic values of built-in models ----
label=icosphere:3
expect 0 info @icosphere:3 --json
parse
is vertices 642
is faces 1280
is edges 1920
is euler 2
is genus 0
is components 1
is boundary_loops 0
is manifold true
is oriented true
is orientation '"out"'
is component_genus '[0]'
near bbox_diagonal 3.4641016151377544 1e-9 # 2 sqrt(3): the icosphere touches the unit cube's faces

label=genus:3
expect 0 info @genus:3 --json
parse
is euler -4
is genus 3
is orientation '"out"'

label=disk
expect 0 info @disk:5 --json
parse
is euler 1
is boundary_loops 1
is genus 0
is orientation '"open"'

label=cylinder
expect 0 info @cylinder --json
parse
is euler 0
is boundary_loops 2
is genus 0

# ---- hand-written files with known defects ----
# two disjoint tetrahedra, the second wound inward, plus one unused vertex
cat >"$tmp/two.off" <<'MESH'
OFF
9 8 0
0 0 0
1 0 0
0 1 0
0 0 1
5 5 5
6 5 5
5 6 5
5 5 6
9 9 9
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
3 4 5 6
3 4 7 5
3 4 6 7
3 5 7 6
MESH
label=two.off
expect 0 info "$tmp/two.off" --json
parse
is components 2
is genus null
is component_genus '[0, 0]'
is euler 4
is unreferenced_vertices 1
is used_vertices 8
is manifold true
is oriented true
expect 0 info "$tmp/two.off"
grep -q "2 connected components" "$tmp/out" || fail "human output does not report the components"
grep -q "1 unreferenced vertices" "$tmp/out" || fail "human output does not report the unreferenced vertex"

# a fin: three triangles on one edge (non-manifold), a duplicate and a degenerate face
cat >"$tmp/fin.obj" <<'MESH'
v 0 0 0
v 1 0 0
v 0.5 1 0
v 0.5 -1 0
v 0.5 0 1
f 1 2 3
f 2 1 4
f 1 2 5
f 3 1 2
f 1 1 4
MESH
label=fin.obj
expect 0 info "$tmp/fin.obj" --json
parse
is non_manifold_edges 1
is manifold false
is duplicate_faces 1
is degenerate_faces 1
is genus null
expect 0 info "$tmp/fin.obj"
grep -q "non-manifold edges" "$tmp/out" || fail "human output does not report the non-manifold edge"

# inward-wound closed tetrahedron, one NaN-free flip of every face
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n' >"$tmp/in.off"
label=in.off
expect 0 info "$tmp/in.off" --json
parse
is orientation '"in"'
near signed_volume -0.16666666666666667 1e-12

if [ "$failures" -ne 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "info.sh: all passed"
