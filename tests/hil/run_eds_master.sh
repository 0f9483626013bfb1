#!/usr/bin/env bash
# HIL test: the independent test master (eds_test_master.py: python-can and the
# EDS file, CiA 301/402 only) brings up drive 1 of ilc-sim on a real vcan0 (the
# host's, or the QEMU VM's via tools/with-vcan): identity, remap, mode 9, the
# CiA 402 enable sequence, synchronous velocity set-points, a quick stop by
# 0x605A. Then, on the host,
# candump's capture must show the SDO exchange and the standard PDOs: RPDO1
# 0x201 as controlword + target velocity (6 bytes: 06 00, 07 00, 0F 00 ...),
# TPDO1 0x181 as statusword + position (6 bytes), TPDO2 0x281 (4 bytes).
#
# Usage: run_eds_master.sh WITH_VCAN WORK BIN_DIR SOURCE_DIR [with-vcan options...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
with_vcan=$1 work=$2 bin=$3 src=$4
shift 4
sim=$bin/tools/sim_node/ilc-sim
[ -x "$sim" ] || { echo "FAIL: $sim not built"; exit 1; }
/usr/bin/python3 -c 'import can' || { echo "FAIL: /usr/bin/python3 has no python-can (Debian package python3-can)"; exit 1; }
rm -rf "$work"
mkdir -p "$work"
cp "$here/eds_test_master.py" "$src/hal/eds/ilc_servo_drive.eds" "$work/"

# Inside: candump to the VM's tmpfs, ilc-sim without the world node (the plant
# moves at every SYNC), the test master, then the capture onto the share.
cat > "$work/inside.sh" <<INSIDE
set -u
capture=\$(mktemp /tmp/ilc-eds-candump.XXXXXX)
candump -L -d -r 8388608 vcan0 > "\$capture" &
cpid=\$!
for _ in \$(seq 100); do ls -l /proc/\$cpid/fd 2>/dev/null | grep -q socket && break; sleep 0.05; done
sleep 0.2
"$sim" --can vcan0 --no-world-node --quiet > "$work/sim.out" 2>&1 &
spid=\$!
sleep 0.5
rc=0
/usr/bin/python3 "$work/eds_test_master.py" --iface vcan0 --eds "$work/ilc_servo_drive.eds" --node 1 \
  > "$work/master.out" 2>&1 || rc=\$?
kill -TERM \$spid; wait \$spid
sleep 0.2
kill -TERM \$cpid; wait \$cpid
cp "\$capture" "$work/vcan.log"
exit \$rc
INSIDE
rc=0
"$with_vcan" --iface vcan0 --share "$work" "$@" -- bash "$work/inside.sh" || rc=$?
cat "$work/master.out" 2>/dev/null || true
[ "$rc" -eq 0 ] || { echo "FAIL: the test master exited with $rc"; tail -5 "$work/sim.out" 2>/dev/null; exit 1; }

fails=0
need() {  # need WHAT EXTENDED-REGEX: a line of the capture matches
  if ! grep -Eq "$2" "$work/vcan.log"; then echo "FAIL: the capture has no $1"; fails=$((fails + 1)); fi
}
need "SDO request to drive 1" ' 601#[0-9A-F]{16}$'
need "SDO response of drive 1" ' 581#[0-9A-F]{16}$'
need "upload of 0x1000" ' 601#40001000'
need "remap of 0x1600" ' 601#2F001600'
need "RPDO1 with shutdown (0x0006)" ' 201#0600[0-9A-F]{8}$'
need "RPDO1 with switch on (0x0007)" ' 201#0700[0-9A-F]{8}$'
need "RPDO1 with enable operation (0x000F) and 0.5 rad/s" ' 201#0F0020A10700$'
need "TPDO1: statusword Operation enabled (0x0237) + position" ' 181#3702[0-9A-F]{8}$'
need "TPDO2: velocity actual 0.5 rad/s" ' 281#20A10700$'
need "quick stop option code 5 written" ' 601#2B5A600005000000$'
need "RPDO1 with quick stop (0x0002)" ' 201#0200[0-9A-F]{8}$'
need "TPDO1: statusword Quick stop active (0x0217)" ' 181#1702[0-9A-F]{8}$'
# After the remap no RPDO1 of the project layout (6 bytes, control byte 0x01 enable) and no 8-byte TPDO1.
after=$(awk '/ 601#2F001600/ { seen = 1 } seen' "$work/vcan.log")
if grep -Eq ' 181#[0-9A-F]{16}$' <<<"$after"; then echo "FAIL: an 8-byte (project layout) TPDO1 after the remap"; fails=$((fails + 1)); fi
echo "capture: $(grep -c ' 60[0-9A-F]#\| 58[0-9A-F]#' "$work/vcan.log") SDO frames, $(grep -c ' 201#' "$work/vcan.log") RPDO1, $(grep -c ' 181#' "$work/vcan.log") TPDO1"
[ "$fails" -eq 0 ] && echo "the test master's bring-up is on the bus as CiA 301/402 say"
exit $((fails > 0))
