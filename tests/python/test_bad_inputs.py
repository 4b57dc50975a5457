# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""Garbage into every entry point: a Python exception each time, never a crash."""

import math

import numpy as np
import pytest

import vpf

GARBAGE = [None, 0, -1, 2**70, math.nan, math.inf, "", "x", b"\x00", [], [None], [[]], {},
           {"a": 1}, object(), np.zeros((0,)), np.zeros((2, 2)), np.array(["a"]),
           np.full(3, np.nan), (1, 2, 3, 4), [math.nan, 0.0], slice(1), vpf.Params()]


def call(f, *args, **kwargs):
    """f(...) either returns or raises an ordinary Python exception (a crash ends the test run)."""
    try:
        f(*args, **kwargs)
    except (ValueError, TypeError, KeyError, IndexError, OverflowError, AttributeError,
            RuntimeError, OSError):
        pass


@pytest.mark.parametrize("g", GARBAGE, ids=lambda g: type(g).__name__)
def test_garbage_never_crashes(g):
    ranges = np.full(8, 2.0)
    angles = np.linspace(-3, 3, 8)
    ctl = vpf.GoalController()
    call(ctl.step, g, (1, 0), ranges, angles)
    call(ctl.step, (0, 0, 0), g, ranges, angles)
    call(ctl.step, (0, 0, 0), (1, 0), g, angles)
    call(ctl.step, (0, 0, 0), (1, 0), ranges, g)
    call(ctl.step, (0, 0, 0), (1, 0), ranges, angles, hit=g)
    call(ctl.step, (0, 0, 0), (1, 0), ranges, angles, robot_id=g)
    call(ctl.step, (0, 0, 0), (1, 0), ranges, angles, range_max=g)
    call(ctl.step, (0, 0, 0), (1, 0), ranges, angles, dt=g)
    f = vpf.FollowerController()
    call(f.step, (0, 0, 0), g, (1, 3.1), ranges, angles)
    call(f.step, (0, 0, 0), {"visible": g, "range": g}, (1, 3.1), ranges, angles)
    call(f.step, (0, 0, 0), None, g, ranges, angles)
    sim = vpf.Simulation("narrow_passage", 0)
    call(sim.step, g)
    call(sim.step, [g, None, None])
    call(sim.step, [None, None, g])
    call(sim.params, g)
    call(vpf.load_scenario, g)
    call(vpf.load_scenario, "narrow_passage", set={"termination.t_max": g})
    call(vpf.load_scenario, "narrow_passage", set={"robots[0].start.x": g})
    call(vpf.load_scenario, "narrow_passage", controller=g)
    call(vpf.run, "narrow_passage", seeds=g, jobs=1, trajectories=False)
    call(vpf.run, "narrow_passage", seeds=[0], jobs=g, trajectories=False)
    call(vpf.Simulation, "narrow_passage", g)
    call(vpf.read_run, g)
    # still works afterwards
    assert sim.step([None, None, None]) in (True, False)


def test_nan_in_a_scan_is_the_firmware_contract():
    # REP-117: NaN is an invalid ray, not an error
    ctl = vpf.GoalController()
    r = np.full(8, 2.0)
    r[3] = np.nan
    _, _, status = ctl.step((0, 0, 0), (1, 0), r, np.linspace(-3, 3, 8))
    assert status == "ok"
