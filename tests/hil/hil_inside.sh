#!/usr/bin/env bash
# Runs where vcan0 exists (host or the vcan VM, via tools/with-vcan): candump
# captures the bus while ilc-sim (the cell's nodes) and ilc-train (the
# controller) run a short training as two processes on the interface.
#
# Usage: hil_inside.sh WORK ILC_SIM ILC_TRAIN CONFIG [ilc-train options...]
# ILC_HIL_SIM_ARGS (environment): extra ilc-sim options (e.g. --no-world-node);
# ILC_HIL_TRAIN_ARGS: extra ilc-train options of the mismatch run below;
# ILC_HIL_MISMATCH_SET: the setting of that run's ilc-sim (default sim.camera_distance=2.25).
# Writes WORK/vcan.log (candump -L), WORK/train.log (ilc-train's own view),
# WORK/vcan/ (ilc-train's results), WORK/sim.out, WORK/train.out, WORK/where.
set -euo pipefail
work=$1 sim=$2 train=$3 conf=$4
shift 4
iface=${ILC_VCAN_IFACE:-vcan0}
echo "${ILC_VCAN_WHERE:-host} $(uname -r)" > "$work/where"

pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

# candump writes to a local temporary file (in the VM: tmpfs; the 9p share is
# slow under TCG) with a large receive buffer, and reports drops (-d).
capture=$(mktemp /tmp/ilc-hil-candump.XXXXXX)
candump -L -d -r 8388608 "$iface" > "$capture" &
cpid=$!
pids+=("$cpid")
# Wait until candump has its socket (it reads from then on); under TCG this can take a moment.
for _ in $(seq 100); do
  if ls -l "/proc/$cpid/fd" 2>/dev/null | grep -q socket; then break; fi
  sleep 0.05
done
sleep 0.2

# shellcheck disable=SC2086
"$sim" --can "$iface" --config "$conf" ${ILC_HIL_SIM_ARGS:-} --timing "$work/sim_timing.csv" > "$work/sim.out" 2>&1 &
spid=$!
pids+=("$spid")

start=$(date +%s%N)
rc=0
"$train" --can "$iface" --config "$conf" --out "$work/vcan" --log "$work/train.log" \
  --timing "$work/train_timing.csv" "$@" > "$work/train.out" 2>&1 || rc=$?
end=$(date +%s%N)
echo "ilc-train: exit $rc after $(((end - start) / 1000000)) ms" >> "$work/where"

kill -TERM "$spid"
wait "$spid" || echo "ilc-sim exited with $?" >> "$work/sim.out"
sleep 0.2  # let candump read the last frames
kill -TERM "$cpid"
wait "$cpid" || true
cp "$capture" "$work/vcan.log"
rm -f "$capture"

# A cell started with another configuration (the camera 2.25 m away instead of
# 1.685 m: another image of the same start, whatever the configuration's noise;
# ILC_HIL_MISMATCH_SET: another setting, e.g. the second camera elsewhere)
# must be noticed.
if [ "$rc" -eq 0 ]; then
  # shellcheck disable=SC2086
  "$sim" --can "$iface" --config "$conf" ${ILC_HIL_SIM_ARGS:-} --set "${ILC_HIL_MISMATCH_SET:-sim.camera_distance=2.25}" --quiet &
  spid=$!
  pids=("$spid")
  mrc=0
  "$train" --can "$iface" --config "$conf" --trials 1 --methods broyden --quiet --out "$work/mismatch" ${ILC_HIL_TRAIN_ARGS:-} \
    > "$work/mismatch.out" 2>&1 || mrc=$?
  kill -TERM "$spid"
  wait "$spid" || true
  echo "$mrc" > "$work/mismatch.rc"
fi
trap - EXIT
exit "$rc"
