#!/usr/bin/env bash
# HIL test: the controller (ilc-train) and the simulated cell (ilc-sim) as two
# processes on a real SocketCAN vcan0 - on this host if its kernel has vcan,
# else inside the QEMU VM of tools/vcan-vm (tools/with-vcan decides, and never
# skips). Then, on the host:
#   1. candump's capture of the bus passes ilc-log-check: every SYNC answered
#      by the six drives and the camera, six set-points for the right SYNC,
#      heartbeats from every node and the controller, nothing malformed, no EMCY;
#      so does ilc-train's own log;
#   2. ilc-train's trials.csv (and every errors_*.csv) is identical, value for
#      value, to the in-process loopback run of ilc-demo with the same config.
#
# With RESET = drives the cell has no world node (ilc-sim --no-world-node):
# six drives and a camera, as a real cell; ilc-train --reset drives returns the
# arm to the start through the drives between trials, and the reference is
# ilc-demo --reset drives. A real cell trains from its teach, and ilc-train
# builds no simulated world for it: both runs train from a demonstration
# recorded first (ilc-demo --record-demo) and bounds (23) measured by a probe
# (the reference's, or with ILC_HIL_PROBE each run's own); ilc-train then has
# no ground truth, so the Cartesian columns (trials.csv rms_mm, max_mm;
# errors_*.csv ex, ey, ez) are compared as missing, everything else value for
# value, and its summary.txt must say which figures need the simulator. The candump checks then also require that no world
# node and no trial control appear on the bus.
#
# With ILC_HIL_PROBE=1 (environment) both runs first measure the Jacobian
# (--probe: the loopback reference with ilc-demo, the vcan run with ilc-train
# over the bus, with RESET = drives and no world node on it): the probe's
# files must be equal too, and probe.txt's robot time (ilc-train's has no truth:
# on a cell without a world node it cannot know it is simulated), and candump's
# capture is of the probe and the trials.
#
# With RESET = cell the same cell is configured over SDO at bring-up from the
# simulated cell's cell file (ilc-train --cell, hal/cells/ilc-sim.cell with the
# VM's timeouts below), in the standard CiA 402 PDO layout: the capture must
# show the identity checks and the remapping before the NMT start, the CiA 402
# enable sequence (controlword 6, 7, 15 over SDO) after it, only standard drive
# PDOs (6 bytes, no counter: ilc-log-check --standard-layout), and the results
# must still equal ilc-demo --reset drives (the project layout, in-process).
#
# With ILC_HIL_CAMERAS=2 (environment) the cell has two cameras: every run
# (the loopback reference, ilc-sim, ilc-train, the refused mismatch) gets
# --set cell.cameras=2, so ilc-sim's second camera answers every SYNC as node
# 0x12 and ilc-train trains on 16 features; both logs are checked with
# ilc-log-check --cameras 2 (0x12's four TPDOs for every SYNC, its heartbeats).
# The cell of another configuration then differs in camera 2 only (sim.camera2
# turned by 5 degrees from the default, or through the drives 2.25 m away;
# camera 1 as configured): ilc-train must notice that from the second camera's
# eight features. With RESET = cell the cell file is hal/cells/ilc-sim-two-cameras.cell.
#
# Usage: run_hil_training.sh WITH_VCAN WORK BIN_DIR CONFIG TRIALS RESET [with-vcan options...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
with_vcan=$1 work=$2 bin=$3 conf=$4 trials=$5 reset=$6
shift 6
# A stall of the emulated VM (TCG) on a loaded machine can hold up ilc-sim's answer
# beyond the drives' 60 ms RPDO timeout (seen: 90 ms with the return moves, and a
# 12-EMCY stop with the world node while three compilers ran beside the VM, and a
# master-heartbeat loss, EMCY 0x8130, at a bring-up in CI); the timeouts themselves are
# tested in-process (tests/sim, tests/canopen), so here the drives wait 1 s for a
# set-point and for the master's heartbeat. What this test checks is the bus traffic
# and the equality with loopback.
ref_check_args=()
case "$reset" in
  world) demo_reset=(--reset world) check_args=()
         export ILC_HIL_SIM_ARGS="--rpdo-timeout-ms 1000 --master-timeout-ms 1000" ;;
  drives) demo_reset=(--reset drives) check_args=(--no-world-node) ref_check_args=(--no-world-node)
          export ILC_HIL_SIM_ARGS="--no-world-node --rpdo-timeout-ms 1000 --master-timeout-ms 1000" ILC_HIL_TRAIN_ARGS="--reset drives" ;;
  cell) demo_reset=(--reset drives) check_args=(--no-world-node --standard-layout) ref_check_args=(--no-world-node)
        export ILC_HIL_SIM_ARGS="--no-world-node" ILC_HIL_TRAIN_ARGS="--reset drives --cell $work/cell.cell" ;;
  *) echo "FAIL: RESET must be world, drives or cell, not '$reset'"; exit 2 ;;
