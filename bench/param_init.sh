#!/usr/bin/env bash
# Benchmark of the initial parameterization (issue 4): `srmesh parameterize` on the bunny
# (--base 149) and the horse (--base 180); the time of srm_param_init alone (JSON
# "seconds_init": tile loops, boundary runs, one KLU mean-value solve per tile, unmapping) and
# of the whole command, median of 3 runs each, plus the invariants it reports.
# Usage: bash bench/param_init.sh [path/to/srmesh] [threads]   (default build/srmesh, all cores)
# Build Release first (make build, or cmake -DCMAKE_BUILD_TYPE=Release).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../build/srmesh}
threads=${2:-0}
models=$here/../../shared/models
[ -x "$bin" ] || { echo "no srmesh binary at $bin" >&2; exit 1; }
[ -d "$models" ] || { echo "no $models: skipping" >&2; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[ "$threads" != 0 ] && export OMP_NUM_THREADS=$threads

# top KEY FILE: the value of a top-level JSON key
top() {
    awk -v k="\"$1\":" '$1 == k { v = $2; sub(/,$/, "", v); print v; exit }' "$2"
}

median() { printf '%s\n' "$@" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }

for spec in "bunny.obj 149" "horse.off 180"; do
    set -- $spec
    file=$models/$1
    [ -f "$file" ] || { echo "no $file: skipped"; continue; }
    init=() total=()
    for run in 1 2 3; do
        "$bin" parameterize "$file" --base "$2" -o "$tmp/out.obj" --json >"$tmp/out.json"
        init+=("$(top seconds_init "$tmp/out.json")")
        total+=("$(top seconds "$tmp/out.json")")
    done
    echo "$1 --base $2: tiles $(top tiles "$tmp/out.json"), vertices $(top vertices "$tmp/out.json"),"\
        "free $(top free_vertices "$tmp/out.json"), largest tile system $(top largest_system "$tmp/out.json")"
    echo "  init runs ${init[*]} s, median $(median "${init[@]}") s;"\
        "whole command runs ${total[*]} s, median $(median "${total[@]}") s"
    echo "  tile_flipped $(top tile_flipped_triangles "$tmp/out.json"), tile_degenerate"\
        "$(top tile_degenerate_triangles "$tmp/out.json"), boundary_ears $(top boundary_ears "$tmp/out.json"),"\
        "flipped (all charts) $(top flipped_triangles "$tmp/out.json"), degenerate $(top degenerate_triangles "$tmp/out.json")"\
        "of $(top chart_triangles "$tmp/out.json"), relaxed tiles $(top relaxed_tiles "$tmp/out.json")"
done
