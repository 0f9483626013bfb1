#!/usr/bin/env python3
"""Smoke run of tools/hil-bench: the report files exist and are well-formed
(every variant, every metric with p50/p99/max and a histogram that adds up to
the count). The figures themselves are measurements and are not judged."""
import csv
import json
import os
import subprocess
import sys


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main():
    bench, build, out = sys.argv[1], sys.argv[2], sys.argv[3]
    r = subprocess.run([bench, "--quick", "--no-build", "--build", build, "--out", out], capture_output=True, text=True)
    print(r.stdout[-3000:])
    if r.returncode != 0:
        fail("hil-bench failed: " + r.stderr[-2000:])
    for name in ("latency.txt", "latency.csv", "latency.json"):
        if not os.path.getsize(os.path.join(out, name)):
            fail(name + " is empty")
    j = json.load(open(os.path.join(out, "latency.json")))
    labels = [v["label"] for v in j["variants"]]
    if len(labels) != 8:
        fail("expected 8 variants (loopback/vcan x lockstep/20 ms x controller/drives), got %s" % labels)
    if not any("vcan" in l for l in labels) or not any("loopback" in l for l in labels):
        fail("variants: %s" % labels)
    if not any("vcan" in n and ("VM" in n or "host" in n) for n in j["notes"]):
        fail("the report does not say where vcan ran: %s" % j["notes"])
    edges = j["histogram_upper_edges_us"]
    for v in j["variants"]:
        m = v["metrics"]
        key = "sync_to_last_setpoint_us" if v["label"].endswith("drives") else "sync_to_replies_us"
        if key not in m or m[key]["count"] < 200:
            fail("%s: %s missing or too few cycles" % (v["label"], key))
        for name, d in m.items():
            if len(d["histogram"]) != len(edges) + 1 or sum(d["histogram"]) != d["count"]:
                fail("%s %s: histogram does not add up" % (v["label"], name))
            if d["count"] and not (d["min"] <= d["p50"] <= d["p99"] <= d["max"]):
                fail("%s %s: percentiles out of order" % (v["label"], name))
        if "20 ms" in v["label"] and v["label"].endswith("controller") and m["sync_period_jitter_us"]["count"] < 200:
            fail("%s: no jitter figures" % v["label"])
    rows = list(csv.DictReader(open(os.path.join(out, "latency.csv"))))
    if {r["variant"] for r in rows} != set(labels):
        fail("latency.csv variants differ from latency.json")
    text = open(os.path.join(out, "latency.txt")).read()
    if "histogram sync_to_replies_us" not in text or "p99" not in text:
        fail("latency.txt lacks the histograms")
    print("hil-bench outputs well-formed:", ", ".join(labels))


main()
