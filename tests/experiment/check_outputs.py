#!/usr/bin/env python3
"""Run ilc-demo and tools/plot-demo into a scratch directory and check what a
user reads: the exact CSV headers, one trials.csv row per method and trial,
and SVG plots that parse as XML and carry drawn data (what a browser renders)."""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

TRIALS_HEADER = "method,trial,segment_end_s,samples_tracked,rms_mm,max_mm,max_feature_err,left_permitted_region"
ERRORS_HEADER = "time_s,ex_mm,ey_mm,ez_mm,image_err_norm"
SVG = "{http://www.w3.org/2000/svg}"


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--demo", required=True)
    ap.add_argument("--plot", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--emulator", default="", help="command prefix for a cross-built demo (e.g. qemu-aarch64 -L ...)")
    a = ap.parse_args()
    demo = a.emulator.split() + [a.demo]
    shutil.rmtree(a.work, ignore_errors=True)
    trials = 8
    out = subprocess.run(demo + ["--config", a.config, "--trials", str(trials), "--out", a.work],
                         capture_output=True, text=True)
    if out.returncode != 0:
        fail("ilc-demo failed: " + out.stderr)
    if "ratio of final RMS" not in out.stdout or out.stdout.count("trial ") < 2 * trials:
        fail("ilc-demo did not print progress lines and the summary")
    # a bad option is refused before anything runs
    bad = subprocess.run(demo + ["--set", "ilc.f=-3", "--out", a.work + "/bad"], capture_output=True, text=True)
    if bad.returncode == 0 or "ilc.f" not in bad.stderr or os.path.exists(a.work + "/bad"):
        fail("ilc-demo accepted ilc.f=-3")
    # so are a malformed teacher file (its line and column named) and a teacher
    # the drives cannot follow (the sample, the joint and the reason named)
    os.makedirs(a.work, exist_ok=True)
    teachers = {"bad_cell.csv": "start_s,duration_s,d1,d2,d3,d4,d5,d6\n0,1.6,0.3,x,0,0,0,0\n",
                "too_fast.csv": "start_s,duration_s,d1,d2,d3,d4,d5,d6\n0,0.5,1.2,0,0,0,0,0\n"}
    for name, text in teachers.items():
        with open(os.path.join(a.work, name), "w") as f:
            f.write(text)
    for name, needle in (("bad_cell.csv", "bad_cell.csv:2: column 4 (d2): 'x' is not a number"),
                         ("too_fast.csv", "too fast for the drives: joint 1 speed")):
        bad = subprocess.run(demo + ["--set", "sim.demonstration=" + os.path.join(a.work, name), "--out", a.work + "/bad"],
                             capture_output=True, text=True)
        if bad.returncode != 2 or needle not in bad.stderr or os.path.exists(a.work + "/bad"):
            fail(f"ilc-demo with {name}: exit {bad.returncode}, stderr {bad.stderr!r}")

    with open(os.path.join(a.work, "trials.csv")) as f:
        lines = f.read().splitlines()
    if lines[0] != TRIALS_HEADER:
        fail("trials.csv header: " + lines[0])
    rows = list(csv.DictReader(lines))
    for m in ("ilc", "broyden"):
        got = [int(r["trial"]) for r in rows if r["method"] == m]
        if got != list(range(1, trials + 1)):
            fail(f"trials.csv rows for {m}: {got}")
    for r in rows:
        if r["left_permitted_region"] not in ("0", "1") or float(r["rms_mm"]) < 0:
            fail("bad row " + str(r))
    errs = [n for n in os.listdir(a.work) if n.startswith("errors_")]
    if not any(n.startswith("errors_ilc_1.") for n in errs) or f"errors_ilc_{trials}.csv" not in errs:
        fail("missing per-sample error files: " + str(errs))
    for n in errs:
        with open(os.path.join(a.work, n)) as f:
            if f.readline().strip() != ERRORS_HEADER:
                fail(n + " header")

    plot = subprocess.run([a.plot, a.work], capture_output=True, text=True)
    if plot.returncode != 0:
        fail("plot-demo failed: " + plot.stderr)
    expected = ["fig5_demonstration.svg", "fig6_rms.svg", "fig7_first_trial.svg", "fig9_last_trial.svg"]
    for name in expected:
        path = os.path.join(a.work, name)
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError) as e:
            fail(f"{name}: {e}")
        if root.tag != SVG + "svg":
            fail(f"{name}: root element is {root.tag}")
        paths = [p for p in root.iter(SVG + "path") if len(p.get("d", "")) > 200]
        texts = " ".join("".join(t.itertext()) for t in root.iter(SVG + "text"))
        if not paths:
            fail(f"{name}: no data drawn")
        if "Fig." not in texts:
            fail(f"{name}: no title")
    # A second run into the same directory leaves nothing of the first: no
    # traced trial or plot of the earlier run survives to be drawn again.
    for stale in ("errors_ilc_99.csv", "fig8_new_segment.svg"):
        with open(os.path.join(a.work, stale), "w") as f:
            f.write("stale\n")
    again = subprocess.run(demo + ["--config", a.config, "--trials", "2", "--quiet", "--out", a.work],
                           capture_output=True, text=True)
    if again.returncode != 0:
        fail("second ilc-demo run failed: " + again.stderr)
    left = sorted(n for n in os.listdir(a.work) if n.startswith("errors_") or n.startswith("fig"))
    if left != ["errors_broyden_1.csv", "errors_broyden_2.csv", "errors_ilc_1.csv", "errors_ilc_2.csv"]:
        fail("files left from the earlier run: " + str(left))
    print(f"ok: trials.csv ({len(rows)} rows), {len(errs)} error files, {len(expected)} plots checked, stale files removed")


if __name__ == "__main__":
    main()
