#!/usr/bin/env python3
"""firmware_qemu_run: each image runs to completion on QEMU mps2-an386, exits with status 0
and prints the documented output format (firmware_output.py), including a successful verdict.
The run time is printed for information only (not checked: timings are noisy here)."""

import argparse
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import firmware_output  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runner", required=True, help="tools/firmware/scripts/run_qemu.py")
    ap.add_argument("--image-dir", required=True, type=pathlib.Path)
    ap.add_argument("--profile", action="append", required=True, help="small, paper, ...")
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--machine", default="mps2-an386", help="QEMU board: mps2-an386 (M4) or mps2-an500 (M7)")
    args = ap.parse_args()
    runner = firmware_output.load_runner(args.runner)

    failures = 0
    for profile in args.profile:
        image = args.image_dir / f"ilc_firmware_{profile}.elf"
        if not image.is_file():
            print(f"FAIL {profile}: no image {image} (did firmware_build run?)")
            failures += 1
            continue
        start = time.monotonic()
        status, out, err = runner.run(image, args.timeout, machine=args.machine)
        elapsed = time.monotonic() - start
        if status != 0:
            print(f"FAIL {profile}: exit status {status}\n--- stdout\n{out}--- stderr\n{err}")
            failures += 1
            continue
        try:
            r = firmware_output.parse(out, expect_diagnostics=True)
        except ValueError as e:
            print(f"FAIL {profile}: {e}\n--- output\n{out}")
            failures += 1
            continue
        if r["profile"] != profile:
            print(f"FAIL {profile}: image reports profile {r['profile']}")
            failures += 1
            continue
        print(f"ok {profile}: K={r['K']} trials={r['trials']} rms {r['rms'][0]:.4e} -> {r['rms'][-1]:.4e}, "
              f"whole trajectory in Omega_D at trial {r['complete_at_trial']}, "
              f"stack peak {r['stack_peak']}/{r['stack_size']} B, controller {r['controller_bytes']} B, "
              f"QEMU wall time {elapsed:.2f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
