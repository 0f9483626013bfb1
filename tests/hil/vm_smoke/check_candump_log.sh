#!/usr/bin/env bash
# Host-side check of the log candump_roundtrip.sh produced: every line is in
# candump -L format on IFACE with non-decreasing timestamps, and between the
# start markers (5A0#00, at least one) and the single end marker (5AF#FF) the
# frames are exactly EXPECTED, in order.
#
# Usage: check_candump_log.sh LOG EXPECTED IFACE
set -euo pipefail

log=$1
expected=$2
iface=$3
fail() { echo "FAIL: $*" >&2; exit 1; }

[ -s "$log" ] || fail "candump log $log is missing or empty"
# candump -d reports frames the kernel dropped before candump read them.
if grep -q DROPCOUNT "$log"; then fail "candump dropped frames: $(grep DROPCOUNT "$log" | tail -1)"; fi

# FD frames: mask CANFD_FDF (0x4) out of the flags digit (see frames.expected).
normalise() {
  awk '{
    i = index($0, "##")
    if (i > 0) {
      f = index("0123456789ABCDEF", substr($0, i + 2, 1)) - 1
      if (f < 0) { print "BAD-FD-FLAGS " $0; next }
      f = (f >= 8 ? 8 : 0) + (f % 4)       # drop bit 2 (FDF), keep the others
      $0 = substr($0, 1, i + 1) sprintf("%X", f) substr($0, i + 3)
    }
    print
  }'
}

line_re="^\\(([0-9]+\\.[0-9]{6})\\) $iface ([0-9A-F]{3}|[0-9A-F]{8})#[0-9A-FR#]*\$"
prev=0
got=()
n=0
while IFS= read -r line; do
  n=$((n + 1))
  [[ $line =~ $line_re ]] || fail "line $n is not candump -L format on $iface: '$line'"
  ts=${BASH_REMATCH[1]}
  awk -v a="$prev" -v b="$ts" 'BEGIN { exit !(b >= a) }' \
    || fail "line $n: timestamp $ts is earlier than the previous one ($prev)"
  prev=$ts
  got+=("${line#* "$iface" }")
done <"$log"

starts=0
while [ $starts -lt ${#got[@]} ] && [ "${got[$starts]}" = 5A0#00 ]; do
  starts=$((starts + 1))
done
[ $starts -ge 1 ] || fail "the log does not begin with the start marker 5A0#00"
last=$(( ${#got[@]} - 1 ))
[ "${got[$last]}" = 5AF#FF ] || fail "the log does not end with the end marker 5AF#FF (got '${got[$last]}')"

actual=$(printf '%s\n' "${got[@]:$starts:$((last - starts))}" | normalise)
want=$(grep -v -e '^#' -e '^$' "$expected" | normalise)
if [ "$actual" != "$want" ]; then
  echo "FAIL: the frames candump received differ from $expected:" >&2
  diff <(printf '%s\n' "$want") <(printf '%s\n' "$actual") | sed 's/^/  /' >&2 || true
  exit 1
fi
echo "check_candump_log: OK: $(grep -vc -e '^#' -e '^$' "$expected") frames, exactly as expected"