esac
cameras=${ILC_HIL_CAMERAS:-1}
cameras_set=() cameras_set_train=()
case "$cameras" in
  1) ;;
  2) cameras_set=(--set cell.cameras=2)
     check_args+=(--cameras 2) ref_check_args+=(--cameras 2)
     export ILC_HIL_SIM_ARGS="$ILC_HIL_SIM_ARGS --set cell.cameras=2"
     # ilc-sim builds its world (both cameras' demonstrations) before its nodes boot: 0.5 s on
     # this host, under the VM's emulation more than ilc-train's default 10 s of waiting for
     # them (seen: the mismatch run through the drives, whose ilc-train has nothing to build).
     export ILC_HIL_TRAIN_ARGS="${ILC_HIL_TRAIN_ARGS:-} --set cell.cameras=2 --bringup-timeout 60"
     cameras_set_train=(--bringup-timeout 60)
     # Another configuration in the second camera alone, from the default pose (sim/'s recommended
     # -65,10.26,1.685, which CONFIG must keep): with the world node (the start compared within the
     # codec's rounding) turned by 5 degrees (its start image moves by up to 3.8 px); returned through
     # the drives (compared with the teach within Omega_M, eps_m = 3e-4 m) 2.25 m away instead of
     # 1.685 m, as camera 1 in the one-camera run (38 px, 3.8e-4 m). All its points stay on the sensor.
     if grep -Eq '^[[:space:]]*sim\.camera2[[:space:]]*=' "$conf"; then
       echo "FAIL: $conf sets sim.camera2; the mismatch below assumes the default"; exit 2
     fi
     if [ "$reset" = world ]; then
       export ILC_HIL_MISMATCH_SET="sim.camera2=-60,10.26,1.685"
     else
       export ILC_HIL_MISMATCH_SET="sim.camera2=-65,10.26,2.25"
     fi ;;
  *) echo "FAIL: ILC_HIL_CAMERAS must be 1 or 2, not '$cameras'"; exit 2 ;;
esac
demo=$bin/tools/experiment/ilc-demo
sim=$bin/tools/sim_node/ilc-sim
train=$bin/tools/train/ilc-train
check=$bin/tools/train/ilc-log-check
for p in "$demo" "$sim" "$train" "$check"; do [ -x "$p" ] || { echo "FAIL: $p not built"; exit 1; }; done

rm -rf "$work"
mkdir -p "$work"
cp "$here/hil_inside.sh" "$conf" "$work/"
conf_copy=$work/$(basename "$conf")
run_args=(--trials "$trials" --methods ilc,broyden --period 0 --quiet "${demo_reset[@]}" ${cameras_set[@]+"${cameras_set[@]}"}
          ${cameras_set_train[@]+"${cameras_set_train[@]}"})
demo_probe=()
if [ -n "${ILC_HIL_PROBE:-}" ]; then
  demo_probe=(--probe "$work/loopback_probe.csv")
  run_args+=(--probe "$work/vcan_probe.csv")
fi
if [ "$reset" = cell ]; then
  cell_source=ilc-sim.cell
  [ "$cameras" = 1 ] || cell_source=ilc-sim-two-cameras.cell  # with [camera2]: ilc-train refuses the other
  # The cell file writes the drives' timeouts at boot: the VM's 1 s instead of 150 / 60 ms (see above),
  # and no synchronous window (a TCG stall beyond 10 ms would drop a TPDO; the window is tested in-process).
  sed -e 's/^master_timeout_ms = 150/master_timeout_ms = 1000/' -e 's/^rpdo_timeout_ms = 60/rpdo_timeout_ms = 1000/' \
    -e 's/^sync_window_us = 10000/sync_window_us = 0/' "$here/../../hal/cells/$cell_source" > "$work/cell.cell"
  grep -q '^rpdo_timeout_ms = 1000' "$work/cell.cell" && grep -q '^sync_window_us = 0' "$work/cell.cell" \
    || { echo "FAIL: could not adapt the cell file"; exit 1; }
  run_args+=(--cell "$work/cell.cell")
fi

