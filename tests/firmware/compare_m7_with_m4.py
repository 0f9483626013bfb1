#!/usr/bin/env python3
"""firmware_m7_matches_m4_paper: the Cortex-M7 image (model built at compile time, constant in
flash, trained through IlcTrainer) and the M4 example's paper profile (model built at run time
through IlcController; its host twin, which firmware_matches_host shows equal to the M4 image)
run the same experiment: every trial line and the hash line must be identical, bit for bit.
Only the header (profile name) differs. Equal bits show that the M7 image's in-image cell and
compile-time model are the M4 example's cell and run-time model, and that the M7's scalar code
paths give what the host's SIMD paths give."""

import argparse
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import firmware_output  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runner", required=True)
    ap.add_argument("--image", required=True, help="ilc_firmware_m7_paper.elf")
    ap.add_argument("--machine", default="mps2-an500")
    ap.add_argument("--m4-twin", required=True, help="ilc_firmware_host_twin (run with 'paper')")
    ap.add_argument("--timeout", type=float, default=120.0)
    args = ap.parse_args()
    runner = firmware_output.load_runner(args.runner)

    status, m7_out, err = runner.run(args.image, args.timeout, machine=args.machine)
    m4 = subprocess.run([args.m4_twin, "paper"], capture_output=True, text=True, timeout=args.timeout)
    if status != 0 or m4.returncode != 0:
        print(f"FAIL: M7 image status {status}, M4 twin status {m4.returncode}\n{err}{m4.stderr}")
        return 1
    try:
        a = firmware_output.parse(m7_out, expect_diagnostics=True)
        b = firmware_output.parse(m4.stdout, expect_diagnostics=False)
    except ValueError as e:
        print(f"FAIL: {e}")
        return 1
    if (a["profile"], b["profile"]) != ("m7_paper", "paper") or a["K"] != b["K"]:
        print(f"FAIL: profiles {a['profile']}/{b['profile']}, K {a['K']}/{b['K']}")
        return 1
    m7, m4_lines = firmware_output.comparable_lines(m7_out)[1:], firmware_output.comparable_lines(m4.stdout)[1:]
    if m7 != m4_lines:
        for i, (x, y) in enumerate(zip(m7, m4_lines)):
            if x != y:
                print(f"FAIL: line {i + 2} differs\n  M7: {x}\n  M4: {y}")
                break
        else:
            print(f"FAIL: {len(m7)} M7 lines, {len(m4_lines)} M4 lines")
        return 1
    print(f"ok: {len(m7)} lines bit-identical to the M4 paper profile; {m7[-2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
