#!/usr/bin/env bash
# ilc-demo --state FILE (docs/persistence.md), over the in-process bus with
# the given config (improved.conf):
#   1. A trials, then a resume for B more, equals A + B trials in one run: the
#      state files are the same bytes, the printed table hashes are equal, and
#      the ILC rows of trials.csv are the same (the resumed run's are trials
#      A+1 .. A+B). Broyden runs its trials 1..B afresh (it keeps no state): its
#      rows equal the first B of the long run's.
#   2. (unless --no-refusals) a state file with a flipped bit, a truncated one, one
#      with trailing bytes and one that is not a state at all are refused:
#      non-zero exit, a message, no trial run, the results directory and the
#      state file byte for byte as they were;
#   3. (unless --no-refusals) a state made with another configuration is refused
#      naming the field: ilc.k2 (params), bounds.fraction (model); and files
#      whose header says another learning kernel, trajectory length or table
#      size K (forged, CRC resealed) name 'kernel', 'length' and 'K';
#   4. (unless --no-refusals) a state file that cannot be written (a file-size
#      limit: EFBIG) stops the run after that trial with exit 4 and a message,
#      and a --state in a missing directory is refused before anything runs.
#   5. (with ILC_TRAIN) the same equivalence for ilc-train --loopback (the cell on
#      a thread, lockstep), 2 + 2 == 4 trials, and its refusal of a damaged file.
# Usage: check_state_resume.sh ILC_DEMO CONFIG WORK A B [--refusals|--no-refusals] [ILC_TRAIN]
set -uo pipefail
demo=$1 config=$2 work=$3 a=$4 b=$5 refusals=${6:-} train=${7:-}
rm -rf "$work"
mkdir -p "$work"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
run() {  # run NAME ARGS...: ilc-demo with the config, output in $work/NAME.out
  local name=$1
  shift
  "$demo" --config "$config" --quiet "$@" > "$work/$name.out" 2>&1
}
hash_of() { sed -n 's/^learned state: .* table hash \([0-9a-f]*\)$/\1/p' "$work/$1.out"; }
total=$((a + b))

start=$(date +%s%N)
run whole --trials "$total" --out "$work/whole" --state "$work/whole.state" || fail "the $total-trial run failed: $(cat "$work/whole.out")"
run first --trials "$a" --out "$work/first" --state "$work/resumed.state" || fail "the $a-trial run failed: $(cat "$work/first.out")"
run resume --trials "$b" --out "$work/resume" --state "$work/resumed.state" || fail "the resume failed: $(cat "$work/resume.out")"
end=$(date +%s%N)
echo "runs of $total, $a and $b trials: $(( (end - start) / 1000000 )) ms"

cmp -s "$work/whole.state" "$work/resumed.state" || fail "the state after $a + $b trials differs from the state after $total"
[ -n "$(hash_of whole)" ] || fail "the $total-trial run printed no table hash: $(cat "$work/whole.out")"
[ "$(hash_of whole)" = "$(hash_of resume)" ] || fail "table hash $(hash_of resume) after $a + $b, $(hash_of whole) after $total"
grep -q "holds ILC-NN after trial $total," "$work/resume.out" || fail "the resume does not say it holds trial $total"
grep '^ilc,' "$work/whole/trials.csv" > "$work/whole.ilc"
{ grep '^ilc,' "$work/first/trials.csv"; grep '^ilc,' "$work/resume/trials.csv"; } > "$work/resumed.ilc"
[ "$(wc -l < "$work/whole.ilc")" -eq "$total" ] || fail "the $total-trial run has $(wc -l < "$work/whole.ilc") ILC rows"
cmp -s "$work/whole.ilc" "$work/resumed.ilc" || fail "ILC rows differ: $(diff "$work/whole.ilc" "$work/resumed.ilc" | head -5)"
[ "$(grep '^ilc,' "$work/resume/trials.csv" | head -1 | cut -d, -f2)" = "$((a + 1))" ] ||
  fail "the resumed run's first ILC trial is not $((a + 1))"
