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
"$sim" --can "$iface" --config "$conf" > "$work/sim.out" 2>&1 &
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
