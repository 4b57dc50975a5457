#!/usr/bin/env python3
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""Prints, as a Markdown table, the ratios issue #9 sets goals for, read off the Google
Benchmark JSON files in DIR (written by scripts/bench.sh): medians where repetitions exist.

Usage: scripts/bench_ratios.py DIR
"""
import json
import sys
from pathlib import Path


def load(directory):
    """name -> (items_per_second, real_time_ns, cpu_time_ns, rss_bytes counter or None); the
    median when aggregated."""
    out = {}
    for path in sorted(Path(directory).glob("*.json")):
        # python_overhead.json is not Google Benchmark's (see python_overhead below)
        for b in json.loads(path.read_text()).get("benchmarks", []):
            if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
                continue
            scale = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
            out[b.get("run_name", b["name"])] = (b.get("items_per_second"),
                                                 b["real_time"] * scale, b["cpu_time"] * scale,
                                                 b.get("rss_bytes"))
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    r = load(sys.argv[1])

    def ips(name):
        if name not in r or r[name][0] is None:
            sys.exit(f"bench_ratios: {name} is missing in {sys.argv[1]}")
        return r[name][0]

    def rss(name):
        if name not in r or r[name][3] is None:
            sys.exit(f"bench_ratios: {name} (counter rss_bytes) is missing in {sys.argv[1]}")
        return r[name][3]

    rows = [
        ("rays/s of BM_ScanFast/360 / BM_ScanBox2D/360", ips("BM_ScanFast/360") /
         ips("BM_ScanBox2D/360"), ">= 10", lambda x: x >= 10),
        ("time of BM_ControllerStep/360 / one BM_ScanBox2D/360 scan",
         r["BM_ControllerStep/360"][2] / r["BM_ScanBox2D/360"][2], "<= 0.1", lambda x: x <= 0.1),
        ("cost per robot-step of BM_WorldStep/1000 / BM_WorldStep/10",
         ips("BM_WorldStep/10") / ips("BM_WorldStep/1000"), "<= 2", lambda x: x <= 2),
        ("seeds/s of BM_BatchSeeds/2 / BM_BatchSeeds/1", ips("BM_BatchSeeds/2") /
         ips("BM_BatchSeeds/1"), ">= 1.5", lambda x: x >= 1.5),
        # issue #22: a traced floor plan keeps the fast scanner fast and loads in seconds
        ("rays/s of BM_ScanFast/360 / BM_ScanFastMap/360", ips("BM_ScanFast/360") /
         ips("BM_ScanFastMap/360"), "<= 3", lambda x: x <= 3),
        # issue #21: threads inside a seed, and what one more robot costs a worker
        ("robot-steps/s (wall) of BM_WorldStepThreads/2 / BM_WorldStepThreads/1",
         ips("BM_WorldStepThreads/2") / ips("BM_WorldStepThreads/1"), ">= 1.7",
         lambda x: x >= 1.7),
        ("cost per robot-step of BM_WorldStep/1000 / one BM_ScanFast/360 scan",
         (1e9 / ips("BM_WorldStep/1000")) / r["BM_ScanFast/360"][2], "<= 2.5",
         lambda x: x <= 2.5),
        ("time of BM_ControllerStep/360 / one BM_ScanFast/360 scan",
         r["BM_ControllerStep/360"][2] / r["BM_ScanFast/360"][2], "<= 0.5", lambda x: x <= 0.5),
        ("kB per robot of BM_SeedMemory: (RSS(4,000) - RSS(1,000)) / 3,000",
         (rss("BM_SeedMemory/4000") - rss("BM_SeedMemory/1000")) / 3000 / 1024, "<= 32",
         lambda x: x <= 32),
        ("seconds of BM_MapLoad/4000 (wall)", r["BM_MapLoad/4000"][1] / 1e9
         if "BM_MapLoad/4000" in r else ips("BM_MapLoad/4000"), "<= 5", lambda x: x <= 5),
    ]
    py = Path(sys.argv[1]) / "python_overhead.json"
    if py.is_file():
        # tests/bench/python_overhead.py (issue #25): a Python sim.step loop against vpfsim
        p = json.loads(py.read_text())
        rows.append((f"wall time of the Python step loop / vpfsim ({p['scenario']}, "
                     f"{p['seeds']} seeds)", p["ratio"], f"<= {p['limit']:g}",
                     lambda x, lim=p["limit"]: x <= lim))
    print("| ratio | measured | goal | met |")
    print("|---|---|---|---|")
    for label, value, goal, ok in rows:
        print(f"| {label} | {value:.3g} | {goal} | {'yes' if ok(value) else 'no'} |")
    print()
    print("| benchmark | items/s | CPU time per iteration |")
    print("|---|---|---|")
    for name, (items, _, cpu, _rss) in sorted(r.items()):
        items_s = f"{items:.4g}" if items is not None else "-"
        print(f"| {name} | {items_s} | {cpu / 1e3:.4g} us |")


if __name__ == "__main__":
    main()
