#!/usr/bin/env python3
"""Run a firmware image on QEMU's mps2-an386 board and return the firmware's exit status.

The image talks to the host through Arm semihosting only: its console output (SYS_WRITE0)
is routed to this process's standard output, and SYS_EXIT / SYS_EXIT_EXTENDED end QEMU with
the firmware's status (0 = success). No serial port, no monitor, no display.

  run_qemu.py ilc_firmware_paper.elf            # prints the firmware output, exits with its status
  run_qemu.py --timeout 60 image.elf > out.txt  # exit status 124 if the image has not stopped

The same command line by hand:
  qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \\
      -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost \\
      -kernel image.elf
(without the chardev option QEMU 7.2 writes semihosting output to its standard error).
"""

import argparse
import subprocess
import sys

TIMEOUT_STATUS = 124


def qemu_command(image, qemu="qemu-system-arm", machine="mps2-an386"):
    return [qemu, "-M", machine, "-nographic", "-monitor", "none", "-serial", "none",
            "-chardev", "stdio,id=semihost",
            "-semihosting-config", "enable=on,target=native,chardev=semihost",
            "-kernel", str(image)]


def run(image, timeout, qemu="qemu-system-arm", machine="mps2-an386"):
    """Returns (status, stdout text, stderr text); status TIMEOUT_STATUS on timeout."""
    try:
        done = subprocess.run(qemu_command(image, qemu, machine), stdin=subprocess.DEVNULL,
                              capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired as expired:
        def text(b):
            return b.decode(errors="replace") if isinstance(b, bytes) else (b or "")
        return TIMEOUT_STATUS, text(expired.stdout), text(expired.stderr)
    return done.returncode, done.stdout, done.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("image")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds (default 300)")
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--machine", default="mps2-an386")
    args = ap.parse_args()
    status, out, err = run(args.image, args.timeout, args.qemu, args.machine)
    sys.stdout.write(out)
    sys.stderr.write(err)
    if status == TIMEOUT_STATUS:
        print(f"run_qemu: {args.image} did not stop within {args.timeout} s", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
