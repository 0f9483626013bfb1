#!/usr/bin/env python3
"""firmware_no_heap_symbols: no allocation function may be defined in, or referenced by, a
linked firmware image (arm-none-eabi-nm). The same check run on probes/heap_probe.cpp's object
file must flag malloc, operator new[] and operator delete[], proving the check itself works.
With --require (demangled-name expressions) every image given by --experiment-elf must also
define them: the experiment images run the CANopen master and the cycle executor."""

import argparse
import re
import subprocess
import sys

FORBIDDEN = re.compile(
    r"^(malloc|free|calloc|realloc|reallocf|memalign|valloc|pvalloc|aligned_alloc|posix_memalign"
    r"|_malloc_r|_free_r|_calloc_r|_realloc_r|_memalign_r|_sbrk|_sbrk_r|sbrk"
    r"|_Znw\w*|_Zna\w*|_Zdl\w*|_Zda\w*"          # operator new / new[] / delete / delete[]
    r"|__cxa_allocate_exception|__cxa_throw|__wrap_\w+)$")


def heap_symbols(nm, path):
    out = subprocess.run([nm, str(path)], check=True, capture_output=True, text=True).stdout
    found = []
    for line in out.splitlines():
        fields = line.split()
        if fields and FORBIDDEN.match(fields[-1]):
            found.append(" ".join(fields[-2:]))  # "<type> <name>", e.g. "U malloc", "T _sbrk"
    return found


def defined_functions(nm, path):
    out = subprocess.run([nm, "-C", "--defined-only", str(path)], check=True, capture_output=True, text=True).stdout
    return [line.split(" ", 2)[-1] for line in out.splitlines() if len(line.split(" ", 2)) == 3]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--elf", action="append", required=True)
    ap.add_argument("--probe-object", required=True)
    ap.add_argument("--experiment-elf", action="append", default=[])
    ap.add_argument("--require", action="append", default=[])
    args = ap.parse_args()

    failures = 0
    probe = heap_symbols(args.nm, args.probe_object)
    names = {s.split()[-1] for s in probe}
    if not {"malloc", "_Znaj", "_ZdaPv"} <= names:
        print(f"FAIL: the check does not flag the heap probe (found {probe}); it cannot be trusted")
        failures += 1
    else:
        print(f"ok: check flags the probe: {', '.join(probe)}")
    for elf in args.elf:
        found = heap_symbols(args.nm, elf)
        if found:
            print(f"FAIL {elf}: heap symbols {', '.join(found)}")
            failures += 1
        else:
            print(f"ok {elf}: no heap symbols")
    for elf in args.experiment_elf:
        names = defined_functions(args.nm, elf)
        for required in args.require:
            pattern = re.compile(required)
            hits = [n for n in names if pattern.search(n)]
            if not hits:
                print(f"FAIL {elf}: defines nothing matching {required!r}")
                failures += 1
            else:
                print(f"ok {elf}: {len(hits)} function(s) matching {required!r}, e.g. {hits[0][:100]}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
