#!/usr/bin/env bash
# Runs where the vcan interface is (the host or the vcan VM, via
# tools/with-vcan): checks the interface, records it with candump -L while
# sending FRAMES with cansend, and leaves the log for the host-side checker
# (check_candump_log.sh).
#
# Usage: candump_roundtrip.sh FRAMES_FILE LOG_FILE
# (LOG_FILE is written once, at the end: the capture itself goes to a tmpfs.)
# Needs ILC_VCAN_IFACE (set by tools/with-vcan).
#
# The log holds, in order: one or more start markers (5A0#00), the frames,
# one end marker (5AF#FF). The start marker is re-sent until candump shows
# it, which proves candump is bound before the real frames go out; the end
# marker proves every frame was received before candump is stopped.
set -euo pipefail

frames=$1
log=$2
iface=${ILC_VCAN_IFACE:?run this through tools/with-vcan (ILC_VCAN_IFACE unset)}
echo "candump_roundtrip: running on ${ILC_VCAN_WHERE:-?}, interface $iface"

for tool in ip candump cansend; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (can-utils / iproute2)" >&2; exit 1; }
done

link=$(ip link show dev "$iface") || { echo "FAIL: no interface $iface" >&2; exit 1; }
echo "$link"
head -n1 <<<"$link" | grep -Eq '<([^>]*,)?UP[,>]' || { echo "FAIL: $iface is not up" >&2; exit 1; }
head -n1 <<<"$link" | grep -Eq ' mtu 72 ' || { echo "FAIL: $iface does not have mtu 72 (CAN FD)" >&2; exit 1; }

# Only the smoke test's identifiers (standard 0x5A0-0x5AF, extended
# 0x1F5A5A0x): on a shared host interface other tests' traffic stays out.
# candump writes to a tmpfs (/dev/shm, private in the VM), not to LOG: LOG is
# on the 9p share, too slow under TCG to keep up (a capture there once logged
# 10,859 of 20,000 frames). -r gives the socket an 8 MiB receive buffer, -d
# prints a DROPCOUNT line for any frame the kernel dropped (which the host-side
# checker rejects); the capture is copied to LOG once candump has stopped.
capture_dir=/dev/shm
[ -d "$capture_dir" ] && [ -w "$capture_dir" ] || capture_dir=/tmp
capture=$(mktemp "$capture_dir/candump_roundtrip.XXXXXX")
candump -L -d -r 8388608 "$iface,5A0:7F0,1F5A5A00:1FFFFFF0" >"$capture" &
dump=$!
trap 'kill "$dump" 2>/dev/null || true; rm -f "$capture"' EXIT

wait_for() {  # wait_for FRAME [RESEND]: until LOG has a line ending in FRAME
  local _
  for _ in $(seq 1 100); do
    [ -z "${2:-}" ] || cansend "$iface" "$1"
    grep -q " $iface $1\$" "$capture" && return 0
    kill -0 "$dump" 2>/dev/null || { echo "FAIL: candump exited early" >&2; exit 1; }
    sleep 0.1
  done
  echo "FAIL: $1 never showed up in candump's output" >&2
  exit 1
}

wait_for 5A0#00 resend
sent=0
while read -r frame; do
  case "$frame" in ''|'#'*) continue ;; esac
  cansend "$iface" "$frame"
  sent=$((sent + 1))
done <"$frames"
cansend "$iface" 5AF#FF
wait_for 5AF#FF
kill -INT "$dump"
wait "$dump" || { echo "FAIL: candump exited with status $? when stopped" >&2; exit 1; }
cp "$capture" "$log"
rm -f "$capture"
trap - EXIT
echo "candump_roundtrip: sent $sent frames, candump logged $(wc -l <"$log") lines"
