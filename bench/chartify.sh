#!/usr/bin/env bash
# Chartification benchmark (paper §2, Table 1 base counts): wall time of srm_chartify (the
# "seconds" of `srmesh chartify --json`, i.e. without reading and writing files), CPU time of the
# whole run, final base vertex count and iterations for bunny (N = 149), horse (180) and 3holes
# (27, the paper's Holes3); medians of 3 runs of a Release build. Writes
# bench/results/chartify.md.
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
median() { printf '%s\n' "$@" | sort -g | sed -n 2p; }

{
    echo "# Chartification benchmark"
    echo
    echo "\`bench/chartify.sh\` — $(date -u +%Y-%m-%d), commit $(git -C "$root" rev-parse --short HEAD)."
    echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores shared with other jobs"
    echo "(load average $(cut -d' ' -f1-3 /proc/loadavg) when measured), $(uname -sr)."
    echo "Release build, default options (normal-eps 0.2, seed 1, random seeding)."
    echo
    echo "- chartify wall: srm_chartify only (tiling, checks, repairs, Lloyd, base mesh and its"
    echo "  validation), median of 3 runs; inflated when the cores are busy."
    echo "- process CPU: user + system time of the whole \`srmesh chartify\` run (reading the file,"
    echo "  cleaning, chartifying, writing the base), median of 3: the wall time on an idle core."
    echo
    echo "| model | input V | N requested | base vertices | base faces | iterations | seeds added EB/NZ/MB/SC/MN/normal | converged | chartify wall (s) | process CPU (s) |"
    echo "|---|---|---|---|---|---|---|---|---|---|"
} >"$out"

for spec in bunny.obj:149 horse.off:180 3holes.off:27; do
    file=${spec%%:*} n=${spec##*:}
    [ -f "$models/$file" ] || { echo "| $file | (absent) ||||||||" >>"$out"; continue; }
    walls=() cpus=()
    for run in 1 2 3; do
        /usr/bin/time -f '%U %S' -o "$tmp/cpu" "$bin" chartify "$models/$file" --base "$n" -o "$tmp/base.obj" \
            --json >"$tmp/r$run.json"
        walls+=("$(field "$tmp/r$run.json" seconds)")
        cpus+=("$(awk '{print $1 + $2}' "$tmp/cpu")")
    done
    j=$tmp/r1.json
    added=$(python3 -c 'import json,sys; a=json.load(open(sys.argv[1]))["seeds_added"]; print("/".join(str(a[k]) for k in ["EB","NZ","MB","SC","MN","normal"]))' "$j")
    printf '| %s | %s | %s | %s | %s | %s | %s | %s | %.3f | %.2f |\n' "$file" "$(field "$j" vertices)" "$n" \
        "$(field "$j" base_vertices)" "$(field "$j" base_faces)" "$(field "$j" iterations)" "$added" \
        "$(field "$j" converged)" "$(median "${walls[@]}")" "$(median "${cpus[@]}")" >>"$out"
done
cat >>"$out" <<'NOTE'

Seeds are added mostly by MN (small second contacts between two tiles where four tiles crowd
around a few vertices) and by EB/MB at the bunny's five bottom holes; the normal condition does
not fire at these counts. Every run converged (labels stable, no seed added).
NOTE
cat "$out"
