"""The firmware experiment's output format, shared by the tests/firmware checks.

A run prints (firmware_experiment.cpp; every profile, the M7 image's m7_paper too):
  ilc-firmware profile=<p> n=8 m=6 L=9 K=<K> trials=<T> scalar=float
  trial=<i> tracked=<n> segment_end=<k> events=0x<hh> rms=<float> max=<float>     (T lines)
  loop cycles=<n> overruns=<n> return_cycles=<n> syncs=<n> frames=<n> faults=<n>
  table_bytes=<b> table_fnv1a64=0x<16 hex> state_fnv1a64=0x<16 hex>
  result=ok complete_at_trial=<i> first_rms=<float> last_rms=<float>
and the firmware alone adds diagnostics starting with '#':
  # stack_peak_bytes=<b> stack_size_bytes=<b> controller_bytes=<b> [rig_bytes=<b>]   (rig_bytes: the
                          images' bus, master, simulated cell and executors; controller_bytes: the M7
                          image's data alone)
  # model_bytes=<b> model_address=0x<8 hex> data_address=0x<8 hex>   (the M7 image, whose model
                                                                      is a constant in flash)
where <float> is 0x<8 hex digits of the IEEE-754 bits>(<d.ddddde+XX>).
"""

import importlib.util
import re
import struct

FLOAT = r"0x([0-9a-f]{8})\(([-0-9.e+a-z]+)\)"
HEADER_RE = re.compile(r"^ilc-firmware profile=(\w+) n=8 m=6 L=9 K=(\d+) trials=(\d+) scalar=float$")
TRIAL_RE = re.compile(r"^trial=(\d+) tracked=(\d+) segment_end=(\d+) events=0x([0-9a-f]{2}) "
                      rf"rms={FLOAT} max={FLOAT}$")
LOOP_RE = re.compile(r"^loop cycles=(\d+) overruns=(\d+) return_cycles=(\d+) syncs=(\d+) frames=(\d+) faults=(\d+)$")
HASH_RE = re.compile(r"^table_bytes=(\d+) table_fnv1a64=0x[0-9a-f]{16} state_fnv1a64=0x[0-9a-f]{16}$")
RESULT_RE = re.compile(rf"^result=ok complete_at_trial=(\d+) first_rms={FLOAT} last_rms={FLOAT}$")
STACK_RE = re.compile(r"^# stack_peak_bytes=(\d+) stack_size_bytes=(\d+) controller_bytes=(\d+)(?: rig_bytes=(\d+))?$")
MODEL_RE = re.compile(r"^# model_bytes=(\d+) model_address=0x([0-9a-f]{8}) data_address=0x([0-9a-f]{8})$")

WEIGHTS_PER_ROW = 8 + 8 * 9 + 8 * 9 * 6  # n + nL + nLm, constant kernel (no kernel state)


def bits_to_float(hex_bits):
    return struct.unpack("<f", struct.pack("<I", int(hex_bits, 16)))[0]


def check_float(hex_bits, decimal, what):
    """The decimal rendering must agree with the exact bits to its 6 significant digits."""
    value = bits_to_float(hex_bits)
    shown = float(decimal)
    if not (abs(value - shown) <= 1e-5 * abs(value) + 1e-45):
        raise ValueError(f"{what}: 0x{hex_bits} is {value!r} but prints as {decimal}")
    return value


def parse(text, expect_diagnostics):
    """Validates a complete output; returns a dict of the parsed figures. Raises ValueError."""
    lines = text.splitlines()
    diagnostics = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if not l.startswith("#")]
    if not body:
        raise ValueError("no output")
    m = HEADER_RE.match(body[0])
    if not m:
        raise ValueError(f"bad header line: {body[0]!r}")
    result = {"profile": m.group(1), "K": int(m.group(2)), "trials": int(m.group(3)), "rms": []}
    trials = result["trials"]
    if len(body) != 1 + trials + 3:
        raise ValueError(f"expected {1 + trials + 3} lines besides diagnostics, got {len(body)}")
    for i in range(trials):
        line = body[1 + i]
        t = TRIAL_RE.match(line)
        if not t:
            raise ValueError(f"bad trial line: {line!r}")
        if int(t.group(1)) != i + 1:
            raise ValueError(f"trial lines out of order at {line!r}")
        tracked, segment_end = int(t.group(2)), int(t.group(3))
        if not (1 <= tracked <= result["K"] and segment_end < result["K"]):
            raise ValueError(f"trial figures out of range: {line!r}")
        result["rms"].append(check_float(t.group(5), t.group(6), f"trial {i + 1} rms"))
        check_float(t.group(7), t.group(8), f"trial {i + 1} max")
    lp = LOOP_RE.match(body[1 + trials])
    if not lp:
        raise ValueError(f"bad loop line: {body[1 + trials]!r}")
    cycles, overruns, return_cycles, syncs, frames, faults = map(int, lp.groups())
    # The trials ran in the cycle executor over the CANopen master: every trial cycle and
    # every return-move cycle is one SYNC (plus the fault-reset cycles, of which a clean run
    # has none), and nothing faulted.
    if not (cycles >= trials and syncs == cycles + return_cycles and frames > 10 * syncs and faults == 0):
        raise ValueError(f"the loop line does not describe a clean run over the bus: {body[1 + trials]!r}")
    result["loop"] = {"cycles": cycles, "overruns": overruns, "return_cycles": return_cycles, "syncs": syncs}
    h = HASH_RE.match(body[2 + trials])
    if not h:
        raise ValueError(f"bad hash line: {body[2 + trials]!r}")
    if int(h.group(1)) != result["K"] * WEIGHTS_PER_ROW * 4:
        raise ValueError(f"table_bytes {h.group(1)} != K * {WEIGHTS_PER_ROW} * 4")
    r = RESULT_RE.match(body[3 + trials])
    if not r:
        raise ValueError(f"bad or failing result line: {body[3 + trials]!r}")
    result["complete_at_trial"] = int(r.group(1))
    first = check_float(r.group(2), r.group(3), "first_rms")
    last = check_float(r.group(4), r.group(5), "last_rms")
    if first != result["rms"][0] or last != result["rms"][-1]:
        raise ValueError("first_rms/last_rms differ from the trial lines")
    if expect_diagnostics:
        model = [MODEL_RE.match(l) for l in diagnostics[1:]]
        if not 1 <= len(diagnostics) <= 2 or not STACK_RE.match(diagnostics[0]) or not all(model):
            raise ValueError(f"expected a stack diagnostic line (and a model line), got {diagnostics!r}")
        if model:
            result["model_bytes"] = int(model[0].group(1))
            result["model_address"] = int(model[0].group(2), 16)
            result["data_address"] = int(model[0].group(3), 16)
        s = STACK_RE.match(diagnostics[0])
        result["stack_peak"], result["stack_size"], result["controller_bytes"] = map(int, s.groups()[:3])
        result["rig_bytes"] = int(s.group(4)) if s.group(4) else None
        if not 0 < result["stack_peak"] < result["stack_size"]:
            raise ValueError(f"stack peak {result['stack_peak']} not within the stack {result['stack_size']}")
    elif diagnostics:
        raise ValueError(f"unexpected diagnostic lines: {diagnostics!r}")
    return result


def comparable_lines(text):
    """The lines both the firmware and the host twin print (diagnostics removed)."""
    return [l for l in text.splitlines() if not l.startswith("#")]


def load_runner(path):
    """Import tools/firmware/scripts/run_qemu.py (given by path) as a module."""
    spec = importlib.util.spec_from_file_location("run_qemu", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
