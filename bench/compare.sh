#!/usr/bin/env bash
# Benchmark of `srmesh compare` (issue 6): the bunny against itself scaled by 1.001 about its
# bounding-box centre, 1M samples per direction, median wall time of 3 runs.
# Usage: bash bench/compare.sh [path/to/srmesh] [threads]   (default build/srmesh, all cores)
# Build Release first (make build, or cmake -DCMAKE_BUILD_TYPE=Release).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../build/srmesh}
threads=${2:-0}
model=$here/../../shared/models/bunny.obj
[ -x "$bin" ] || { echo "no srmesh binary at $bin" >&2; exit 1; }
[ -f "$model" ] || { echo "no $model: skipping" >&2; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Scale the 'v' lines about the bounding-box centre; faces are copied unchanged.
awk 'NR == FNR { if ($1 == "v") { for (k = 2; k <= 4; k++) { if (!(k in lo) || $k < lo[k]) lo[k] = $k;
                                                          if (!(k in hi) || $k > hi[k]) hi[k] = $k } }
                 next }
     $1 == "v" { printf "v"; for (k = 2; k <= 4; k++) { c = (lo[k] + hi[k]) / 2; printf " %.17g", c + 1.001 * ($k - c) }
                 printf "\n"; next }
     { print }' "$model" "$model" >"$tmp/bunny1001.obj"

args=(compare "$model" "$tmp/bunny1001.obj" --samples 1000000 --json)
[ "$threads" != 0 ] && args+=(--threads "$threads")
times=()
for run in 1 2 3; do
    start=$(date +%s.%N)
    "$bin" "${args[@]}" >"$tmp/out.json"
    end=$(date +%s.%N)
    times+=("$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')")
done
median=$(printf '%s\n' "${times[@]}" | sort -n | sed -n 2p)
echo "runs (s): ${times[*]}"
echo "median wall time (s): $median"
grep -E '^  "(diag|max|mean|rms|psnr|samples|seconds)"' "$tmp/out.json"