teach_args=()
if [ "$reset" != world ]; then
  echo "== the teach of the real cell (in-process: the simulated cell plays the teacher)"
  "$demo" --config "$conf_copy" ${cameras_set[@]+"${cameras_set[@]}"} --record-demo "$work/teach.csv" --quiet
  teach_args=(--demo "$work/teach.csv")
  if [ -z "${ILC_HIL_PROBE:-}" ]; then
    "$demo" --config "$conf_copy" ${cameras_set[@]+"${cameras_set[@]}"} --trials 1 --methods broyden --quiet --reset drives "${teach_args[@]}" \
      --probe "$work/bounds.csv" --out "$work/probe_only" > /dev/null
    teach_args+=(--bounds "$work/bounds.csv")
    ILC_HIL_TRAIN_ARGS+=" --demo $work/teach.csv --bounds $work/bounds.csv"
  else
    ILC_HIL_TRAIN_ARGS+=" --demo $work/teach.csv --bounds $work/vcan_probe.csv"
  fi
  run_args+=("${teach_args[@]}")
fi

echo "== loopback reference (in-process, ilc-demo)"
t0=$(date +%s%N)
"$demo" --config "$conf_copy" --trials "$trials" --methods ilc,broyden --quiet "${demo_reset[@]}" \
  --out "$work/loopback" --log "$work/loopback.log" ${demo_probe[@]+"${demo_probe[@]}"} ${cameras_set[@]+"${cameras_set[@]}"} \
  ${teach_args[@]+"${teach_args[@]}"} > "$work/loopback.out"
# (the in-process reference runs the project layout)
"$check" --quiet --max-heartbeat-gap 150 "${ref_check_args[@]+"${ref_check_args[@]}"}" "$work/loopback.log"

echo "== vcan: ilc-sim + ilc-train as two processes"
t1=$(date +%s%N)
rc=0
# (with-vcan passes every ILC_* variable, ILC_HIL_SIM_ARGS and ILC_HIL_TRAIN_ARGS included)
"$with_vcan" --iface vcan0 --share "$work" "$@" -- \
  bash "$work/hil_inside.sh" "$work" "$sim" "$train" "$conf_copy" "${run_args[@]}" || rc=$?
t2=$(date +%s%N)
cat "$work/where" 2>/dev/null || true
if [ "$rc" -ne 0 ]; then
  echo "FAIL: the vcan run exited with $rc"
  echo "--- ilc-train:"; tail -20 "$work/train.out" 2>/dev/null || true
  echo "--- ilc-sim:"; tail -20 "$work/sim.out" 2>/dev/null || true
  exit 1
fi
tail -3 "$work/train.out"
tail -1 "$work/sim.out"

echo "== checking candump's capture of vcan0"
if grep -q DROPCOUNT "$work/vcan.log"; then
  echo "FAIL: candump dropped frames, the capture is incomplete:"; grep DROPCOUNT "$work/vcan.log" | tail -3
  exit 1
fi
"$check" --max-heartbeat-gap 150 "${check_args[@]}" "$work/vcan.log"
echo "== checking ilc-train's own log"
"$check" --quiet --max-heartbeat-gap 150 "${check_args[@]}" "$work/train.log"
if [ "$reset" = cell ]; then
  echo "== the SDO boot-up and the CiA 402 enable sequence in candump's capture"
  sdo=$("$check" --max-heartbeat-gap 150 "${check_args[@]}" "$work/vcan.log" | sed -n 's/.*, SDO \([0-9]*\),.*/\1/p')
  [ "${sdo:-0}" -gt 308 ] || { echo "FAIL: ${sdo:-no} SDO frames: not the cell file's 154 exchanges and the enable sequences"; exit 1; }
  line_of() { grep -n "$1" "$work/vcan.log" | head -1 | cut -d: -f1; }
  identity=$(line_of ' 601#40001000') remap=$(line_of ' 601#2F00160000') start=$(line_of ' 000#0100')
  enable=$(line_of ' 601#2B4060000F00')
  [ -n "$identity" ] && [ -n "$remap" ] && [ -n "$start" ] && [ -n "$enable" ] && [ "$identity" -lt "$remap" ] \
    && [ "$remap" -lt "$start" ] && [ "$start" -lt "$enable" ] \
    || { echo "FAIL: identity (line ${identity:-none}), remap (${remap:-none}), NMT start (${start:-none}), enable (${enable:-none}) out of order"; exit 1; }
  for cw in 0000 8000 0600 0700 0F00; do
    grep -q " 601#2B406000$cw" "$work/vcan.log" || { echo "FAIL: no controlword $cw written to drive 1"; exit 1; }
  done
  if grep -Eq ' 18[1-6]#[0-9A-F]{16}$' "$work/vcan.log"; then echo "FAIL: an 8-byte (project layout) drive feedback"; exit 1; fi
  echo "$sdo SDO frames: identity, remap before the NMT start, the enable sequence after it; only standard drive PDOs"
