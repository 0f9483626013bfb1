#!/usr/bin/env bash
# ilc-scenario: the same seed writes the same teachers, a larger --count keeps
# the first ones, every teacher runs in ilc-demo with the same settings, and
# bad input or an impossible scenario is refused without writing anything.
# Usage: check_scenario.sh SCENARIO DEMO WORK [EMULATOR...]
set -uo pipefail
scenario=$1 demo=$2 work=$3
shift 3
emu=("$@")
run() { ${emu[@]+"${emu[@]}"} "$@"; }
rm -rf "$work"; mkdir -p "$work"
fails=0
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }

settings=(--set sim.camera_distance=1.9 --set sim.drive_accel_limit=8)
out=$(run "$scenario" --count 4 --seed 11 --out "$work/a" "${settings[@]}") || bad "ilc-scenario failed: $out"
grep -q "^ilc-scenario: seed 11: 4 valid teachers in [0-9]* candidates ([0-9]* discarded) -> $work/a$" <<<"$out" || bad "summary line: $out"
for reason in joint_limit not_in_front off_sensor_margin face_turned_away too_fast_velocity too_fast_acceleration; do
  grep -q "^discarded $reason [0-9]*$" <<<"$out" || bad "no count for $reason: $out"
done
drawn=$(sed -n 's/^ilc-scenario: seed 11: 4 valid teachers in \([0-9]*\) candidates (\([0-9]*\) discarded).*/\1 \2/p' <<<"$out")
sum=$(grep '^discarded ' <<<"$out" | awk '{s += $3} END {print s}')
[ "$(cut -d' ' -f2 <<<"$drawn")" = "$sum" ] || bad "discard counts $sum do not add up to '$drawn'"
[ "$(ls "$work/a" | tr '\n' ' ')" = "teacher_001.csv teacher_002.csv teacher_003.csv teacher_004.csv teachers.csv " ] \
  || bad "files: $(ls "$work/a")"
[ "$(head -1 "$work/a/teachers.csv")" = "file,seed,candidate" ] || bad "index header"
[ "$(head -1 "$work/a/teacher_001.csv")" = "start_s,duration_s,d1,d2,d3,d4,d5,d6" ] || bad "teacher header"

run "$scenario" --count 4 --seed 11 --out "$work/b" "${settings[@]}" --quiet > /dev/null || bad "second run failed"
diff -r "$work/a" "$work/b" > /dev/null || bad "the same seed wrote other files"
run "$scenario" --count 6 --seed 11 --out "$work/c" "${settings[@]}" --quiet > /dev/null || bad "count 6 failed"
for i in 1 2 3 4; do cmp -s "$work/a/teacher_00$i.csv" "$work/c/teacher_00$i.csv" || bad "teacher $i differs with --count 6"; done
run "$scenario" --count 2 --seed 12 --out "$work/c" "${settings[@]}" --quiet > /dev/null || bad "seed 12 failed"
[ ! -e "$work/c/teacher_003.csv" ] || bad "a stale teacher_003.csv survived"
cmp -s "$work/a/teacher_001.csv" "$work/c/teacher_001.csv" && bad "seed 12 wrote seed 11's first teacher"

for f in "$work"/a/teacher_00*.csv; do
  msg=$(run "$demo" --plant direct --quiet --trials 1 --methods ilc "${settings[@]}" --set sim.demonstration="$f" \
        --out "$work/run" 2>&1) || bad "ilc-demo refused $f: $msg"
done
# The same teacher where the drives are slower is refused before anything runs.
msg=$(run "$demo" --set sim.drive_accel_limit=0.5 --set sim.demonstration="$work/a/teacher_001.csv" --out "$work/never" 2>&1)
[ $? -eq 2 ] && grep -q "too fast for the drives: acceleration" <<<"$msg" || bad "slow drives accepted: $msg"

expect() {  # expect STATUS PATTERN ARGS...
  local want=$1 pattern=$2; shift 2
  local msg rc
  msg=$(run "$scenario" "$@" 2>&1); rc=$?
  [ "$rc" -eq "$want" ] && grep -q -- "$pattern" <<<"$msg" || bad "'$*' -> exit $rc (want $want): $msg"
}
expect 0 "usage: ilc-scenario" --help
expect 2 "are required" --count 3 --seed 1
expect 2 "--count expects" --count 0 --seed 1 --out "$work/never"
expect 2 "--seed expects" --count 1 --seed -4 --out "$work/never"
expect 2 "unknown option" --count 1 --seed 1 --out "$work/never" --bogus
expect 2 "sim.camera_distance" --count 1 --seed 1 --out "$work/never" --set sim.camera_distance=0.2
expect 2 "leave it empty" --count 1 --seed 1 --out "$work/never" --set sim.demonstration="$work/a/teacher_001.csv"
expect 1 "nothing written" --count 2 --seed 1 --out "$work/never" --set sim.camera_distance=0.35 --max-draws 30
[ ! -e "$work/never" ] || bad "a refused run created its output directory"
echo "$fails failure(s)"
[ "$fails" -eq 0 ]
