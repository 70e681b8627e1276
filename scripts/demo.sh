#!/usr/bin/env bash
# The main job on a built-in model (make run): remeshes the bumpy sphere into a semi-regular
# mesh with 100 base vertices at level 4, writes every level, the base mesh, the tiles, the
# statistics and the parameterization under OUT, measures the distance to the input, and draws
# the pictures of every stage. Usage: scripts/demo.sh [path/to/srmesh] [OUT]
set -euo pipefail
bin=${1:-build/srmesh}
out=${2:-out}
model=@bumpy
mkdir -p "$out"
"$bin" info "$model" | tee "$out/bumpy-info.txt"
"$bin" remesh "$model" -o "$out/bumpy-remesh.obj" --base 100 --level 4 --all-levels \
    --save-base "$out/bumpy-base.obj" --save-tiles "$out/bumpy-tiles.ply" \
    --stats "$out/bumpy-remesh.json"
"$bin" parameterize "$model" --base 100 -o "$out/bumpy-param.obj" -q
echo "distance of level 4 to the input:"
"$bin" compare "$model" "$out/bumpy-remesh.obj" | tee "$out/bumpy-compare.txt"
"$bin" quality "$out/bumpy-remesh.obj" --png "$out/bumpy-quality.png" >"$out/bumpy-quality.txt"
scripts/pictures.sh "$bin" "$out"
echo "wrote $out/: bumpy-remesh.{0..4}.obj (levels), bumpy-remesh.obj (level 4), bumpy-base.obj," \
     "bumpy-tiles.ply, bumpy-remesh.json (statistics), bumpy-param.obj, pictures *.png"
