#!/usr/bin/env bash
# ilc-sim and ilc-train refuse bad input with a clear message and the
# documented exit status, before touching any bus or file.
# Usage: check_cli.sh BIN_DIR WORK [EMULATOR...]
set -uo pipefail
bin=$1 work=$2
shift 2
emu=("$@")
sim=$bin/tools/sim_node/ilc-sim train=$bin/tools/train/ilc-train check=$bin/tools/train/ilc-log-check
rm -rf "$work"; mkdir -p "$work"
fails=0
expect() {  # expect STATUS PATTERN CMD...
  local want=$1 pattern=$2; shift 2
  local out rc
  out=$(${emu[@]+"${emu[@]}"} "$@" 2>&1); rc=$?
  if [ "$rc" -ne "$want" ] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAIL: '$*' -> exit $rc (want $want), output: $out"
    fails=$((fails + 1))
  fi
}
expect 0 "usage: ilc-sim" "$sim" --help
expect 0 "usage: ilc-train" "$train" --help
expect 2 "is required" "$sim"
expect 2 "unknown option '--bogus'" "$sim" --can vcan0 --bogus
expect 2 "ilc.f" "$sim" --can vcan0 --set ilc.f=-3
expect 2 "needs a value" "$sim" --can
expect 2 "milliseconds" "$sim" --can vcan0 --rpdo-timeout-ms 0
expect 2 "exactly one of" "$train"
expect 2 "exactly one of" "$train" --can vcan0 --loopback
expect 2 "whole number" "$train" --loopback --period -1
expect 2 "whole number" "$train" --loopback --period 20ms
expect 2 "sim.noise_px" "$train" --loopback --noise-px -1 --out "$work/never"
expect 2 "needs --loopback" "$train" --can vcan0 --sim-timing x.csv
# A cell file that cannot be read or does not parse is refused before the bus is touched.
printf '[drive 1]\nmode = 3\n' > "$work/bad.cell"
expect 2 "bad.cell: line 2: mode: only csv" "$train" --can vcan0 --cell "$work/bad.cell"
expect 2 "cannot read $work/none.cell" "$train" --can vcan0 --cell "$work/none.cell"
# A cell file of the other camera count than cell.cameras is refused before the bus is touched:
# [camera2] (a second camera, node 0x12) needs cell.cameras = 2, its absence cell.cameras = 1.
cells=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../hal/cells" && pwd)
expect 2 "ilc-sim-two-cameras.cell has \[camera2\], a cell of two cameras, but cell.cameras is 1" \
  "$train" --can vcan0 --reset drives --cell "$cells/ilc-sim-two-cameras.cell" --out "$work/never"
expect 2 "ilc-sim.cell has no \[camera2\], a cell of one camera, but cell.cameras is 2" \
  "$train" --loopback --set cell.cameras=2 --cell "$cells/ilc-sim.cell" --out "$work/never"
expect 2 "--cameras expects a whole number in 1..2" "$check" --cameras 3 x.log
# A teacher file that does not parse, or a teacher the drives cannot follow, is refused before the bus is touched.
printf 'start_s,duration_s,d1,d2,d3,d4,d5,d6\n0,1.6,0.3,0.35\n' > "$work/short_row.csv"
printf 'start_s,duration_s,d1,d2,d3,d4,d5,d6\n0,0.5,1.2,0,0,0,0,0\n' > "$work/too_fast.csv"
expect 2 "short_row.csv:2: 4 cells, expected 8" "$sim" --can vcan0 --set sim.demonstration="$work/short_row.csv"
expect 2 "short_row.csv:2: 4 cells, expected 8" "$train" --loopback --set sim.demonstration="$work/short_row.csv" --out "$work/never"
expect 2 "too fast for the drives: joint 1 speed" "$sim" --can vcan0 --set sim.demonstration="$work/too_fast.csv"
expect 2 "too fast for the drives: joint 1 speed" "$train" --loopback --set sim.demonstration="$work/too_fast.csv" --out "$work/never"
expect 2 "too fast for the drives: acceleration" "$train" --loopback --set sim.drive_accel_limit=1 --out "$work/never"
expect 2 "is a directory" "$train" --loopback --config "$work" --out "$work/never"
expect 2 "is a directory" "$sim" --can vcan0 --config "$work"
expect 2 "cannot read" "$check" "$work/missing.log"
expect 2 "no log given" "$check"
# Teaching (docs/teach.md): a bad recorded demonstration or bounds file is refused before anything runs,
# naming the file, line and column; a recording that cannot be written is an error (exit 4), the old file kept.
printf 't_s,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px,u4_px,v4_px\n0,1,2,3,4,5,6,7,8\n0.02,1,2,3,x,5,6,7,8\n' > "$work/bad_demo.csv"
expect 2 "bad_demo.csv:3:5 (v2_px): 'x' is not a number" "$train" --loopback --demo "$work/bad_demo.csv" --out "$work/never"
expect 2 "bad_demo.csv:3:5 (v2_px)" "$sim" --can vcan0 --set demo.features="$work/bad_demo.csv"
expect 2 "bounds.file: $work: is a directory" "$train" --loopback --bounds "$work" --out "$work/never"
expect 2 "needs --plant bus --reset world" "$bin/tools/experiment/ilc-demo" --record-demo "$work/d.csv" --reset drives
${emu[@]+"${emu[@]}"} "$bin/tools/experiment/ilc-demo" --record-demo "$work/demo.csv" --quiet > /dev/null 2>&1 ||
  { echo "FAIL: ilc-demo --record-demo"; fails=$((fails + 1)); }
expect 2 "give the bounds (23) with bounds.file" "$train" --can vcan0 --reset drives --demo "$work/demo.csv" --out "$work/never"
cp "$work/demo.csv" "$work/demo_before.csv"
expect 4 "demo_dir_missing" "$bin/tools/experiment/ilc-demo" --record-demo "$work/demo_dir_missing/d.csv"
expect 0 "recorded 251 samples" "$train" --loopback --record-demo "$work/demo.csv"
cmp -s "$work/demo.csv" "$work/demo_before.csv" ||
  { echo "FAIL: ilc-train --loopback --record-demo differs from ilc-demo --record-demo"; fails=$((fails + 1)); }
[ ! -e "$work/never" ] || { echo "FAIL: a refused run created its output directory"; fails=$((fails + 1)); }
# Without SocketCAN in this kernel (or without the interface) the error says what to do.
if ! ip link show vcan0 > /dev/null 2>&1; then
  expect 3 "cannot open" "$sim" --can vcan0 --quiet
  expect 3 "cannot open" "$train" --can vcan0 --quiet --out "$work/never2"
fi
echo "$fails failure(s)"
[ "$fails" -eq 0 ]
