#!/usr/bin/env python3
"""tools/study writes what it says: the sweep's tables and SVG plots (well-formed,
one polyline per series), and the suite's table and per-teacher CSV with one row
per teacher and noise seed."""
import csv, os, subprocess, sys, xml.etree.ElementTree as ET

study, bindir, work = sys.argv[1], sys.argv[2], sys.argv[3]
fails = 0
def check(cond, what):
    global fails
    if not cond:
        print("FAIL:", what); fails += 1

r = subprocess.run([study, "--sweep", "--seeds", "1", "--plant", "direct", "--out", work, "--bin", bindir],
                   capture_output=True, text=True)
check(r.returncode == 0, "tools/study --sweep exits 0: " + r.stderr[-400:])
for axis, rows in (("noise", 5), ("latency", 3)):
    for kind, lines in (("error", 4), ("ratio", 1)):
        path = os.path.join(work, f"real-cell_{axis}_{kind}.svg")
        check(os.path.exists(path), path + " written")
        if os.path.exists(path):
            root = ET.parse(path).getroot()
            polylines = [e for e in root.iter() if e.tag.endswith("polyline")]
            check(len(polylines) == lines, f"{path}: {lines} series")
            for p in polylines:
                check(len(p.get("points").split()) == rows, f"{path}: {rows} points per series")
md = open(os.path.join(work, "real-cell_sweeps.md")).read()
check(sum(1 for l in md.splitlines() if l.startswith("| ")) == 2 + 5 + 3, "sweep tables: a header and a row per value")

r = subprocess.run([study, "--scenarios", "2", "--seed", "202", "--noise-seeds", "1,2", "--plant", "direct",
                    "--out", work, "--bin", bindir], capture_output=True, text=True)
check(r.returncode == 0, "tools/study --scenarios exits 0: " + r.stderr[-400:])
rows = list(csv.DictReader(open(os.path.join(work, "real-cell_suite_s202.csv"))))
check(len(rows) == 2 * 2 * 2, "one CSV row per distance x teacher x noise seed (got %d)" % len(rows))
check({r["distance_m"] for r in rows} == {"0", "2.25"}, "both distances")
table = open(os.path.join(work, "real-cell_suite_s202.md")).read()
check("1.685 m (built-in)" in table and "2.25 m" in table, "the table names both distances")
sys.exit(1 if fails else 0)
