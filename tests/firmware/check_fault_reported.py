#!/usr/bin/env python3
"""firmware_fault_reported: an image that executes an undefined instruction (probes/
fault_probe.cpp) must end the QEMU run with the fault exit status (70) and a '# FAULT' line
whose CFSR has UNDEFINSTR set and whose PC is the faulting instruction's address inside main.
Proves a crashing firmware fails the tests instead of hanging or passing."""

import argparse
import pathlib
import re
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import firmware_output  # noqa: E402

FAULT_EXIT_STATUS = 70
FAULT_RE = re.compile(r"^# FAULT exception=(\d+) hfsr=0x([0-9a-f]{8}) cfsr=0x([0-9a-f]{8}) .* pc=0x([0-9a-f]{8}) ", re.M)
UNDEFINSTR = 1 << 16


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runner", required=True)
    ap.add_argument("--image", required=True)
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--timeout", type=float, default=60.0)
    args = ap.parse_args()
    runner = firmware_output.load_runner(args.runner)

    status, out, err = runner.run(args.image, args.timeout)
    m = FAULT_RE.search(out)
    if status != FAULT_EXIT_STATUS or not m:
        print(f"FAIL: expected exit status {FAULT_EXIT_STATUS} and a FAULT line, got {status}\n"
              f"--- stdout\n{out}--- stderr\n{err}")
        return 1
    cfsr, pc = int(m.group(3), 16), int(m.group(4), 16)
    symbols = subprocess.run([args.nm, "-S", args.image], check=True, capture_output=True, text=True).stdout
    main_sym = [l.split() for l in symbols.splitlines() if l.endswith(" main")]
    if len(main_sym) != 1:
        print(f"FAIL: cannot find main in {args.image}")
        return 1
    start, size = int(main_sym[0][0], 16), int(main_sym[0][1], 16)
    if not cfsr & UNDEFINSTR:
        print(f"FAIL: CFSR 0x{cfsr:08x} does not report UNDEFINSTR")
        return 1
    if not start <= pc < start + size:
        print(f"FAIL: reported PC 0x{pc:08x} is outside main [0x{start:08x}, 0x{start + size:08x})")
        return 1
    print(f"ok: fault reported, exit status {status}, CFSR 0x{cfsr:08x}, PC 0x{pc:08x} in main")
    return 0


if __name__ == "__main__":
    sys.exit(main())
