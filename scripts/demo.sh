#!/usr/bin/env bash
# The main job on a built-in model (make run), writing its results under OUT. Until the
# remesher exists it validates the bumpy sphere: `srmesh info` in text and JSON, the mesh as
# PLY, and a picture of it. Usage: scripts/demo.sh [path/to/srmesh] [OUT]
set -euo pipefail
bin=${1:-build/srmesh}
out=${2:-out}
model=@bumpy
mkdir -p "$out"
"$bin" info "$model" | tee "$out/bumpy-info.txt"
"$bin" info "$model" --json >"$out/bumpy-info.json"
"$bin" convert "$model" "$out/bumpy.ply"
written="$out/bumpy-info.txt $out/bumpy-info.json $out/bumpy.ply"
if "$bin" render --help >/dev/null 2>&1; then
    "$bin" render "$model" -o "$out/bumpy.png" --view iso --size 800x800 --wireframe
    written="$written $out/bumpy.png"
fi
echo "wrote $written"
