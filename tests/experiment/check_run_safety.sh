#!/usr/bin/env bash
# ilc-demo keeps results and logs safe (regressions of an outside bad-input run):
#   1. a run on a full file system fails with a message and a non-zero exit,
#      and the earlier complete results are still there, byte for byte (it
#      used to delete them, write truncated files and exit 0). The full disk
#      is a file-size limit (ulimit -f, SIGXFSZ ignored: writes past it fail
#      with EFBIG), which needs no privileges;
#   2. a log on a full device (/dev/full) is an error, not a silent loss;
#   3. a second run on an output directory in use is refused, naming the pid;
#   4. SIGTERM stops a run cleanly: exit 143 with a message, the earlier
#      results untouched, and the --log ends with a whole record and passes
#      ilc-log-check (it used to be cut mid-record);
#   5. a --config that is a directory is an error;
#   6. (with ILC_TRAIN) SIGINT stops ilc-train --loopback (two threads, a
#      heartbeat thread) cleanly too: exit 130, its log whole and passing.
# Usage: check_run_safety.sh ILC_DEMO ILC_LOG_CHECK WORK [ILC_TRAIN]
set -uo pipefail
demo=$1 check=$2 work=$3 train=${4:-}
rm -rf "$work"
mkdir -p "$work"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
res=$work/results
snapshot() { (cd "$res" && find . -type f ! -name .ilc-run.lock -print0 | sort -z | xargs -0 sha256sum); }

# An earlier, complete result.
if ! "$demo" --trials 2 --methods ilc,broyden --plant direct --quiet --out "$res" > "$work/first.out" 2>&1; then
  cat "$work/first.out"
  echo "FAIL: the first run failed"
  exit 1
fi
snapshot > "$work/before.sha"
grep -q errors_ilc_1.csv "$work/before.sha" || fail "the first run wrote no errors_ilc_1.csv"

# 1. A full file system (4 KiB per file; every errors_*.csv is larger).
rc=0
(ulimit -f 4; trap '' XFSZ; exec "$demo" --trials 3 --methods ilc,broyden --plant direct --quiet --out "$res") \
  > "$work/full.out" 2>&1 || rc=$?
[ "$rc" -eq 4 ] || fail "full file system: exit $rc, want 4: $(cat "$work/full.out")"
grep -q "File too large" "$work/full.out" || fail "full file system: no reason given: $(cat "$work/full.out")"
grep -q "keeps the files it had" "$work/full.out" || fail "full file system: the message does not say the old results are kept"
snapshot | cmp -s - "$work/before.sha" || fail "full file system: the earlier results changed"
ls -a "$res" | grep -q '^\.staging-' && fail "full file system: a staging directory was left behind"

# 2. The log on a full device.
rc=0
"$demo" --trials 1 --methods broyden --quiet --log /dev/full --out "$work/log_full" > "$work/log_full.out" 2>&1 || rc=$?
[ "$rc" -eq 4 ] || fail "--log /dev/full: exit $rc, want 4: $(cat "$work/log_full.out")"
grep -q "cannot write the log /dev/full" "$work/log_full.out" || fail "--log /dev/full: no message: $(cat "$work/log_full.out")"

# 3 + 4. A long run on the same directory, a second one refused, then SIGTERM.
"$demo" --trials 400 --methods ilc,broyden --quiet --log "$work/run.log" --out "$res" > "$work/long.out" 2>&1 &
pid=$!
for _ in $(seq 200); do  # until it holds the lock and its log has gone to the file several times
  if [ "$(cat "$res/.ilc-run.lock" 2>/dev/null)" = "$pid" ] && [ "$(stat -c %s "$work/run.log" 2>/dev/null || echo 0)" -gt 100000 ]; then
    break
  fi
  sleep 0.05
done
rc=0
"$demo" --trials 1 --methods broyden --plant direct --quiet --out "$res" > "$work/second.out" 2>&1 || rc=$?
[ "$rc" -eq 4 ] || fail "second run on a directory in use: exit $rc, want 4: $(cat "$work/second.out")"
grep -q "in use by another run (pid $pid" "$work/second.out" || fail "second run: message: $(cat "$work/second.out")"
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" -eq 143 ] || fail "SIGTERM: exit $rc, want 143: $(cat "$work/long.out")"
grep -q "stopped by SIGTERM" "$work/long.out" || fail "SIGTERM: no message: $(cat "$work/long.out")"
grep -q "the log $work/run.log is complete" "$work/long.out" || fail "SIGTERM: the log is not reported complete"
snapshot | cmp -s - "$work/before.sha" || fail "SIGTERM: the earlier results changed"
[ "$(tail -c 1 "$work/run.log" | od -An -c | tr -d ' ')" = '\n' ] || fail "SIGTERM: the log ends mid-record"
"$check" "$work/run.log" > "$work/log_check.out" 2>&1 || fail "SIGTERM: ilc-log-check rejects the log: $(tail -20 "$work/log_check.out")"

# 5. A directory as the configuration file.
rc=0
"$demo" --config "$work" --out "$work/never" > "$work/config_dir.out" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || fail "--config DIR: exit $rc, want 2"
grep -q "is a directory" "$work/config_dir.out" || fail "--config DIR: message: $(cat "$work/config_dir.out")"
[ -e "$work/never" ] && fail "--config DIR: the refused run created its output directory"

# 6. ilc-train over the threaded loopback cell, stopped by SIGINT.
if [ -n "$train" ]; then
  "$train" --loopback --trials 400 --quiet --log "$work/train.log" --out "$work/train_out" > "$work/train.out" 2>&1 &
  pid=$!
  for _ in $(seq 200); do
    [ "$(stat -c %s "$work/train.log" 2>/dev/null || echo 0)" -gt 1000000 ] && break
    sleep 0.05
  done
  kill -INT "$pid"
  rc=0
  wait "$pid" || rc=$?
  [ "$rc" -eq 130 ] || fail "ilc-train SIGINT: exit $rc, want 130: $(cat "$work/train.out")"
  grep -q "stopped by SIGINT" "$work/train.out" || fail "ilc-train SIGINT: no message: $(cat "$work/train.out")"
  [ -e "$work/train_out/trials.csv" ] && fail "ilc-train SIGINT: an interrupted run wrote results"
  [ "$(tail -c 1 "$work/train.log" | od -An -c | tr -d ' ')" = '\n' ] || fail "ilc-train SIGINT: the log ends mid-record"
  "$check" "$work/train.log" > "$work/train_log_check.out" 2>&1 ||
    fail "ilc-train SIGINT: ilc-log-check rejects the log: $(tail -20 "$work/train_log_check.out")"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
