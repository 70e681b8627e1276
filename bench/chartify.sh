#!/usr/bin/env bash
# Chartification benchmark (paper §2, Table 1 base counts): wall time of srm_chartify (the
# "seconds" of `srmesh chartify --json`, i.e. without reading and writing files), final base
# vertex count and iterations for bunny (N = 149), horse (180) and 3holes (27, the paper's
# Holes3); median of 3 runs of a Release build. Writes bench/results/chartify.md.
# Usage: bench/chartify.sh [BUILD_DIR] [SRMESH_BINARY]
#   BUILD_DIR defaults to build-chart-rel (configured and built here, Release);
#   SRMESH_BINARY skips the build and uses that binary.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-chart-rel}
bin=${2:-}
models=${SRM_MODELS_DIR:-$root/../shared/models}
out=$root/bench/results/chartify.md
if [ -z "$bin" ]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSRM_BUILD_TESTS=OFF >/dev/null
    cmake --build "$build" -j2 --target srmesh >/dev/null
    bin=$build/srmesh
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

field() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }

{
    echo "# Chartification benchmark"
    echo
    echo "\`bench/chartify.sh\` — $(date -u +%Y-%m-%d), commit $(git -C "$root" rev-parse --short HEAD)."
    echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores (shared with other jobs"
    echo "while measured), $(uname -sr). Release build, default options (normal-eps 0.2, seed 1)."
    echo "Time: srm_chartify only (tiling, checks, repairs, Lloyd, base mesh and its validation),"
    echo "median of 3 runs."
    echo
    echo "| model | input V | N requested | base vertices | base faces | iterations | seeds added (EB/NZ/MB/SC/MN/normal) | converged | time (s) |"
    echo "|---|---|---|---|---|---|---|---|---|"
} >"$out"

for spec in bunny.obj:149 horse.off:180 3holes.off:27; do
    file=${spec%%:*} n=${spec##*:}
    [ -f "$models/$file" ] || { echo "| $file | (absent) |||||||" >>"$out"; continue; }
    times=()
    for run in 1 2 3; do
        "$bin" chartify "$models/$file" --base "$n" -o "$tmp/base.obj" --json >"$tmp/r$run.json"
        times+=("$(field "$tmp/r$run.json" seconds)")
    done
    median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p)
    j=$tmp/r1.json
    added=$(python3 -c 'import json,sys; a=json.load(open(sys.argv[1]))["seeds_added"]; print("/".join(str(a[k]) for k in ["EB","NZ","MB","SC","MN","normal"]))' "$j")
    printf '| %s | %s | %s | %s | %s | %s | %s | %s | %.3f |\n' "$file" "$(field "$j" vertices)" "$n" \
        "$(field "$j" base_vertices)" "$(field "$j" base_faces)" "$(field "$j" iterations)" "$added" \
        "$(field "$j" converged)" "$median" >>"$out"
done
cat "$out"
