#!/usr/bin/env bash
# HIL test, teach over the bus: on a real SocketCAN vcan0 (this host, or the
# QEMU VM of tools/vcan-vm: tools/with-vcan decides, and never skips), ilc-sim
# plays the teacher and `ilc-train --record-demo` records the demonstration
# from the camera's PDOs; then `ilc-train --demo` trains from that file (bounds
# from the simulator's truth). On the host:
#   1. the vcan recording is byte for byte the in-process recording of
#      `ilc-demo --record-demo` (the same PDOs, the same file);
#   2. the vcan training's trials.csv, errors_*.csv, summary.txt and
#      training_inputs.txt equal `ilc-demo --demo` on the same file.
# (That a recorded demonstration trains like the internal one, within the
# codec's quantisation, is tests/experiment, TeachOverTheBus.)
#
# Usage: run_hil_teach.sh WITH_VCAN WORK BIN_DIR CONFIG TRIALS [with-vcan options...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
with_vcan=$1 work=$2 bin=$3 conf=$4 trials=$5
shift 5
demo=$bin/tools/experiment/ilc-demo
sim=$bin/tools/sim_node/ilc-sim
train=$bin/tools/train/ilc-train
for p in "$demo" "$sim" "$train"; do [ -x "$p" ] || { echo "FAIL: $p not built"; exit 1; }; done

rm -rf "$work"
mkdir -p "$work"
cp "$here/hil_teach_inside.sh" "$conf" "$work/"
conf_copy=$work/$(basename "$conf")

echo "== in-process reference recording (ilc-demo --record-demo)"
"$demo" --config "$conf_copy" --record-demo "$work/loopback_demo.csv" > "$work/loopback_record.out"
rows=$(($(wc -l < "$work/loopback_demo.csv") - 1))
[ "$rows" -eq 251 ] || { echo "FAIL: $rows rows in the in-process recording, expected 251"; exit 1; }

echo "== vcan: ilc-sim + ilc-train --record-demo, then ilc-train --demo"
rc=0
"$with_vcan" --iface vcan0 --share "$work" "$@" -- \
  bash "$work/hil_teach_inside.sh" "$work" "$sim" "$train" "$conf_copy" "$trials" || rc=$?
cat "$work/where" 2>/dev/null || true
if [ "$rc" -ne 0 ]; then
  echo "FAIL: the vcan run exited with $rc"
  for f in record.out train.out sim.out; do echo "--- $f:"; tail -20 "$work/$f" 2>/dev/null || true; done
  exit 1
fi

status=0
echo "== the vcan recording equals the in-process one"
if ! cmp -s "$work/loopback_demo.csv" "$work/vcan_demo.csv"; then
  echo "FAIL: the recordings differ:"; diff "$work/loopback_demo.csv" "$work/vcan_demo.csv" | head -10
  status=1
fi

echo "== the vcan training from it equals ilc-demo --demo on the same file"
"$demo" --config "$conf_copy" --demo "$work/vcan_demo.csv" --trials "$trials" --methods ilc,broyden --quiet \
  --out "$work/loopback_teach" > "$work/loopback_teach.out"
for f in "$work"/loopback_teach/trials.csv "$work"/loopback_teach/errors_*.csv "$work"/loopback_teach/summary.txt \
         "$work"/loopback_teach/training_inputs.txt; do
  name=$(basename "$f")
  if ! cmp -s "$f" "$work/vcan_teach/$name"; then
    echo "FAIL: $name differs between ilc-demo and the vcan run:"; diff "$f" "$work/vcan_teach/$name" | head -10
    status=1
  fi
done
grep -q "recorded demonstration $work/vcan_demo.csv" "$work/vcan_teach/training_inputs.txt" ||
  { echo "FAIL: training_inputs.txt does not name the recording:"; cat "$work/vcan_teach/training_inputs.txt"; status=1; }
trows=$(($(wc -l < "$work/vcan_teach/trials.csv") - 1))
[ "$trows" -eq $((2 * trials)) ] || { echo "FAIL: $trows trial rows, expected $((2 * trials))"; status=1; }
[ "$status" -eq 0 ] && echo "recording identical (251 samples); trials.csv, errors_*.csv, summary.txt, training_inputs.txt identical ($trows trial rows)"
exit "$status"
