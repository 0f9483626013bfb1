#!/usr/bin/env python3
"""firmware_heap_link_guard: linking probes/heap_probe.cpp (malloc, new[], delete[], free)
with the firmware's link options must fail with undefined references to the wrapped
allocation functions: heap use in firmware code is a link error, not a run-time surprise."""

import argparse
import pathlib
import subprocess
import sys

EXPECTED = ["__wrap_malloc", "__wrap__Znaj", "__wrap__ZdaPv", "__wrap_free"]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cmake", required=True)
    ap.add_argument("--build-dir", required=True, type=pathlib.Path)
    args = ap.parse_args()
    done = subprocess.run([args.cmake, "--build", str(args.build_dir), "--target", "ilc_firmware_heap_probe"],
                          capture_output=True, text=True)
    log = done.stdout + done.stderr
    missing = [s for s in EXPECTED if f"undefined reference to `{s}'" not in log]
    if done.returncode == 0 or missing:
        print(f"FAIL: build status {done.returncode}, expected link errors missing: {missing}\n{log}")
        return 1
    if (args.build_dir / "ilc_firmware_heap_probe.elf").exists():
        print("FAIL: the heap probe image exists although its link failed")
        return 1
    print("ok: heap use fails to link: " + ", ".join(EXPECTED))
    return 0


if __name__ == "__main__":
    sys.exit(main())
