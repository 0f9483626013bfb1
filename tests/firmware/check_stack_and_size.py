#!/usr/bin/env python3
"""firmware_stack_and_size: for each image,
  - the static worst-case stack bound (tools/firmware/scripts/stack_report.py, from GCC's
    -fstack-usage/-fcallgraph-info output plus library disassembly) must exist (no recursion,
    no unbounded frame, every indirect call resolved) and fit the reserved stack;
  - the stack high-water mark measured on QEMU must not exceed that bound (else the analysis
    missed a path);
and report the controller step()'s own worst-case stack and the image's section sizes
(text/data/bss/stack, arm-none-eabi-size -A). Optionally (the M7 image, whose model is a
constant in flash):
  --max-ram BYTES   .data + .bss + .stack must not exceed BYTES;
  --rom-symbol RE   the symbol whose demangled name matches RE (the model) must be read-only
                    data (nm type r/R) at an address below the RAM at 0x20000000, and is
                    reported with its size."""

import argparse
import json
import re
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import firmware_output  # noqa: E402

# Reset_Handler calls these in sequence, each with SP at the top of the stack. Indirect calls:
# the static constructors and the print sink (function pointers), and the CAN bus interface
# (virtual): the master's side calls the co-simulation's bus, whose waits run the cell; the
# cell's side (and the co-simulation's bus itself) calls the in-image bus's endpoints; the
# slaves' object dictionaries (virtual ObjectValues) call the drive's and the camera's values;
# the SDO server answers through the slaves' endpoint, the master's SDO client through the
# co-simulation's bus.
PROGRAM_ROOTS = ["^ilc_firmware_init$", "^main$", "^ilc_firmware_exit$"]
# A fault can happen at any depth: its report needs the exception frame (8 core + 18 FP
# words, lazy FP stacking reserves them) plus the handler's own stack, on top of the deepest
# program path.
FAULT_ROOT = "^ilc_firmware_fault$"
EXCEPTION_FRAME_BYTES = 104
STEP_ROOT = "IlcAlgorithm.*4stepE"  # the per-sample path (IlcController::step forwards to it)
RAM_ORIGIN = 0x20000000
INDIRECT = "_GLOBAL__sub_I_|print_line"
CO_BUS = r"CoSimulation<.*>::Bus::\w+\("
ENDPOINT = r"StaticMedium<.*>::Endpoint::\w+\("
OD_VALUES = r"canopen::(DriveSlave|CameraSlave)::(read|write)\("
INDIRECT_MAP = [
    rf"CoSimulation<.*>::Bus::=>{ENDPOINT}",
    rf"canopen::SdoServer::|canopen::PdoChannel::|canopen::ObjectDictionary::=>{ENDPOINT}|{OD_VALUES}",
    rf"canopen::SdoClient::=>{CO_BUS}|{ENDPOINT}",
    # (the slaves' functions that go through their dictionary; their read/write themselves do not)
    rf"canopen::DriveSlave::(apply_mapped_rpdo|send_mapped_tpdo|on_sdo_request)|canopen::CameraSlave::on_sdo_request"
    rf"=>{ENDPOINT}|{OD_VALUES}",
    rf"SlaveCell<|SyncTickSource<|canopen::DriveSlave::|canopen::CameraSlave::"
    rf"|Hardware = ilc::canopen::SlaveCell|SlaveCellLoop<"
    rf"|CoSimulatedCell<.*>::Peer::\w+\(|CoSimulation<.*>::Clock::\w+\(=>{ENDPOINT}",
    rf"canopen::Master::|canopen::CellHardware<|Hardware = ilc::canopen::CellHardware|TrialSequencer<=>{CO_BUS}",
    rf"canopen::Transmitter::=>{CO_BUS}|{ENDPOINT}",
    # (the co-simulated cell's constructor boots the slaves and builds the master)
    rf"run_experiment|ExperimentRig<|CoSimulatedCell<.*>::CoSimulatedCell\(=>{CO_BUS}|{ENDPOINT}|print_line",
]
PAINT_MARGIN = 64  # words the startup code leaves unpainted below its own frame


def short_name(label):
    """'ilc::Status ilc::IlcController<S, N>::step(int, ...) [with ...]' -> 'ilc::IlcController::step'."""
    out, depth = [], 0
    for ch in label.split("(")[0] if not label.startswith("_") else label:
        if ch == "<":
            depth += 1
        elif ch == ">":
            depth -= 1
        elif depth == 0:
            out.append(ch)
    return "".join(out).split(" ")[-1]


