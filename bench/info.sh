#!/usr/bin/env bash
# Benchmark of `srmesh info` (issue 2): the Stanford dragon (../shared/models/dragon.off, 437 645
# vertices, 871 414 faces, 32 MB ASCII OFF), whole process, median of 3 runs; peak RSS and CPU
# time via /usr/bin/time -v when available; the read/analysis split from `info --timing`.
# Writes bench/results/info.md (or the file given as $2).
# Usage: bash bench/info.sh [path/to/srmesh] [results.md]   (default build/srmesh)
# Build Release first (make build, or cmake -DCMAKE_BUILD_TYPE=Release).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../build/srmesh}
result=${2:-$here/results/info.md}
model=$here/../../shared/models/dragon.off
[ -x "$bin" ] || { echo "no srmesh binary at $bin" >&2; exit 1; }
[ -f "$model" ] || { echo "no $model: skipping" >&2; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bytes=$(wc -c <"$model")

timer=()
[ -x /usr/bin/time ] && timer=(/usr/bin/time -v -o "$tmp/time")
walls=() cpus=() rss=() splits=()
for run in 1 2 3; do
    start=$(date +%s.%N)
    "${timer[@]}" "$bin" info "$model" --timing >"$tmp/out" 2>"$tmp/err"
    end=$(date +%s.%N)
    walls+=("$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')")
    splits+=("$(grep '^srmesh info:' "$tmp/err" | sed 's/^srmesh info: //')")
    if [ -f "$tmp/time" ]; then
        cpus+=("$(awk -F': ' '/User time/ { u = $2 } /System time/ { s = $2 } END { printf "%.2f", u + s }' "$tmp/time")")
        rss+=("$(awk -F': ' '/Maximum resident/ { printf "%.0f", $2 / 1024 }' "$tmp/time")")
    fi
done
median=$(printf '%s\n' "${walls[@]}" | sort -n | sed -n 2p)
mbps=$(awk -v b="$bytes" -v t="$median" 'BEGIN { printf "%.1f", b / 1e6 / t }')
cpu_median=n/a rss_max=n/a cpu_mbps=n/a
if [ ${#cpus[@]} -gt 0 ]; then
    cpu_median=$(printf '%s\n' "${cpus[@]}" | sort -n | sed -n 2p)
    rss_max=$(printf '%s\n' "${rss[@]}" | sort -n | tail -1)
    cpu_mbps=$(awk -v b="$bytes" -v t="$cpu_median" 'BEGIN { printf "%.1f", b / 1e6 / t }')
fi
cpu_model=$(awk -F': ' '/model name/ { print $2; exit }' /proc/cpuinfo 2>/dev/null || echo unknown)
load=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)

echo "runs (wall s): ${walls[*]}; median $median s = $mbps MB/s; CPU (user+sys) median $cpu_median s; peak RSS $rss_max MB"
mkdir -p "$(dirname "$result")"
{
    echo "# \`srmesh info\` benchmark (issue 2)"
    echo
    echo "Command: \`bash bench/info.sh $bin\` — \`srmesh info ../shared/models/dragon.off\` as a whole"
    echo "process (read the $bytes-byte ASCII OFF, analyze, print), 3 runs."
    echo
    echo "Machine: $(nproc) cores, $cpu_model; load average during the runs: $load"
    echo "(the machine is shared with other engineers, so wall times are inflated; CPU time is the"
    echo "steadier number)."
    echo
    echo "| date (UTC) | runs (wall, s) | median wall (s) | MB/s (wall) | CPU user+sys median (s) | MB/s (CPU) | peak RSS (MB) |"
    echo "|---|---|---|---|---|---|---|"
    echo "| $(date -u '+%Y-%m-%d %H:%M') | ${walls[*]} | $median | $mbps | $cpu_median | $cpu_mbps | $rss_max |"
    echo
    echo "Read / analysis split reported by \`srmesh info --timing\` (wall, with process CPU time):"
    echo
    for s in "${splits[@]}"; do echo "- $s"; done
    echo
    echo "Output of the last run:"
    echo
    echo '```'
    cat "$tmp/out"
    echo '```'
} >"$result"
echo "wrote $result"
