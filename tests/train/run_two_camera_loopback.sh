#!/usr/bin/env bash
# ilc-train --loopback with cell.cameras = 2 (the simulated cell of two cameras
# on a second thread: nodes 0x10 and 0x12, 16 features) gives ilc-demo's files
# with the same settings over its single-threaded in-process bus: with the
# world node, through the drives configured by the two-camera cell file
# (hal/cells/ilc-sim-two-cameras.cell, standard layout), with --probe (the
# 16 x 6 Jacobian measured over the bus) and for --record-demo (both cameras'
# columns). The logs pass ilc-log-check --cameras 2 and fail the one-camera
# check (0x12's frames are on the bus), and the two-camera results are not the
# one-camera ones (the setting reached the runner).
#
# Usage: run_two_camera_loopback.sh BIN_DIR CONFIG WORK [EMULATOR...]
set -euo pipefail
bin=$1 conf=$2 work=$3
shift 3
emu=("$@")
demo() { ${emu[@]+"${emu[@]}"} "$bin/tools/experiment/ilc-demo" "$@"; }
train() { ${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-train" "$@"; }
check() { ${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-log-check" "$@"; }
same() {  # same REFERENCE_DIR RUN_DIR WHAT: every csv and summary.txt identical
  for f in "$1"/*.csv "$1/summary.txt"; do
    cmp "$f" "$2/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs ($3)"; exit 1; }
  done
}
rm -rf "$work"
mkdir -p "$work"
run=(--config "$conf" --trials 3 --methods ilc,broyden --quiet --set cell.cameras=2)

demo "${run[@]}" --out "$work/in_process" > /dev/null
train --loopback "${run[@]}" --out "$work/threads" --log "$work/threads.log" > "$work/threads.out"
check --max-heartbeat-gap 150 --cameras 2 "$work/threads.log" > "$work/threads.check" \
  || { cat "$work/threads.check"; echo "FAIL: the two-camera log check"; exit 1; }
grep -Eq '^camera 2 heartbeats: 12:[1-9]' "$work/threads.check" || { echo "FAIL: no heartbeats of 0x12"; exit 1; }
if check --quiet --max-heartbeat-gap 150 "$work/threads.log" > /dev/null; then
  echo "FAIL: the log passes the one-camera check: no second camera on the bus"; exit 1
fi
same "$work/in_process" "$work/threads" "world node"
demo --config "$conf" --trials 3 --methods ilc,broyden --quiet --out "$work/one_camera" > /dev/null
if cmp -s "$work/one_camera/trials.csv" "$work/threads/trials.csv"; then
  echo "FAIL: the two-camera trials.csv is the one-camera one"; exit 1
fi
echo "two cameras, world node, over the threaded loopback bus: identical results"

# Through the drives, configured over SDO by the two-camera cell file, without its 10 ms
# synchronous window (this shared machine can hold the cell's thread up that long; the
# window is tested in-process).
cell_file=$work/ilc-sim-two-cameras.cell
sed -e 's/^sync_window_us = 10000/sync_window_us = 0/' "$(cd "$(dirname "$conf")/../.." && pwd)/hal/cells/ilc-sim-two-cameras.cell" > "$cell_file"
grep -q '^sync_window_us = 0' "$cell_file" && grep -q '^\[camera2\]' "$cell_file" || { echo "FAIL: could not adapt the cell file"; exit 1; }
demo "${run[@]}" --reset drives --out "$work/in_process_drives" > /dev/null
train --loopback "${run[@]}" --reset drives --cell "$cell_file" --out "$work/threads_cell" --log "$work/threads_cell.log" \
  > "$work/threads_cell.out"
check --max-heartbeat-gap 150 --cameras 2 --no-world-node --standard-layout "$work/threads_cell.log" > "$work/threads_cell.check" \
  || { cat "$work/threads_cell.check"; echo "FAIL: the two-camera log check (cell file)"; exit 1; }
grep -q ' 612#40001000' "$work/threads_cell.log" || { echo "FAIL: the cell file's identity check of 0x12 is not in the log"; exit 1; }
same "$work/in_process_drives" "$work/threads_cell" "reset through the drives, configured by the cell file"
echo "two cameras, through the drives, configured by the cell file: identical results"

# The probe: the 16 x 6 Jacobian measured over the bus, then one trial from it.
probe=(--config "$conf" --trials 1 --methods ilc --quiet --set cell.cameras=2)
demo "${probe[@]}" --probe "$work/probe_in_process.csv" --out "$work/probe_in_process" > /dev/null
train --loopback "${probe[@]}" --probe "$work/probe_threads.csv" --out "$work/probe_threads" > /dev/null
cmp "$work/probe_in_process.csv" "$work/probe_threads.csv" || { echo "FAIL: the probes' bounds files differ"; exit 1; }
same "$work/probe_in_process" "$work/probe_threads" "probe"
echo "two cameras, probe: identical bounds files and results"

# The teach through both cameras.
demo --config "$conf" --set cell.cameras=2 --record-demo "$work/teach_in_process.csv" --quiet
train --loopback --config "$conf" --set cell.cameras=2 --record-demo "$work/teach_threads.csv" --quiet
cmp "$work/teach_in_process.csv" "$work/teach_threads.csv" || { echo "FAIL: the recordings differ"; exit 1; }
head -1 "$work/teach_threads.csv" | grep -q ',c2v4_px' || { echo "FAIL: the recording has no camera 2 columns"; exit 1; }
echo "two cameras, --record-demo: identical recordings with camera 2's columns"
