#!/usr/bin/env python3
"""firmware_m7_matches_runtime_model: the Cortex-M7 image (model built at compile time, constant
in flash, trained through IlcTrainer) and the M7 host twin with the model built by the same
builder at run time (`m7_paper_runtime`: its bound margin read from a volatile, so the compiler
cannot evaluate it) run the same experiment: every trial line and the hash line must be
identical, bit for bit. Equal bits show that constant evaluation builds the model that run-time
code builds, and that the M7's scalar code paths give what the host's SIMD paths give."""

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
    ap.add_argument("--twin", required=True, help="ilc_firmware_host_twin_m7 (run with 'm7_paper_runtime')")
    ap.add_argument("--timeout", type=float, default=120.0)
    args = ap.parse_args()
    runner = firmware_output.load_runner(args.runner)

    status, m7_out, err = runner.run(args.image, args.timeout, machine=args.machine)
    rt = subprocess.run([args.twin, "m7_paper_runtime"], capture_output=True, text=True, timeout=args.timeout)
    if status != 0 or rt.returncode != 0:
        print(f"FAIL: M7 image status {status}, run-time-model twin status {rt.returncode}\n{err}{rt.stderr}")
        return 1
    try:
        a = firmware_output.parse(m7_out, expect_diagnostics=True)
        b = firmware_output.parse(rt.stdout, expect_diagnostics=False)
    except ValueError as e:
        print(f"FAIL: {e}")
        return 1
    if (a["profile"], b["profile"]) != ("m7_paper", "m7_paper") or a["K"] != b["K"]:
        print(f"FAIL: profiles {a['profile']}/{b['profile']}, K {a['K']}/{b['K']}")
        return 1
    image, runtime = firmware_output.comparable_lines(m7_out), firmware_output.comparable_lines(rt.stdout)
    if image != runtime:
        for i, (x, y) in enumerate(zip(image, runtime)):
            if x != y:
                print(f"FAIL: line {i + 1} differs\n  image:    {x}\n  run time: {y}")
                break
        else:
            print(f"FAIL: {len(image)} image lines, {len(runtime)} run-time-model lines")
        return 1
    print(f"ok: {len(image)} lines bit-identical to the run-time model's; {image[-2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
