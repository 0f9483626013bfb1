#!/usr/bin/env python3
"""The Cortex-M7 image's output against a host twin run of the same experiment on a model made
another way; every line but the header's profile name must be identical, bit for bit (every
trial's RMS and maximum error, the loop's and the bus's counts, the hashes of the learned table
and of the training state, the verdict).

  firmware_m7_matches_m4_paper       --twin ilc_firmware_host_twin --twin-profile paper
      the M4 paper profile: an IlcController whose model configure() builds at run time through
      the controller's setters (whole-row bounds) from demonstration.hpp. Equal bits show that
      the model the compiler built (constant evaluation, compact bounds) is the one the run-time
      code builds, that IlcTrainer on a const model trains as IlcController does, and that the
      M7's scalar code paths give what the host's give.
  firmware_m7_matches_runtime_model  --twin ilc_firmware_host_twin_m7 --twin-profile m7_paper_runtime
      the same builder (make_paper_model) run at run time, its bound margin read from a
      volatile so that the compiler cannot evaluate it."""

import argparse
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import firmware_output  # noqa: E402


def without_profile(lines):
    """The header with its profile name removed, then every other line."""
    head = " ".join(f for f in lines[0].split(" ") if not f.startswith("profile="))
    return [head] + lines[1:]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runner", required=True)
    ap.add_argument("--image", required=True, help="ilc_firmware_m7_paper.elf")
    ap.add_argument("--machine", default="mps2-an500")
    ap.add_argument("--twin", required=True, help="the host twin program")
    ap.add_argument("--twin-profile", required=True, help="its argument: paper or m7_paper_runtime")
    ap.add_argument("--timeout", type=float, default=120.0)
    args = ap.parse_args()
    runner = firmware_output.load_runner(args.runner)

    status, m7_out, err = runner.run(args.image, args.timeout, machine=args.machine)
    tw = subprocess.run([args.twin, args.twin_profile], capture_output=True, text=True, timeout=args.timeout)
    if status != 0 or tw.returncode != 0:
        print(f"FAIL: M7 image status {status}, twin ({args.twin_profile}) status {tw.returncode}\n{err}{tw.stderr}")
        return 1
    try:  # both complete, valid, successful runs: two empty outputs would compare equal
        a = firmware_output.parse(m7_out, expect_diagnostics=True)
        b = firmware_output.parse(tw.stdout, expect_diagnostics=False)
    except ValueError as e:
        print(f"FAIL: {e}")
        return 1
    if a["profile"] != "m7_paper" or a["K"] != b["K"] or a["trials"] != b["trials"]:
        print(f"FAIL: profiles {a['profile']}/{b['profile']}, K {a['K']}/{b['K']}, trials {a['trials']}/{b['trials']}")
        return 1
    image = without_profile(firmware_output.comparable_lines(m7_out))
    twin = without_profile(firmware_output.comparable_lines(tw.stdout))
    if image != twin:
        for i, (x, y) in enumerate(zip(image, twin)):
            if x != y:
                print(f"FAIL: line {i + 1} differs\n  M7 image: {x}\n  {args.twin_profile}: {y}")
                break
        else:
            print(f"FAIL: {len(image)} image lines, {len(twin)} twin lines")
        return 1
    print(f"ok: {len(image)} lines bit-identical to the twin's {args.twin_profile} run (profile name aside); "
          f"{image[-3]}; {image[-2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