def sections(size_tool, elf):
    out = subprocess.run([size_tool, "-A", "-d", str(elf)], check=True, capture_output=True, text=True).stdout
    result = {}
    for line in out.splitlines():
        fields = line.split()
        if len(fields) == 3 and fields[0].startswith("."):
            result[fields[0]] = int(fields[1])
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runner", required=True)
    ap.add_argument("--stack-report", required=True)
    ap.add_argument("--build-dir", required=True, type=pathlib.Path)
    ap.add_argument("--profile", action="append", required=True)
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--step-root", default=STEP_ROOT, help="regular expression for the controller's step()")
    ap.add_argument("--max-ram", type=int, help="limit for .data + .bss + .stack in bytes")
    ap.add_argument("--rom-symbol", help="regular expression: a symbol that must be read-only data in ROM")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--machine", default="mps2-an386", help="QEMU board: mps2-an386 (M4) or mps2-an500 (M7)")
    args = ap.parse_args()
    runner = firmware_output.load_runner(args.runner)

    failures = 0
    for profile in args.profile:
        name = f"ilc_firmware_{profile}"
        elf = args.build_dir / f"{name}.elf"
        cmd = [sys.executable, args.stack_report, "--elf", str(elf), "--objdump", args.objdump,
               "--ci-dir", str(args.build_dir / "CMakeFiles" / f"{name}.dir"),
               "--indirect", INDIRECT, "--json"]
        if (args.build_dir / "ilc_hal").is_dir():  # hal/ built inside the firmware project: its .ci files
            cmd += ["--ci-dir", str(args.build_dir / "ilc_hal")]
        for entry in INDIRECT_MAP:
            cmd += ["--indirect-map", entry]
        for root in PROGRAM_ROOTS + [FAULT_ROOT, args.step_root]:
            cmd += ["--root", root]
        report = subprocess.run(cmd, capture_output=True, text=True)
        if report.returncode != 0:
            print(f"FAIL {profile}: stack analysis failed: {report.stderr}")
            failures += 1
            continue
        bounds = json.loads(report.stdout)
        step = [v for k, v in bounds.items() if "::step(" in k]
        fault = [v["bytes"] for k, v in bounds.items() if "ilc_firmware_fault" in k]
        program = max(v["bytes"] for k, v in bounds.items() if "::step(" not in k and "ilc_firmware_fault" not in k)

        status, out, err = runner.run(elf, args.timeout, machine=args.machine)
        try:
            r = firmware_output.parse(out, expect_diagnostics=True) if status == 0 else None
        except ValueError as e:
            r = None
            err += str(e)
        if r is None:
            print(f"FAIL {profile}: run failed (status {status}): {err}")
            failures += 1
            continue
        sec = sections(args.size, elf)
        text = sum(sec.get(s, 0) for s in (".isr_vector", ".text", ".rodata", ".ARM.extab", ".ARM.exidx",
                                           ".preinit_array", ".init_array"))
        print(f"{profile}: text {text} B, data {sec.get('.data', 0)} B, bss {sec.get('.bss', 0)} B "
              f"(controller {r['controller_bytes']} B), stack {sec.get('.stack', 0)} B; "
              f"RAM total {sec.get('.data', 0) + sec.get('.bss', 0) + sec.get('.stack', 0)} B")
        if len(step) != 1:
            print(f"FAIL {profile}: expected one controller step() in the image, found {len(step)}")
            failures += 1
            continue
        step_path = " > ".join(f"{short_name(n)} {f}" for n, f in step[0]["path"])
        print(f"{profile}: step() worst-case stack {step[0]['bytes']} B ({step_path})")
        worst = program + EXCEPTION_FRAME_BYTES + fault[0]
        print(f"{profile}: whole-program static bound {program} B, measured peak {r['stack_peak']} B, "
              f"with a fault report on top {worst} B, reserved {r['stack_size']} B")
        if worst > r["stack_size"]:
            print(f"FAIL {profile}: the static bound (with a fault report) exceeds the reserved stack")
            failures += 1
        if r["stack_peak"] > program + PAINT_MARGIN:
            print(f"FAIL {profile}: measured peak above the static bound: the analysis missed a path")
            failures += 1
        ram = sec.get(".data", 0) + sec.get(".bss", 0) + sec.get(".stack", 0)
        if args.max_ram is not None:
            verdict = "ok" if ram <= args.max_ram else "FAIL"
            print(f"{verdict} {profile}: RAM .data + .bss + .stack = {ram} B, limit {args.max_ram} B "
                  f"(.data + .bss = {sec.get('.data', 0) + sec.get('.bss', 0)} B)")
            if ram > args.max_ram:
                failures += 1
        if args.rom_symbol:
            symbols = subprocess.run([args.nm, "-S", "-C", str(elf)], check=True, capture_output=True,
                                     text=True).stdout.splitlines()
            hits = [l.split(maxsplit=3) for l in symbols if re.search(args.rom_symbol, l)]
            hits = [h for h in hits if len(h) == 4]
            if len(hits) != 1:
                print(f"FAIL {profile}: expected one symbol matching {args.rom_symbol!r}, found {len(hits)}")
                failures += 1
            else:
                address, size, kind, name = int(hits[0][0], 16), int(hits[0][1], 16), hits[0][2], hits[0][3]
                in_rom = kind in ("r", "R") and address + size <= RAM_ORIGIN
                print(f"{'ok' if in_rom else 'FAIL'} {profile}: {name} is {size} B of {'read-only' if kind in ('r', 'R') else kind} "
                      f"data at 0x{address:08x} ({'ROM' if address < RAM_ORIGIN else 'RAM'})")
                if not in_rom:
                    failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
