#!/usr/bin/env bash
# ilc-train --loopback (the simulated cell on a second thread, real time, the
# two sides woken by the bus like two processes) must produce the same trial
# table as ilc-demo's single-threaded in-process bus: the cycle does not depend
# on timing. Also runs it at a 20 ms period (absolute deadlines) for one trial,
# and without the world node (the return through the drives), lockstep, also
# configured over SDO by the simulated cell's cell file (hal/cells/ilc-sim.cell:
# the standard CiA 402 PDO layout, mapped at boot).
#
# Usage: run_threaded_loopback.sh BIN_DIR CONFIG WORK [EMULATOR...]
# (a cross build passes its CMAKE_CROSSCOMPILING_EMULATOR, e.g. qemu-aarch64 -L /usr/aarch64-linux-gnu)
set -euo pipefail
bin=$1 conf=$2 work=$3
shift 3
emu=("$@")
rm -rf "$work"
mkdir -p "$work"
run=(--config "$conf" --trials 3 --methods ilc,broyden --quiet)
${emu[@]+"${emu[@]}"} "$bin/tools/experiment/ilc-demo" "${run[@]}" --out "$work/in_process" > /dev/null
${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-train" --loopback "${run[@]}" --out "$work/threads" --log "$work/threads.log" > "$work/threads.out"
${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-log-check" --quiet --max-heartbeat-gap 150 "$work/threads.log"
for f in "$work"/in_process/*.csv "$work/in_process/summary.txt"; do
  cmp "$f" "$work/threads/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs"; exit 1; }
done
echo "lockstep over the threaded loopback bus: identical results"
${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-train" --loopback --config "$conf" --trials 1 --methods broyden --period 20 --quiet \
  --out "$work/threads20" --log "$work/threads20.log" > "$work/threads20.out"
${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-log-check" --quiet --max-heartbeat-gap 150 "$work/threads20.log"
${emu[@]+"${emu[@]}"} "$bin/tools/experiment/ilc-demo" --config "$conf" --trials 1 --methods broyden --quiet --out "$work/in_process1" > /dev/null
cmp "$work/in_process1/trials.csv" "$work/threads20/trials.csv" || { echo "FAIL: 20 ms run differs"; exit 1; }
echo "20 ms period over the threaded loopback bus: identical results"
${emu[@]+"${emu[@]}"} "$bin/tools/experiment/ilc-demo" "${run[@]}" --reset drives --out "$work/in_process_drives" > /dev/null
${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-train" --loopback "${run[@]}" --reset drives --out "$work/threads_drives" \
  --log "$work/threads_drives.log" > "$work/threads_drives.out"
${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-log-check" --quiet --max-heartbeat-gap 150 --no-world-node "$work/threads_drives.log"
for f in "$work"/in_process_drives/*.csv "$work/in_process_drives/summary.txt"; do
  cmp "$f" "$work/threads_drives/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs (reset through the drives)"; exit 1; }
done
echo "reset through the drives over the threaded loopback bus: identical results"
# The simulated cell's file without its 10 ms synchronous window: on this shared machine the cell's
# thread can be held up that long, and what this checks is the equality, not timing (the window
# itself is tested in-process, canopen.CanopenCell.AStandardLayoutReplyDelayed...).
cell_file=$work/ilc-sim.cell
sed -e 's/^sync_window_us = 10000/sync_window_us = 0/' "$(cd "$(dirname "$conf")/../.." && pwd)/hal/cells/ilc-sim.cell" > "$cell_file"
grep -q '^sync_window_us = 0' "$cell_file" || { echo "FAIL: could not adapt the cell file"; exit 1; }
${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-train" --loopback "${run[@]}" --reset drives --cell "$cell_file" \
  --out "$work/threads_cell" --log "$work/threads_cell.log" > "$work/threads_cell.out"
${emu[@]+"${emu[@]}"} "$bin/tools/train/ilc-log-check" --max-heartbeat-gap 150 --no-world-node --standard-layout \
  "$work/threads_cell.log" > "$work/threads_cell.check"
sdo=$(sed -n 's/.*, SDO \([0-9]*\),.*/\1/p' "$work/threads_cell.check")
[ "${sdo:-0}" -gt 308 ] || { echo "FAIL: ${sdo:-no} SDO frames: not the cell file's 154 exchanges and the enable sequences"; cat "$work/threads_cell.check"; exit 1; }
for f in "$work"/in_process_drives/*.csv "$work/in_process_drives/summary.txt"; do
  cmp "$f" "$work/threads_cell/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs (configured by the cell file)"; exit 1; }
done
echo "configured by the cell file over SDO: identical results"
