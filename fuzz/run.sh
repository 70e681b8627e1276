#!/usr/bin/env bash
# fuzz/run.sh BUILD_DIR SECONDS: runs every reader's libFuzzer harness for SECONDS on a copy
# of its seed corpus (fuzz/corpus/<format>, with fuzz/<format>.dict). Exits non-zero when any
# harness finds a crash, leak, timeout or out-of-memory; the reproducer is kept in
# BUILD_DIR/fuzz-artifacts/.
set -uo pipefail
BUILD=${1:?usage: fuzz/run.sh BUILD_DIR SECONDS}
SECS=${2:-30}
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
ARTIFACTS="$BUILD/fuzz-artifacts"
mkdir -p "$ARTIFACTS"
status=0
for fmt in obj off ply stl; do
  bin="$BUILD/fuzz/fuzz_$fmt"
  if [ ! -x "$bin" ]; then echo "fuzz: $bin not built"; status=1; continue; fi
  cp -r "$HERE/corpus/$fmt" "$WORK/$fmt"
  seeds=$(ls "$WORK/$fmt" | wc -l)
  dict=()
  [ -f "$HERE/$fmt.dict" ] && dict=(-dict="$HERE/$fmt.dict")
  if "$bin" "$WORK/$fmt" "${dict[@]}" -max_total_time="$SECS" -timeout=10 -rss_limit_mb=2048 \
       -malloc_limit_mb=1024 -max_len=16384 -print_final_stats=1 \
       -artifact_prefix="$ARTIFACTS/${fmt}-" >"$WORK/$fmt.log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$WORK/$fmt.log" | grep -o '[0-9]*$')
    echo "fuzz_$fmt: ok, ${runs:-?} runs in ${SECS}s, corpus $seeds -> $(ls "$WORK/$fmt" | wc -l) inputs"
  else
    echo "fuzz_$fmt: FAILED (reproducer in $ARTIFACTS)"
    grep -E "ERROR|SUMMARY|Test unit written|runtime error" "$WORK/$fmt.log" | head -20
    status=1
  fi
done
exit $status
