#!/usr/bin/env bash
# CTest driver of the vcan smoke test: runs candump_roundtrip.sh through
# tools/with-vcan (on the host if its kernel has vcan, else in the QEMU VM)
# and checks the candump log on the host. Fails, never skips, if vcan does
# not work.
#
# Usage: run_vm_smoke.sh WITH_VCAN WORK_DIR [with-vcan options...]
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
with_vcan=$1
work=$2
shift 2

# A fresh, writable work directory, shared with the VM. The scripts are
# copied into it so that the VM sees them even if the source tree lives
# somewhere the VM hides (e.g. under /tmp, a private tmpfs there).
rm -rf "$work"
mkdir -p "$work"
cp "$here/candump_roundtrip.sh" "$here/frames.send" "$work/"
cd "$work"

"$with_vcan" --iface vcan0 --mtu 72 --share "$work" "$@" -- \
  bash "$work/candump_roundtrip.sh" "$work/frames.send" "$work/candump.log"

"$here/check_candump_log.sh" "$work/candump.log" "$here/frames.expected" vcan0
