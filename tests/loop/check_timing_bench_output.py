#!/usr/bin/env python3
"""Check that a tools/timing-bench run produced well-formed output files.

  check_timing_bench_output.py DIR CYCLES

Checks the files and their structure, not timing figures (this machine's
timing is noise): loop.json (every statistic present, integer, ordered
min <= p50 <= p99 <= p99.9 <= max, counts equal the requested cycles),
loop_histogram.csv (bins sum to the counts), cycles.csv (one line per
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

    with open(os.path.join(d, "loop_histogram.csv")) as f:
        rows = list(csv.reader(f))
    if rows[0] != ["bin_us", "wake_latency_count", "step_time_count"] or rows[-1][0] != "overflow":
        fail("loop_histogram.csv: bad header or no overflow row")
    wake = sum(int(r[1]) for r in rows[1:])
    step = sum(int(r[2]) for r in rows[1:])
    if wake != cycles or step != cycles:
        fail(f"loop_histogram.csv sums {wake}/{step} != {cycles}")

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
