#!/usr/bin/env python3
"""Instruction counts of single controller steps, from callgrind.

Runs ilc-step-cost under `valgrind --tool=callgrind --collect-atstart=no`; the
program brackets each measured step() with CALLGRIND_TOGGLE_COLLECT and dumps
the counters after it (CALLGRIND_DUMP_STATS_AT(label)), so every dump file
holds the instructions (Ir) of exactly one call. Prints a table per controller
and checks the constant-work contract:

  * the normal steps (ILC-NN: first sample, errors inside and outside the
    deadzone; Broyden: every sample after the first but the last) cost the
    same up to a spread (max - min) / min <= --max-spread-percent: no
    data-dependent loops, only data-dependent branches of a few instructions
    (deadzone, projection onto the bounds);
  * the samples that legitimately do less work (ILC-NN: the cut sample, the
    segment's last sample; Broyden: the first sample (no secant update yet)
    and the last one (no solve)) never cost more than the cheapest normal step;
  * with --repeat R, R runs give identical counts (callgrind is exact).

  step_cost_report.py --program build/.../ilc-step-cost [--work DIR]
                      [--max-spread-percent 1.0] [--repeat 1] [--json FILE] [--text FILE]
Exit status: 0 all checks pass, 1 a check failed, 2 the measurement could not be made.
"""
import argparse
import glob
import json
import os
import re
import shutil
import subprocess
import sys

NORMAL_KINDS = {"ilc": {"first", "inside", "outside"}, "broyden": {"normal"}}
LESS_WORK_KINDS = {"ilc": {"cut", "last"}, "broyden": {"first", "last"}}
REQUIRED_KINDS = {"ilc": {"first", "inside", "outside", "cut", "last"}, "broyden": {"first", "normal", "last"}}
MIN_NORMAL_SAMPLES = {"ilc": 18, "broyden": 10}


def run_once(valgrind, program, work):
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    cmd = [valgrind, "--tool=callgrind", "--collect-atstart=no",
           "--callgrind-out-file=" + os.path.join(work, "callgrind.out.%p"), program]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        sys.stderr.write(proc.stdout + proc.stderr)
        raise SystemExit(f"step_cost_report: {' '.join(cmd)} exited with {proc.returncode}")
    planned = [line[len("sample "):] for line in proc.stdout.splitlines() if line.startswith("sample ")]
    if "under valgrind" not in proc.stdout:
        raise SystemExit("step_cost_report: the program did not detect valgrind (client requests inactive)")
    counts = {}
    for path in glob.glob(os.path.join(work, "callgrind.out.*.*")):
        label = ir = None
        with open(path) as f:
            for line in f:
                if line.startswith("desc: Trigger: Client Request: "):
                    label = line.split(": ", 2)[2].replace("Client Request: ", "").strip()
                elif line.startswith("summary:") or (ir is None and line.startswith("totals:")):
                    ir = int(line.split()[1])
        if label is None or ir is None:
            raise SystemExit(f"step_cost_report: cannot read {path}")
        if label in counts:
            raise SystemExit(f"step_cost_report: label '{label}' dumped twice")
        counts[label] = ir
    missing = [p for p in planned if p not in counts]
    if missing or not planned:
        raise SystemExit(f"step_cost_report: samples without a dump: {missing or 'no samples planned'}")
    return planned, counts