[ -f "$work/resume/errors_ilc_$total.csv" ] || fail "the resumed run wrote no errors_ilc_$total.csv"
if grep -q '^broyden,' "$work/whole/trials.csv"; then
  grep '^broyden,' "$work/whole/trials.csv" | head -n "$b" > "$work/whole.broyden"
  grep '^broyden,' "$work/resume/trials.csv" > "$work/resume.broyden"
  cmp -s "$work/whole.broyden" "$work/resume.broyden" || fail "Broyden's rows of the resumed run are not its trials 1..$b"
fi

if [ "$refusals" != "--no-refusals" ]; then
  good=$work/resumed.state
  res=$work/resume
  snapshot() { (cd "$res" && find . -type f ! -name .ilc-run.lock -print0 | sort -z | xargs -0 sha256sum); }
  snapshot > "$work/res.sha"
  refused() {  # refused NAME FILE PATTERN [ARGS]: the run must fail naming PATTERN and change nothing
    local name=$1 file=$2 pattern=$3
    shift 3
    local before rc=0
    before=$(sha256sum < "$file")
    run "$name" --trials 2 --out "$res" --state "$file" "$@" || rc=$?
    [ "$rc" -eq 2 ] || fail "$name: exit $rc, want 2"
    grep -q -- "$pattern" "$work/$name.out" || fail "$name: the message does not say '$pattern': $(cat "$work/$name.out")"
    grep -q 'nothing was trained' "$work/$name.out" || fail "$name: the message does not say nothing was trained"
    grep -q '^ilc ' "$work/$name.out" && fail "$name: a trial ran: $(cat "$work/$name.out")"
    snapshot | cmp -s - "$work/res.sha" || fail "$name: the results directory changed"
    [ "$(sha256sum < "$file")" = "$before" ] || fail "$name: the state file changed"
  }
  size=$(stat -c %s "$good")
  # 2. damaged files
  python3 - "$good" "$work/flipped.state" <<'EOF'
