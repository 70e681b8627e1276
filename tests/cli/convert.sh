#!/usr/bin/env bash
# End-to-end test of `srmesh convert`: formats, round trips, options, exit codes, messages,
# and that a failed conversion leaves an existing output file untouched.
set -u
SRMESH="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
check() { # description, command...
  local what="$1"; shift
  if ! "$@"; then echo "FAIL: $what"; fails=$((fails + 1)); fi
}
status() { "$@" >"$T/out" 2>"$T/err"; echo $?; }

check "--help exits 0" test "$(status "$SRMESH" convert --help)" = 0
check "--help lists --ascii" grep -q -- "--ascii" "$T/out"
check "no arguments is usage error" test "$(status "$SRMESH" convert)" = 2
check "unknown option is usage error" test "$(status "$SRMESH" convert --bogus a.off b.off)" = 2
check "unknown output extension is usage error" test "$(status "$SRMESH" convert @icosphere "$T/x.xyz")" = 2
check "three paths is usage error" test "$(status "$SRMESH" convert a b c)" = 2

# every writer, then back to OFF: byte-identical to the direct OFF (exact round trips)
check "built-in model to OFF" test "$(status "$SRMESH" convert @icosphere "$T/a.off")" = 0
check "summary names the output" grep -q "a.off: .* vertices" "$T/out"
for ext in obj ply stl; do
  check "OFF to $ext" test "$(status "$SRMESH" convert "$T/a.off" "$T/a.$ext")" = 0
done
check "OBJ back to OFF" test "$(status "$SRMESH" convert "$T/a.obj" "$T/b.off")" = 0
check "OBJ round trip is exact" cmp -s "$T/a.off" "$T/b.off"
check "PLY back to OFF" test "$(status "$SRMESH" convert "$T/a.ply" "$T/c.off")" = 0
check "PLY round trip is exact" cmp -s "$T/a.off" "$T/c.off"
check "binary PLY by default" grep -aq "format binary_little_endian" "$T/a.ply"
check "--ascii PLY" test "$(status "$SRMESH" convert --ascii "$T/a.off" "$T/d.ply")" = 0
check "ascii PLY header" grep -q "format ascii 1.0" "$T/d.ply"
check "STL back to OBJ" test "$(status "$SRMESH" convert "$T/a.stl" "$T/e.obj")" = 0
check "STL welding is reported" grep -q "welded" "$T/err"
head -2 "$T/a.off" | tail -1 > "$T/counts1"
"$SRMESH" convert --quiet "$T/e.obj" "$T/e.off"
head -2 "$T/e.off" | tail -1 > "$T/counts2"
check "STL welds back to the same counts" cmp -s "$T/counts1" "$T/counts2"
check "--quiet prints nothing" test "$("$SRMESH" convert --quiet "$T/a.off" "$T/q.obj" 2>&1)" = ""

# bad input: exit 1, message with file and line; an existing output stays as it was
printf 'OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n' > "$T/bad.off"
cp "$T/a.obj" "$T/keep.obj"
check "broken input exits 1" test "$(status "$SRMESH" convert "$T/bad.off" "$T/keep.obj")" = 1
check "message names file and line" grep -q "bad.off:4: non-numeric token 'zero'" "$T/err"
check "existing output untouched" cmp -s "$T/a.obj" "$T/keep.obj"
check "missing input exits 1" test "$(status "$SRMESH" convert "$T/none.off" "$T/x.obj")" = 1
check "missing input message" grep -q "cannot open" "$T/err"
check "bad model spec exits 1" test "$(status "$SRMESH" convert @nonsense "$T/x.obj")" = 1
check "no stray files" test -z "$(ls "$T" | grep -E 'tmp|x\.obj')"

if [ "$fails" -ne 0 ]; then echo "$fails check(s) failed"; exit 1; fi
echo "all convert checks passed"