def analyse(planned, counts, bound):
    # ilc / broyden: one camera (n = 8); ilc8c: one camera, constant basis (L = 1); ilc16 /
    # broyden16: two cameras (n = 16; ilc16 the constant basis, L = 1); ilc16t: two cameras,
    # first-order basis (L = 17). The same checks for all.
    pattern = re.compile(r"^(ilc|broyden)(16t|16|8c)?-(float|double) k=(\d+) kind=(\w+)$")
    groups = {}
    for label in planned:
        m = pattern.match(label)
        if not m:
            raise SystemExit(f"step_cost_report: unexpected label '{label}'")
        family, size, scalar, k, kind = m.group(1), m.group(2) or "", m.group(3), int(m.group(4)), m.group(5)
        groups.setdefault((family, size, scalar), []).append({"k": k, "kind": kind, "ir": counts[label]})
    report, failures = [], []
    for (family, size, scalar), samples in sorted(groups.items()):
        name = f"{family}{size}-{scalar}"
        kinds = {s["kind"] for s in samples}
        if not REQUIRED_KINDS[family] <= kinds:
            failures.append(f"{name}: sample kinds {sorted(kinds)} miss {sorted(REQUIRED_KINDS[family] - kinds)}")
            continue
        normal = [s["ir"] for s in samples if s["kind"] in NORMAL_KINDS[family]]
        if len(normal) < MIN_NORMAL_SAMPLES[family]:
            failures.append(f"{name}: only {len(normal)} normal samples")
        lo, hi = min(normal), max(normal)
        spread = 100.0 * (hi - lo) / lo
        entry = {"controller": name, "normal_samples": len(normal), "normal_min": lo, "normal_max": hi,
                 "normal_spread_percent": round(spread, 4), "bound_percent": bound, "samples": samples}
        for kind in sorted(LESS_WORK_KINDS[family]):
            values = [s["ir"] for s in samples if s["kind"] == kind]
            entry[kind] = values[0] if len(values) == 1 else values
            if max(values) > lo:
                failures.append(f"{name}: a '{kind}' sample costs {max(values)} Ir, more than the cheapest normal "
                                f"step ({lo} Ir)")
        if spread > bound:
            failures.append(f"{name}: normal steps spread {spread:.3f} % > {bound} % "
                            f"(min {lo}, max {hi} Ir): data-dependent work per step?")
        report.append(entry)
    return report, failures


def table(report):
    lines = [f"{'controller':<16} {'n':>3} {'min Ir':>8} {'max Ir':>8} {'spread %':>9}  less-work samples (Ir)"]
    for e in report:
        extra = ", ".join(f"{k} {e[k]}" for k in ("first", "last", "cut") if k in e)
        lines.append(f"{e['controller']:<16} {e['normal_samples']:>3} {e['normal_min']:>8} {e['normal_max']:>8} "
                     f"{e['normal_spread_percent']:>9.3f}  {extra}")
    lines.append("per sample:")
    for e in report:
        lines.append("  " + e["controller"] + ": " + " ".join(f"k{s['k']}:{s['kind']}={s['ir']}" for s in e["samples"]))
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--program", required=True)
    ap.add_argument("--valgrind", default=shutil.which("valgrind") or "valgrind")
    ap.add_argument("--work", default="out/timing/callgrind")
    ap.add_argument("--max-spread-percent", type=float, default=1.0)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--json")
    ap.add_argument("--text")
    a = ap.parse_args()
    if not os.path.exists(a.program):
        print(f"step_cost_report: no program at {a.program}", file=sys.stderr)
        return 2
    if not shutil.which(a.valgrind):
        print(f"step_cost_report: valgrind not found ('{a.valgrind}'; Debian package valgrind)", file=sys.stderr)
        return 2
    runs = [run_once(a.valgrind, a.program, os.path.join(a.work, f"run{i}")) for i in range(max(1, a.repeat))]
    planned, counts = runs[0]
    failures = []
    for i, (p, c) in enumerate(runs[1:], start=1):
        if p != planned or c != counts:
            diff = [lbl for lbl in planned if c.get(lbl) != counts.get(lbl)]
            failures.append(f"run {i} differs from run 0 on {diff[:5]}: callgrind counts must repeat exactly")
    report, more = analyse(planned, counts, a.max_spread_percent)
    failures += more
    text = table(report)
    sys.stdout.write(text)
    if a.text:
        os.makedirs(os.path.dirname(os.path.abspath(a.text)), exist_ok=True)
        with open(a.text, "w") as f:
            f.write(text)
    if a.json:
        os.makedirs(os.path.dirname(os.path.abspath(a.json)), exist_ok=True)
        with open(a.json, "w") as f:
            json.dump({"runs": len(runs), "controllers": report, "failures": failures}, f, indent=2)
    for msg in failures:
        print("FAIL " + msg, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