import sys
b = bytearray(open(sys.argv[1], 'rb').read())
b[len(b) // 2] ^= 0x04  # one bit in the middle of the table
open(sys.argv[2], 'wb').write(b)
EOF
  refused bit_flip "$work/flipped.state" "damaged: corrupt (CRC-32 mismatch)"
  head -c $((size - 1)) "$good" > "$work/truncated.state"
  refused truncated "$work/truncated.state" "damaged: truncated"
  head -c 100 "$good" > "$work/short.state"
  refused short "$work/short.state" "damaged: truncated"
  { cat "$good"; printf x; } > "$work/longer.state"
  refused trailing "$work/longer.state" "damaged: longer than its header says"
  printf 'method,trial\n' > "$work/other.state"
  refused not_a_state "$work/other.state" "not a learned-state file"
  : > "$work/empty.state"
  refused empty "$work/empty.state" "damaged: truncated"

  # 3. another configuration
  run k2 --trials 1 --set ilc.k2=2.5 --out "$work/k2" --state "$work/k2.state" || fail "the ilc.k2 run failed"
  refused params "$work/k2.state" "field 'params' differs"
  run bounds --trials 1 --set bounds.fraction=0.4 --out "$work/bounds" --state "$work/bounds.state" || fail "the bounds run failed"
  refused model "$work/bounds.state" "field 'model' differs"
  forge() {  # forge OUT OFFSET VALUE [FORMAT]: a header field (u32, or FORMAT) changed, the CRC made to match again
    python3 - "$good" "$1" "$2" "$3" "${4:-<I}" <<'EOF'
import struct, sys, zlib
b = bytearray(open(sys.argv[1], 'rb').read())
struct.pack_into(sys.argv[5], b, int(sys.argv[3]), int(sys.argv[4]))
struct.pack_into('<I', b, len(b) - 4, zlib.crc32(bytes(b[:-4])) & 0xFFFFFFFF)
open(sys.argv[2], 'wb').write(b)
EOF
  }
  forge "$work/kernel.state" 11 1 '<B'  # a learning kernel with one word of state
  refused kernel_refused "$work/kernel.state" "field 'kernel' differs (the file has 1, this run 0)"
  forge "$work/length.state" 28 201
  refused length "$work/length.state" "field 'length' differs (the file has 201, this run 251)"
  forge "$work/k.state" 24 101
  refused table_size "$work/k.state" "field 'K' differs (the file has 101, this run 251)"
  # 4. a state file that cannot be written is an error, never a silent loss:
  # a file-size limit below the state's size (the writes fail with EFBIG) ...
  rc=0
  (ulimit -f 256; trap '' XFSZ; exec "$demo" --config "$config" --quiet --trials 2 --methods ilc --out "$work/full" \
    --state "$work/full.state") > "$work/full.out" 2>&1 || rc=$?
  [ "$rc" -eq 4 ] || fail "unwritable state: exit $rc, want 4: $(cat "$work/full.out")"
  grep -q "cannot save the learned state: .*File too large" "$work/full.out" ||
    fail "unwritable state: no reason given: $(cat "$work/full.out")"
  grep -q "after ILC-NN trial 1; .*the run stopped" "$work/full.out" || fail "unwritable state: the trial is not named"
  [ -e "$work/full.state" ] && fail "unwritable state: a partial state file was left"
  ls "$work" | grep -q '^full.state.tmp' && fail "unwritable state: a temporary file was left"
  # ... and a directory that does not exist, refused before anything runs
  rc=0
  run no_dir --trials 1 --out "$work/no_dir" --state "$work/missing/dir/x.state" || rc=$?
  [ "$rc" -eq 4 ] || fail "--state in a missing directory: exit $rc, want 4"
  grep -q "cannot be created in" "$work/no_dir.out" || fail "--state in a missing directory: $(cat "$work/no_dir.out")"
  grep -q '^ilc ' "$work/no_dir.out" && fail "--state in a missing directory: a trial ran"
  # the good file still loads (the refusals above did not depend on the directory)
  run good_again --trials 1 --out "$work/again" --state "$work/resumed.state" || fail "the good state no longer loads"
fi

if [ -n "$train" ]; then
  t() {  # t NAME ARGS...: ilc-train over the loopback bus
    local name=$1
    shift
    "$train" --loopback --config "$config" --methods ilc --quiet "$@" > "$work/$name.out" 2>&1
  }
  t train_whole --trials 4 --out "$work/train_whole" --state "$work/train_whole.state" || fail "ilc-train 4 trials: $(cat "$work/train_whole.out")"
  t train_first --trials 2 --out "$work/train_a" --state "$work/train.state" || fail "ilc-train 2 trials: $(cat "$work/train_first.out")"
  t train_resume --trials 2 --out "$work/train_b" --state "$work/train.state" || fail "ilc-train resume: $(cat "$work/train_resume.out")"
  cmp -s "$work/train_whole.state" "$work/train.state" || fail "ilc-train: the state after 2 + 2 trials differs from 4"
  [ "$(cut -d, -f2 "$work/train_b/trials.csv" | tail -n +2 | tr '\n' ' ')" = "3 4 " ] || fail "ilc-train: the resumed trials are not 3 4"
  head -c 1000 "$work/train.state" > "$work/train_short.state"
  rc=0
  t train_refused --trials 1 --out "$work/train_refused" --state "$work/train_short.state" || rc=$?
  [ "$rc" -eq 2 ] || fail "ilc-train: a truncated state: exit $rc, want 2: $(cat "$work/train_refused.out")"
  grep -q "damaged: truncated" "$work/train_refused.out" || fail "ilc-train: $(cat "$work/train_refused.out")"
fi

if [ "$fails" -ne 0 ]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "state resume: $a + $b == $total (state, table hash, ILC rows); refusals: ${refusals:-checked}"
