#!/usr/bin/env python3
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""vpf from Python (issue #25): the compare, a parameter sweep plotted with matplotlib, and a
20-line Python controller raced against vpf on `clutter`.

    PYTHONPATH=build/release/python python3 docs/python_example.py --seeds 20 --out /tmp/vpf-py

Writes <out>/sweep_noise.png (success against the laser's range noise) and prints three
tables. Debian packages only (python3-pandas, python3-matplotlib); no network.
"""

import argparse
import math
import pathlib

import matplotlib

matplotlib.use("Agg")  # files, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import vpf  # noqa: E402


def compare(scenarios, controllers, seeds, jobs):
    """vpfsim compare in a few lines: success rate and mean time per (scenario, controller)."""
    rows = []
    for sc in scenarios:
        for c in controllers:
            res = vpf.run(sc, seeds=seeds, jobs=jobs, controller=c, trajectories=False)
            s = res.summary
            rows.append({"scenario": sc, "controller": c, "success": res.success_rate(),
                         "mean_time_s": s.loc[s.outcome == "success", "time_s"].mean(),
                         "collisions": int(s.collisions.sum())})
    return pd.DataFrame(rows)


def sweep(scenario, key, values, seeds, jobs, png):
    """Success rate against one swept scenario key, plotted."""
    rates = [vpf.run(scenario, seeds=seeds, jobs=jobs, set={key: v}, trajectories=False)
             .success_rate() for v in values]
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot(values, rates, marker="o")
    ax.set_xlabel(key)
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title(f"{scenario}: success vs {key} ({len(seeds)} seeds)")
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)
    return pd.DataFrame({key: values, "success": rates})


def my_controller(o, p):
    """Turn towards the goal, steer away from the nearest return ahead, slow down near it."""
    x, y, th = o.pose
    gx, gy = o.goal
    heading = math.atan2(gy - y, gx - x) - th
    heading = math.atan2(math.sin(heading), math.cos(heading))
    r = np.where(np.isfinite(o.ranges), o.ranges, o.range_max)
    ahead = np.abs(o.angles) < 1.2
    if ahead.any():
        k = np.argmin(np.where(ahead, r, np.inf))
        near, at = r[k], o.angles[k]
        push = max(0.0, 1.0 - (near - p.radius) / 0.8)
        heading -= 1.5 * push * math.copysign(1.0, at if at != 0 else 1.0)
    front = r[np.abs(o.angles) < 0.4].min(initial=o.range_max) - p.radius
    v = p.v_max * max(0.0, math.cos(heading)) * min(1.0, max(0.0, front / 0.5))
    return (v, max(-p.omega_max, min(p.omega_max, 2.0 * heading)))


def race(scenario, seeds):
    """The Python controller in the loop of vpf.Simulation against vpf's own, seed by seed."""
    rows = []
    for seed in seeds:
        sim = vpf.Simulation(scenario, seed, record_trajectory=False)
        p = sim.params(0)
        while True:
            obs = sim.observe()
            if not obs:
                break
            if not sim.step([None if o.done else my_controller(o, p) for o in obs]):
                break
        mine = sim.result().summary.iloc[0]
        theirs = vpf.run(scenario, seeds=[seed], trajectories=False).summary.iloc[0]
        rows.append({"seed": seed, "python": mine.outcome, "python_time_s": mine.time_s,
                     "vpf": theirs.outcome, "vpf_time_s": theirs.time_s})
    return pd.DataFrame(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="python-example")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    seeds = range(a.seeds)
    pd.set_option("display.width", 120)

    print("== compare")
    print(compare(["u_trap", "clutter"], ["vpf", "vpf-reactive", "apf"], seeds, a.jobs).to_string(index=False))

    print("\n== sweep (clutter, sensor.noise_sigma)")
    table = sweep("clutter", "sensor.noise_sigma", [0.0, 0.05, 0.1, 0.2, 0.3, 0.5], seeds, a.jobs,
                  out / "sweep_noise.png")
    print(table.to_string(index=False))
    print(f"plot: {out / 'sweep_noise.png'}")

    print("\n== race on clutter: a 20-line Python controller against vpf")
    r = race("clutter", seeds)
    print(r.to_string(index=False))
    print(f"success: python {np.mean(r.python == 'success'):.2f}, vpf {np.mean(r.vpf == 'success'):.2f}")


if __name__ == "__main__":
    main()
