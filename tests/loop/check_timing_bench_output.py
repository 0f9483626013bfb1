#!/usr/bin/env python3
"""Check that a tools/timing-bench run produced well-formed output files.

  check_timing_bench_output.py DIR CYCLES

Checks the files and their structure, not timing figures (this machine's
timing is noise): loop.json (every statistic present, integer, ordered
min <= p50 <= p99 <= p99.9 <= max, counts equal the requested cycles),
loop_histogram.csv (each series' bins and overflow sum to the counts, its
widths are loop.json's; the step's bins are finer than 1 us), cycles.csv (one line per
cycle), cyclictest.json parsed into timing.json, and the side-by-side table
timing.txt naming both. Exit 1 with a reason on the first problem.
"""
import csv
import json
import os
import sys


def fail(msg):
    print("check_timing_bench_output: " + msg, file=sys.stderr)
    sys.exit(1)


def check_stats(name, s, cycles):
    for key in ("count", "min", "avg", "p50", "p99", "p999", "max", "overflow"):
        if not isinstance(s.get(key), int):
            fail(f"{name}.{key} missing or not an integer: {s.get(key)!r}")
    if s["count"] != cycles:
        fail(f"{name}.count {s['count']} != {cycles}")
    if not (s["min"] <= s["p50"] <= s["p99"] <= s["p999"] <= s["max"]):
        fail(f"{name}: statistics out of order: {s}")


def main():
    if len(sys.argv) != 3:
        fail("usage: check_timing_bench_output.py DIR CYCLES")
    d, cycles = sys.argv[1], int(sys.argv[2])
    for f in ("loop.json", "loop_histogram.csv", "cycles.csv", "cyclictest.json", "timing.json", "timing.txt"):
        if not os.path.isfile(os.path.join(d, f)) or os.path.getsize(os.path.join(d, f)) == 0:
            fail(f"{f} missing or empty in {d}")
    loop = json.load(open(os.path.join(d, "loop.json")))
    if loop.get("cycles") != cycles or loop.get("period_ns") != 1000000:
        fail(f"loop.json: cycles {loop.get('cycles')} / period {loop.get('period_ns')}")
    check_stats("wake_latency", loop["wake_latency"], cycles)
    check_stats("step_time", loop["step_time"], cycles)
    if loop["log"]["pushed"] != cycles or loop["log"]["drained"] + loop["log"]["dropped"] != cycles:
        fail(f"log accounting: {loop['log']}")
    if "realtime" not in loop or "report" not in loop["realtime"]:
        fail("loop.json: no real-time report")

    # The step is a fraction of a microsecond on a fast machine: its bins must be
    # finer than 1 us, or p50 says nothing (and used to read below the min).
    if loop["step_time"]["bin_width"] >= 1000:
        fail(f"step_time: {loop['step_time']['bin_width']} ns bins cannot resolve a sub-microsecond step")

    with open(os.path.join(d, "loop_histogram.csv")) as f:
        rows = list(csv.reader(f))
    if rows[0] != ["series", "bin_lower_ns", "bin_width_ns", "count"]:
        fail(f"loop_histogram.csv: bad header {rows[0]}")
    sums = {"wake_latency": 0, "step_time": 0}
    overflow_rows = set()
    for r in rows[1:]:
        if len(r) != 4 or r[0] not in sums:
            fail(f"loop_histogram.csv: bad row {r}")
        stats = loop[r[0]]
        if int(r[2]) != stats["bin_width"]:
            fail(f"loop_histogram.csv: {r[0]} bin width {r[2]} != loop.json's {stats['bin_width']}")
        if r[1] == "overflow":
            overflow_rows.add(r[0])
            if int(r[3]) != stats["overflow"]:
                fail(f"loop_histogram.csv: {r[0]} overflow {r[3]} != loop.json's {stats['overflow']}")
        elif int(r[1]) % int(r[2]) != 0:
            fail(f"loop_histogram.csv: {r[0]} bin edge {r[1]} not a multiple of its width")
        sums[r[0]] += int(r[3])
    if overflow_rows != set(sums):
        fail(f"loop_histogram.csv: overflow rows for {sorted(overflow_rows)} only")
    if sums["wake_latency"] != cycles or sums["step_time"] != cycles:
        fail(f"loop_histogram.csv sums {sums} != {cycles}")

    with open(os.path.join(d, "cycles.csv")) as f:
        lines = f.read().splitlines()
    if not lines[0].startswith("cycle,release_ns,wake_latency_ns") or len(lines) - 1 != loop["log"]["drained"]:
        fail(f"cycles.csv: {len(lines) - 1} records, {loop['log']['drained']} drained")

    timing = json.load(open(os.path.join(d, "timing.json")))
    for side in ("loop", "cyclictest"):
        if side not in timing:
            fail(f"timing.json has no '{side}' part")
    ct = timing["cyclictest"]
    for key in ("min", "avg", "p50", "p99", "p999", "max", "cycles"):
        if not isinstance(ct.get(key), (int, float)):
            fail(f"timing.json cyclictest.{key} missing: {ct}")
    if ct["cycles"] != cycles:
        fail(f"cyclictest ran {ct['cycles']} cycles, not {cycles}")
    text = open(os.path.join(d, "timing.txt")).read()
    if "cyclictest" not in text or "wake-up latency" not in text or "step()" not in text:
        fail("timing.txt lacks the side-by-side rows")
    print(f"check_timing_bench_output: {d} is well-formed ({cycles} cycles)")


if __name__ == "__main__":
    main()
