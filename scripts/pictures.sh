#!/usr/bin/env bash
# Pictures of the demo's stages (make pictures): renders each stage's mesh into OUT/*.png with
# `srmesh render`. Pictures whose input files do not exist yet are skipped, so stages can
# add their line before or after their output lands; run `make run` first to produce the
# later stages' inputs in OUT.
#
# Usage: scripts/pictures.sh [SRMESH_BINARY [OUT_DIR]]     (defaults: build/srmesh out)
#
# To add a picture, add one line below:
#   picture NAME.png INPUT [srmesh render options...]
# INPUT and the files after --overlay/--reference must exist (built-in '@models' always do).
set -euo pipefail
bin=${1:-build/srmesh}
out=${2:-out}
size=${PICTURE_SIZE:-1024x1024}
mkdir -p "$out"
made=0
skipped=0

needs_file() { [[ "$1" != @* && ! -e "$1" ]]; }

picture() {
    local name=$1 input=$2
    shift 2
    local args=("$@") missing=""
    needs_file "$input" && missing=$input
    for ((i = 0; i + 1 < ${#args[@]}; i++)); do
        case ${args[i]} in
        --overlay | --reference) needs_file "${args[i + 1]}" && missing=${args[i + 1]} ;;
        esac
    done
    if [ -n "$missing" ]; then
        echo "skip $out/$name ($missing does not exist yet)"
        skipped=$((skipped + 1))
        return
    fi
    "$bin" render "$input" -o "$out/$name" --size "$size" -q "$@"
    echo "wrote $out/$name"
    made=$((made + 1))
}

# ---- the input ----
picture input.png            @bumpy
picture input-wire.png       @bumpy --wireframe
picture input-valence.png    @bumpy --color valence
picture input-grid.png       @bumpy --grid
# ---- later stages: the files scripts/demo.sh writes with
#   srmesh remesh @bumpy -o $out/bumpy-remesh.obj --level 4 --all-levels \
#       --save-base $out/bumpy-base.obj --save-tiles $out/bumpy-tiles.ply
#   srmesh parameterize @bumpy --base 100 -o $out/bumpy-param.obj
# ----
picture tiles.png            "$out/bumpy-tiles.ply" --color tiles --overlay "$out/bumpy-base.obj"
picture base-overlay.png     @bumpy --overlay "$out/bumpy-base.obj"
picture param-checker.png    "$out/bumpy-param.obj" --texture checker
picture level2-wire.png      "$out/bumpy-remesh.2.obj" --wireframe
picture level4-wire.png      "$out/bumpy-remesh.4.obj" --wireframe
picture level2-valence.png   "$out/bumpy-remesh.2.obj" --color valence --wireframe
picture level4-distance.png  "$out/bumpy-remesh.4.obj" --color distance --reference @bumpy

echo "pictures: $made written, $skipped skipped (inputs not there yet) in $out/"
