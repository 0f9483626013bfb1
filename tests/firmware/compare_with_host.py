#!/usr/bin/env python3
"""firmware_matches_host: the firmware under QEMU and the host twin (the same
firmware_experiment.cpp built for the build machine) must print identical lines: identical
float bits of every per-trial RMS and maximum error, and identical FNV-1a hashes of the
learned table and the training state. Diagnostics ('#' lines) are firmware-only and skipped.
On a mismatch the first differing line is shown with the difference in units in the last
place of each float field."""

import argparse
import pathlib
import re
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import firmware_output  # noqa: E402

FLOAT_BITS_RE = re.compile(r"0x([0-9a-f]{8})\(")


def ulp_report(a, b):
    fa, fb = FLOAT_BITS_RE.findall(a), FLOAT_BITS_RE.findall(b)
    if len(fa) != len(fb):
        return "different fields"
    diffs = [abs(int(x, 16) - int(y, 16)) for x, y in zip(fa, fb)]  # same sign: bit distance = ULPs
    return "float differences in ULP: " + ", ".join(map(str, diffs))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runner", required=True)
    ap.add_argument("--twin", required=True)
    ap.add_argument("--image-dir", required=True, type=pathlib.Path)
    ap.add_argument("--profile", action="append", required=True)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--machine", default="mps2-an386", help="QEMU board: mps2-an386 (M4) or mps2-an500 (M7)")
    args = ap.parse_args()
    runner = firmware_output.load_runner(args.runner)

    failures = 0
    for profile in args.profile:
        status, fw_out, err = runner.run(args.image_dir / f"ilc_firmware_{profile}.elf", args.timeout, machine=args.machine)
        host = subprocess.run([args.twin, profile], capture_output=True, text=True, timeout=args.timeout)
        if status != 0 or host.returncode != 0:
            print(f"FAIL {profile}: firmware status {status}, host twin status {host.returncode}\n{err}{host.stderr}")
            failures += 1
            continue
        try:  # both must be complete, valid outputs: comparing two empty outputs proves nothing
            firmware_output.parse(fw_out, expect_diagnostics=True)
            firmware_output.parse(host.stdout, expect_diagnostics=False)
        except ValueError as e:
            print(f"FAIL {profile}: {e}")
            failures += 1
            continue
        fw, hs = firmware_output.comparable_lines(fw_out), firmware_output.comparable_lines(host.stdout)
        if fw != hs:
            for i, (a, b) in enumerate(zip(fw, hs)):
                if a != b:
                    print(f"FAIL {profile}: line {i + 1} differs ({ulp_report(a, b)})\n  firmware: {a}\n  host:     {b}")
                    break
            else:
                print(f"FAIL {profile}: {len(fw)} firmware lines, {len(hs)} host lines")
            failures += 1
            continue
        print(f"ok {profile}: {len(fw)} lines bit-identical; {fw[-2]}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
