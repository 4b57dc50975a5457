#!/usr/bin/env python3
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""The overhead of the Python step API (issue #25), as a ratio.

A Python loop that observes every tick and calls sim.step with vpf's own commands (None for every
robot) runs the same seeds of narrow_passage as vpfsim (one process, --jobs 1, no trajectories,
no pictures); the ratio is the loop's wall time over vpfsim's, the median of --repeat runs each.
vpfsim's time includes its start-up and files; the second ratio, over the same seeds run by the
C++ loop inside this process (vpf.run, one thread), is what Python alone adds per tick.
Exits 1 when the ratio exceeds --limit (2: the issue's bar). Both sides must produce the same
outcomes, checked.

    PYTHONPATH=build/release/python python3 tests/bench/python_overhead.py --vpfsim build/release/vpfsim
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import vpf


def python_loop(scenario, seeds):
    outcomes = []
    start = time.perf_counter()
    for seed in seeds:
        sim = vpf.Simulation(scenario, seed, record_trajectory=False)
        none = [None] * len(sim.names)
        while True:
            obs = sim.observe()
            if not obs or not sim.step(none):
                break
        outcomes += sim.outcomes
    return time.perf_counter() - start, outcomes


def in_process(scenario, seeds):
    """The same seeds through vpf.run on one thread: the C++ loop without Python per tick."""
    start = time.perf_counter()
    vpf.run(scenario, seeds=seeds, jobs=1, trajectories=False)
    return time.perf_counter() - start


def cli(vpfsim, name, seeds, out):
    spec = ",".join(str(s) for s in seeds)
    start = time.perf_counter()
    subprocess.run([vpfsim, "--scenario", name, "--seeds", spec, "--jobs", "1", "--out", str(out),
                    "--quiet", "--no-pictures", "--no-trajectories", "--overwrite"], check=True)
    return time.perf_counter() - start


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vpfsim", required=True)
    ap.add_argument("--scenario", default="narrow_passage")
    ap.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--limit", type=float, default=2.0)
    ap.add_argument("--out", help="write the numbers as JSON here")
    a = ap.parse_args()
    seeds = list(range(a.seeds))
    scenario = vpf.load_scenario(a.scenario)
    py_times, cli_times, cpp_times = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "run"
        for _ in range(a.repeat):
            cli_times.append(cli(a.vpfsim, a.scenario, seeds, out))
            t, outcomes = python_loop(scenario, seeds)
            py_times.append(t)
            cpp_times.append(in_process(scenario, seeds))
        expected = list(vpf.read_run(out).robots["outcome"])
    if outcomes != expected:
        print(f"python_overhead: outcomes differ from vpfsim's: {outcomes} vs {expected}")
        return 1
    py, cl = statistics.median(py_times), statistics.median(cli_times)
    cpp = statistics.median(cpp_times)
    ratio = py / cl
    result = {"scenario": a.scenario, "seeds": len(seeds), "repeat": a.repeat,
              "python_loop_s": py, "vpfsim_s": cl, "in_process_s": cpp, "ratio": ratio,
              "ratio_in_process": py / cpp, "limit": a.limit}
    print(f"python_overhead: {a.scenario} seeds 0..{len(seeds) - 1}: Python step loop {py:.3f} s, "
          f"vpfsim {cl:.3f} s, C++ loop in process (vpf.run, 1 thread) {cpp:.3f} s "
          f"(medians of {a.repeat})")
    print(f"python_overhead: ratio Python loop / vpfsim {ratio:.2f} (limit {a.limit}); "
          f"Python loop / C++ loop in process {py / cpp:.2f} (the per-tick cost of Python alone)")
    if a.out:
        pathlib.Path(a.out).write_text(json.dumps(result, indent=2) + "\n")
    return 0 if ratio <= a.limit else 1


if __name__ == "__main__":
    sys.exit(main())