fi

echo "== a cell with another configuration is refused"
if [ "$(cat "$work/mismatch.rc" 2>/dev/null)" != 1 ] || ! grep -q "same --config" "$work/mismatch.out"; then
  echo "FAIL: ilc-train did not notice ilc-sim running another configuration:"; cat "$work/mismatch.out"; exit 1
fi
grep "differs from this configuration" "$work/mismatch.out"

echo "== comparing with the loopback run"
status=0
# Without a world node ilc-train has no ground truth: the Cartesian columns are empty there.
without_truth() {  # FILE KIND: the file with its Cartesian columns emptied (trials: 5-6, errors: 2-4)
  if [ "$reset" = world ]; then cat "$1"; return; fi
  case "$2" in
    trials) awk -F, -v OFS=, 'NR > 1 { $5 = ""; $6 = "" } { print }' "$1" ;;
    errors) awk -F, -v OFS=, 'NR > 1 { $2 = ""; $3 = ""; $4 = "" } { print }' "$1" ;;
  esac
}
for f in "$work"/loopback/trials.csv "$work"/loopback/errors_*.csv; do
  name=$(basename "$f")
  kind=errors; [ "$name" = trials.csv ] && kind=trials
  if ! cmp -s <(without_truth "$f" "$kind") "$work/vcan/$name"; then
    echo "FAIL: $name differs between loopback and vcan:"
    diff <(without_truth "$f" "$kind") "$work/vcan/$name" | head -10
    status=1
  fi
done
if [ "$reset" = world ]; then
  cmp -s "$work/loopback/summary.txt" "$work/vcan/summary.txt" ||
    { echo "FAIL: summary.txt differs:"; diff "$work/loopback/summary.txt" "$work/vcan/summary.txt" | head -10; status=1; }
else
  grep -q "^n/a: the Cartesian errors" "$work/vcan/summary.txt" ||
    { echo "FAIL: ilc-train's summary.txt does not say which figures need the simulator"; status=1; }
  grep -q "^n/a: the Cartesian errors" "$work/loopback/summary.txt" &&
    { echo "FAIL: the simulated reference claims to have no ground truth"; status=1; }
  # Everything the summary says without the truth is the same.
  for pattern in '^ILC-NN: left the permitted region' '^ILC-NN: whole 5 s inside Omega_D'; do
    a=$(grep "$pattern" "$work/loopback/summary.txt") b=$(grep "$pattern" "$work/vcan/summary.txt")
    [ -n "$a" ] && [ "$a" = "$b" ] || { echo "FAIL: summary.txt differs: '$a' / '$b'"; status=1; }
  done
fi
if [ -n "${ILC_HIL_PROBE:-}" ]; then
  cmp -s "$work/loopback_probe.csv" "$work/vcan_probe.csv" || { echo "FAIL: the probe's files differ between loopback and vcan"; status=1; }
  # ilc-train on a cell without a world node cannot know it is simulated: its
  # probe.txt has no truth; the robot time and the waypoints must be the same.
  for pattern in '^robot time' '^cycles moving' '^waypoints skipped'; do
    a=$(grep "$pattern" "$work/loopback/probe.txt") b=$(grep "$pattern" "$work/vcan/probe.txt")
    [ -n "$a" ] && [ "$a" = "$b" ] || { echo "FAIL: probe.txt differs: '$a' / '$b'"; status=1; }
  done
  grep -q 'needs the simulator' "$work/vcan/probe.txt" || { echo "FAIL: ilc-train's probe.txt does not say what needs the simulator"; status=1; }
  grep '^robot time' "$work/vcan/probe.txt" || true
fi
[ -s "$work/vcan/trials.csv" ] || { echo "FAIL: no trials.csv from the vcan run"; status=1; }
rows=$(($(wc -l < "$work/vcan/trials.csv") - 1))
[ "$rows" -eq $((2 * trials)) ] || { echo "FAIL: $rows trial rows, expected $((2 * trials))"; status=1; }
if [ "$status" -eq 0 ]; then
  echo "trials.csv, errors_*.csv, summary.txt identical ($rows trial rows; without the ground truth: $([ "$reset" = world ] && echo no || echo yes))"
fi
echo "times: loopback $(((t1 - t0) / 1000000)) ms, vcan run (incl. a VM boot if any) $(((t2 - t1) / 1000000)) ms"
exit "$status"
