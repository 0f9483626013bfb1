#!/usr/bin/env bash
# --probe FILE on the programs (docs/experiment.md, "The probe"):
#   1. ilc-demo --probe FILE measures, writes FILE (a version-2 bounds file)
#      and probe.txt, and trains from it;
#   2. --bounds FILE later reuses it: the same trials, byte for byte (the
#      probe has its own noise stream; the trials' are those of a run without
#      it);
#   3. --probe with --bounds, with --record-demo, or with an existing --state
#      is refused (exit 2) naming the conflict, and nothing is written;
#   4. a probe that cannot keep a limit stops the run (exit 2) naming the
#      waypoint and the reason; neither FILE nor the results are written;
#   5. (with ILC_TRAIN) ilc-train --loopback --reset drives --probe FILE
#      measures with no world node and trains from it.
# Usage: check_probe_cli.sh ILC_DEMO CONFIG WORK [ILC_TRAIN]
set -uo pipefail
demo=$1 conf=$2 work=$3 train=${4:-}
rm -rf "$work"
mkdir -p "$work"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
common=(--config "$conf" --trials 3 --quiet)

# 1. Measure and train.
if ! "$demo" "${common[@]}" --probe "$work/probe.csv" --out "$work/a" > "$work/a.out" 2>&1; then
  cat "$work/a.out"
  echo "FAIL: ilc-demo --probe failed"
  exit 1
fi
head -1 "$work/probe.csv" | grep -q ',est_v4_q6$' || fail "the probe's file has no estimate columns"
[ "$(wc -l < "$work/probe.csv")" -eq 252 ] || fail "the probe's file has $(wc -l < "$work/probe.csv") lines, want 1 + 251"
grep -q '^robot time: [0-9]* cycles' "$work/a/probe.txt" || fail "probe.txt gives no robot time"
grep -q '^quality against the truth' "$work/a/probe.txt" || fail "probe.txt gives no quality in simulation"
grep -q 'with a measured Jacobian' "$work/a/training_inputs.txt" || fail "training_inputs.txt does not name the probe's file"

# 2. Reused later.
"$demo" "${common[@]}" --bounds "$work/probe.csv" --out "$work/b" > "$work/b.out" 2>&1 || fail "--bounds PROBE failed: $(cat "$work/b.out")"
cmp -s "$work/a/trials.csv" "$work/b/trials.csv" || fail "--bounds with the probe's file trains otherwise than --probe"

# 3. Conflicts: exit 2, nothing written.
expect_refused() {  # NAME WANT_IN_MESSAGE ARGS...
  local name=$1 want=$2
  shift 2
  local rc=0
  "$demo" "${common[@]}" "$@" > "$work/$name.out" 2>&1 || rc=$?
  [ "$rc" -eq 2 ] || fail "$name: exit $rc, want 2"
  grep -q -- "$want" "$work/$name.out" || fail "$name: no '$want' in: $(cat "$work/$name.out")"
}
expect_refused with_bounds "use one" --probe "$work/p2.csv" --bounds "$work/probe.csv" --out "$work/c"
expect_refused with_record "exclude each other" --probe "$work/p2.csv" --record-demo "$work/rec.csv" --out "$work/c"
touch "$work/state.bin"
expect_refused with_state "resume with --bounds" --probe "$work/p2.csv" --state "$work/state.bin" --out "$work/c"
[ ! -e "$work/p2.csv" ] || fail "a refused run wrote the probe's file"
[ ! -e "$work/c/trials.csv" ] || fail "a refused run wrote results"

# 4. A limit the probe cannot keep: joint 2 starts 5 mrad below its upper limit.
start2=$("$demo" --config "$conf" --help | sed -n 's/^  sim.start_joints = [^,]*,\([^,]*\),.*/\1/p')
upper=$("$demo" --config "$conf" --help | sed -n 's/^  probe.joint_upper = \([^ ]*\).*/\1/p')
tight=$(python3 -c "u='$upper'.split(','); u[1]=repr($start2 + 0.005); print(','.join(u))")
rc=0
"$demo" "${common[@]}" --probe "$work/p3.csv" --set "probe.joint_upper=$tight" --out "$work/d" > "$work/d.out" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || fail "tight limit: exit $rc, want 2: $(cat "$work/d.out")"
grep -q 'the probe stopped at waypoint 1 (sample 0.*joint limit (joint 2' "$work/d.out" || fail "tight limit: $(cat "$work/d.out")"
[ ! -e "$work/p3.csv" ] || fail "a failed probe wrote its file"
[ ! -e "$work/d/trials.csv" ] || fail "a failed probe wrote results"

# 5. ilc-train over the real-time loopback cell, reset through the drives (no world node).
if [ -n "$train" ]; then
  if "$train" --loopback --reset drives "${common[@]}" --probe "$work/t.csv" --out "$work/t" > "$work/t.out" 2>&1; then
    grep -q '^robot time' "$work/t/probe.txt" || fail "ilc-train: no probe.txt"
    head -1 "$work/t.csv" | grep -q ',est_v4_q6$' || fail "ilc-train: the probe's file has no estimate"
  else
    fail "ilc-train --loopback --reset drives --probe failed: $(tail -5 "$work/t.out")"
  fi
fi

if [ "$fails" -ne 0 ]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "check_probe_cli: all checks passed"
