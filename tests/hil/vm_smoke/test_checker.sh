#!/usr/bin/env bash
# Self-test of check_candump_log.sh (no CAN needed): a log as candump
# writes it for frames.expected passes, and each kind of damage fails.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
check=$here/check_candump_log.sh
expected=$here/frames.expected
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# A good log: start markers, the expected frames (FD ones with CANFD_FDF set,
# as kernel 6.1 delivers them), the end marker.
frames=()
while IFS= read -r f; do
  case "$f" in ''|'#'*) continue ;; esac
  if [[ $f == *'##'* ]]; then
    flags=${f#*##}; flags=${flags:0:1}
    f="${f%%##*}##$(printf '%X' $(( 0x$flags | 4 )))${f#*##?}"
  fi
  frames+=("$f")
done <"$expected"

write_log() {  # write_log FILE IFACE FRAME...: candump -L lines, 1 ms apart
  local file=$1 iface=$2 t=1700000000000000 f
  shift 2
  : >"$file"
  for f in "$@"; do
    printf '(%d.%06d) %s %s\n' $((t / 1000000)) $((t % 1000000)) "$iface" "$f" >>"$file"
    t=$((t + 1000))
  done
}

failures=0
expect() {  # expect pass|fail NAME FILE
  local want=$1 name=$2 file=$3 got
  if "$check" "$file" "$expected" vcan0 >"$tmp/out" 2>&1; then got=pass; else got=fail; fi
  if [ "$got" = "$want" ]; then
    echo "ok   $name ($got)"
  else
    echo "FAIL $name: expected $want, got $got:"; sed 's/^/     /' "$tmp/out"
    failures=$((failures + 1))
  fi
}

n=${#frames[@]}
write_log "$tmp/good" vcan0 5A0#00 5A0#00 "${frames[@]}" 5AF#FF
expect pass "good log" "$tmp/good"
write_log "$tmp/x" vcan0 5A0#00 "${frames[@]}" 5AF#FF
expect pass "one start marker" "$tmp/x"
write_log "$tmp/x" vcan0 5A0#00 "${frames[@]:0:n-1}" 5AF#FF
expect fail "last frame missing" "$tmp/x"
write_log "$tmp/x" vcan0 5A0#00 "${frames[@]:1}" 5AF#FF
expect fail "first frame missing" "$tmp/x"
write_log "$tmp/x" vcan0 5A0#00 "${frames[@]}" 5A1#DEADBEEF 5AF#FF
expect fail "extra frame" "$tmp/x"
write_log "$tmp/x" vcan0 5A0#00 "${frames[1]}" "${frames[0]}" "${frames[@]:2}" 5AF#FF
expect fail "two frames swapped" "$tmp/x"
write_log "$tmp/x" vcan0 5A0#00 5A1#DEADBEEE "${frames[@]:1}" 5AF#FF
expect fail "one data byte wrong" "$tmp/x"
bad_fd=("${frames[@]}")
for i in "${!bad_fd[@]}"; do
  if [[ ${bad_fd[i]} == 5A5##* ]]; then bad_fd[i]="5A5##4${bad_fd[i]#5A5##?}"; fi
done
write_log "$tmp/x" vcan0 5A0#00 "${bad_fd[@]}" 5AF#FF
expect fail "FD frame lost its BRS flag" "$tmp/x"
write_log "$tmp/x" vcan0 "${frames[@]}" 5AF#FF
expect fail "no start marker" "$tmp/x"
write_log "$tmp/x" vcan0 5A0#00 "${frames[@]}"
expect fail "no end marker" "$tmp/x"
write_log "$tmp/x" vcan1 5A0#00 "${frames[@]}" 5AF#FF
expect fail "other interface" "$tmp/x"
write_log "$tmp/x" vcan0 5A0#00 "${frames[@]}" 5AF#FF
sed -i '3s/^(\([0-9]*\)\.\([0-9]*\))/(\1.\2 )/' "$tmp/x"
expect fail "malformed timestamp" "$tmp/x"
write_log "$tmp/x" vcan0 5A0#00 "${frames[@]}" 5AF#FF
sed -i '4s/^(1700000000\./(1600000000./' "$tmp/x"
expect fail "timestamp going backwards" "$tmp/x"
: >"$tmp/x"
expect fail "empty log" "$tmp/x"
write_log "$tmp/x" vcan0 5A0#00 "${frames[@]}" 5AF#FF
echo "DROPCOUNT: dropped 3 CAN frames on 'vcan0' socket (total drops 3)" >>"$tmp/x"
expect fail "candump reported dropped frames" "$tmp/x"
expect fail "missing log" "$tmp/does-not-exist"

[ "$failures" -eq 0 ] || { echo "$failures checker self-test(s) failed"; exit 1; }
echo "all checker self-tests passed"
