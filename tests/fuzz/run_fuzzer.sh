#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time (the CTest test fuzz.NAME).
# Usage: run_fuzzer.sh BINARY SEED_DIR WORK_DIR SECONDS
# Every run starts from the checked-in seeds in SEED_DIR (read, not written);
# the inputs it finds go to a fresh WORK_DIR/corpus. (Keeping them across runs
# made each 25 s run spend most of its time re-reading thousands of inputs.) A crash, sanitizer report, leak, timeout or broken invariant leaves
# its input in WORK_DIR/artifacts/ and fails the test. The last line reports
# executions (libFuzzer's final stats).
set -euo pipefail
bin=$1 seeds=$2 work=$3 seconds=$4
[ -x "$bin" ] || { echo "FAIL: $bin not built (the fuzz.build test builds it: cmake --build --preset fuzz)"; exit 1; }
[ -d "$seeds" ] || { echo "FAIL: no seed corpus $seeds"; exit 1; }
rm -rf "$work/corpus"
mkdir -p "$work/corpus" "$work/artifacts"
log=$work/last_run.log
rc=0
# -rss_limit_mb / -timeout: a target that eats memory or hangs on one input is a finding too.
"$bin" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" "$work/corpus" "$seeds" > "$log" 2>&1 || rc=$?
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
inputs=$(find "$work/corpus" -type f | wc -l)
if [ "$rc" -ne 0 ]; then
  tail -n 60 "$log"
  echo "FAIL: $(basename "$bin") exited with $rc after ${runs:-?} runs; input kept in $work/artifacts/"
  exit 1
fi
echo "$(basename "$bin"): ${runs:-?} runs in ${seconds} s (${rate:-?} exec/s), ${cov:-cov ?}, ${inputs} new inputs"
