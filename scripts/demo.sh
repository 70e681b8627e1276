#!/usr/bin/env bash
# The main job on a built-in model (make run): writes its results under OUT.
set -euo pipefail
bin=${1:-build/srmesh}
out=${2:-out}
mkdir -p "$out"
"$bin" info @bumpy
"$bin" info @bumpy --json > "$out/bumpy-info.json"
"$bin" convert @bumpy "$out/bumpy.ply"
echo "wrote $out/bumpy-info.json and $out/bumpy.ply"
