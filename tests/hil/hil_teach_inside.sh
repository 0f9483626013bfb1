#!/usr/bin/env bash
# Runs where vcan0 exists (host or the vcan VM, via tools/with-vcan): ilc-sim
# (the cell's nodes) and ilc-train (the controller) as two processes on the
# interface; ilc-train first records the demonstration (--record-demo: the
# world node plays the teacher), then trains from the recording (--demo).
#
# Usage: hil_teach_inside.sh WORK ILC_SIM ILC_TRAIN CONFIG TRIALS
# Writes WORK/vcan_demo.csv, WORK/vcan_teach/ (the training's results),
# WORK/sim.out, WORK/record.out, WORK/train.out, WORK/where.
set -euo pipefail
work=$1 sim=$2 train=$3 conf=$4 trials=$5
iface=${ILC_VCAN_IFACE:-vcan0}
echo "${ILC_VCAN_WHERE:-host} $(uname -r)" > "$work/where"

spid=
cleanup() { [ -n "$spid" ] && kill -TERM "$spid" 2>/dev/null || true; }
trap cleanup EXIT
# The drives wait 1 s for a set-point and for the master's heartbeat (not 60 / 150 ms):
# stalls of the emulated VM (TCG) on a loaded host (seen: 21-90 ms) tripped both (EMCY
# 0x8250, 0x8130) in a trial. What this test checks is the recording and the training
# over the bus; the timeouts themselves are tested in-process (tests/sim, tests/canopen).
"$sim" --can "$iface" --config "$conf" --rpdo-timeout-ms 1000 --master-timeout-ms 1000 > "$work/sim.out" 2>&1 &
spid=$!

rc=0
"$train" --can "$iface" --config "$conf" --period 0 --record-demo "$work/vcan_demo.csv" > "$work/record.out" 2>&1 || rc=$?
echo "ilc-train --record-demo: exit $rc" >> "$work/where"
if [ "$rc" -eq 0 ]; then
  "$train" --can "$iface" --config "$conf" --period 0 --quiet --demo "$work/vcan_demo.csv" --trials "$trials" \
    --methods ilc,broyden --out "$work/vcan_teach" > "$work/train.out" 2>&1 || rc=$?
  echo "ilc-train --demo: exit $rc" >> "$work/where"
fi
kill -TERM "$spid"
wait "$spid" || echo "ilc-sim exited with $?" >> "$work/sim.out"
spid=
trap - EXIT
exit "$rc"
