#!/usr/bin/env bash
# Benchmark of the parameterization optimizer (issue 7; paper §4.3, whose bottleneck it was):
# `srmesh remesh --level 4` on bunny (--base 149) and horse (--base 180) with --passes 0 and
# --passes 1, reporting the optimizer's wall time for one pass (seconds.optimize), J before and
# after, rejected regions, flipped (triangle, chart) pairs of the parameterization (param.
# flipped_triangles), the process CPU time, and the two-sided distance of each remesh to
# its input (`srmesh compare`, 1M samples per direction), which the optimization should lower.
# Usage: bash bench/optimize.sh [path/to/srmesh] [threads]   (default build/srmesh, all cores)
# Build Release first (make build, or cmake -DCMAKE_BUILD_TYPE=Release).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../build/srmesh}
threads=${2:-0}
models=$here/../../shared/models
[ -x "$bin" ] || { echo "no srmesh binary at $bin" >&2; exit 1; }
targs=()
[ "$threads" != 0 ] && targs=(--threads "$threads")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

json_field() { # json_field FILE KEY: the first number after "KEY":
    grep -o "\"$2\": *[-0-9.e+]*" "$1" | head -1 | sed 's/.*: *//'
}

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg), cores: $(nproc), threads: $threads"
printf '%-6s %-6s %6s %6s %10s %12s %12s %8s %7s %9s %11s %11s\n' model passes base edges optimize_s \
    J_initial J_final rejected flipped cpu_s rms_rel max_rel
for spec in "bunny.obj 149" "horse.off 180"; do
    set -- $spec
    file=$models/$1
    [ -f "$file" ] || { echo "no $file: skipping" >&2; continue; }
    for passes in 0 1; do
        out=$tmp/${1%%.*}_p$passes.obj
        cpu=$( { /usr/bin/time -f '%U %S' "$bin" remesh "$file" -o "$out" --base "$2" --level 4 \
            --passes "$passes" "${targs[@]}" --json -q >"$tmp/remesh.json"; } 2>&1 | tail -1 |
            awk '{ printf "%.2f", $1 + $2 }')
        "$bin" compare "$file" "$out" --samples 1000000 "${targs[@]}" --json -q >"$tmp/compare.json"
        printf '%-6s %-6s %6s %6s %10s %12s %12s %8s %7s %9s %11s %11s\n' "${1%%.*}" "$passes" \
            "$(grep -o '"base": {"vertices": *[0-9]*' "$tmp/remesh.json" | sed 's/.*: *//')" \
            "$(grep -o '"edges": *[0-9]*' "$tmp/remesh.json" | head -1 | sed 's/.*: *//')" \
            "$(json_field "$tmp/remesh.json" optimize)" \
            "$(json_field "$tmp/remesh.json" energy_initial)" \
            "$(json_field "$tmp/remesh.json" energy_final)" \
            "$(json_field "$tmp/remesh.json" rejected_regions)" \
            "$(json_field "$tmp/remesh.json" flipped_triangles)" "$cpu" \
            "$(json_field "$tmp/compare.json" rms_rel)" "$(json_field "$tmp/compare.json" max_rel)"
    done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
