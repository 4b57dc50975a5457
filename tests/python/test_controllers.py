# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""The core in Python: vpf.Params, vpf.GoalController, vpf.FollowerController on given scans."""

import math

import numpy as np
import pytest

import vpf


def ring(n=360, r=5.0):
    angles = -math.pi + (np.arange(n) + 0.5) * 2 * math.pi / n
    return np.full(n, r), angles


def test_params_defaults_edit_and_validate():
    p = vpf.Params()
    assert p.v_max == 0.4 and p.escape is True
    assert vpf.Params.follower().v_max == 0.5
    p.k_t = 0.3
    assert p.k_t == 0.3 and p.validate() == "ok"
    p.radius = -1
    assert p.validate() == "invalid_params"
    with pytest.raises(AttributeError):
        p.no_such_gain = 1.0
    with pytest.raises(TypeError):
        p.v_max = "fast"
    p.method = vpf.Method.APF
    assert p.method == vpf.Method.APF


def test_goal_controller_drives_to_the_goal_in_free_space():
    ctl = vpf.GoalController()
    ranges, angles = ring()
    v, w, status = ctl.step((0, 0, 0), (3, 0), ranges, angles)
    assert status == "ok" and v > 0 and abs(w) < 1e-9
    assert ctl.info["mode"] == "free"
    # goal behind: it turns
    v, w, status = ctl.step((0, 0, 0), (0, 3), ranges, angles)
    assert abs(w) > 0
    # at the goal: delivered and latched
    _, _, status = ctl.step((3, 0, 0), (3, 0.01), ranges, angles)
    assert status == "delivered"
    ctl.reset()
    _, _, status = ctl.step((0, 0, 0), (3, 0), ranges, angles)
    assert status == "ok"


def test_goal_controller_slows_for_an_obstacle_ahead():
    ctl = vpf.GoalController()
    ranges, angles = ring()
    free_v, _, _ = ctl.step((0, 0, 0), (4, 0), ranges, angles)
    ctl.reset()
    near = ranges.copy()
    near[np.abs(angles) < 0.2] = 0.3
    v, _, status = ctl.step((0, 0, 0), (4, 0), near, angles)
    assert status == "ok" and v < free_v


def test_orca_goal_controller_gives_way_to_a_neighbour_it_is_told_of():
    p = vpf.Params()
    p.method = vpf.Method.ORCA
    p.escape = False
    ranges, angles = ring()
    ctl = vpf.GoalController(p)
    v_free, w_free, status = ctl.step((0, 0, 0), (4, 0), ranges, angles)
    assert status == "ok" and v_free > 0 and abs(w_free) < 1e-9
    # a robot 1.2 m ahead, coming straight at it: it turns off the line (the scan is left
    # empty: only the radio tells of it)
    ctl.reset()
    v, w, status = ctl.step((0, 0, 0), (4, 0), ranges, angles,
                            neighbours=[(7, 1.2, 0.0, -0.4, 0.0, 0.25)])
    assert status == "ok" and abs(w) > 0.1
    with pytest.raises((TypeError, ValueError)):
        ctl.step((0, 0, 0), (4, 0), ranges, angles, neighbours=[(7, 1.2)])
    with pytest.raises(ValueError, match="neighbour id"):
        ctl.step((0, 0, 0), (4, 0), ranges, angles,
                 neighbours=[(float("nan"), 1.2, 0.0, -0.4, 0.0, 0.25)])


def test_firmware_statuses_come_back_as_data():
    ctl = vpf.GoalController()
    ranges, angles = ring()
    _, _, status = ctl.step((math.nan, 0, 0), (3, 0), ranges, angles)
    assert status == "non_finite_input"
    _, _, status = ctl.step((0, 0, 0), (3, 0), ranges, angles[::-1].copy())
    assert status == "invalid_scan"


def test_follower_controller():
    ctl = vpf.FollowerController(vpf.Params.follower())
    ranges, angles = ring()
    leader = {"visible": True, "range": 2.0, "bearing": 0.0, "robot_id": 0}
    v, w, status = ctl.step((0, 0, 0), leader, (1.0, math.pi), ranges, angles)
    assert status == "ok" and v > 0
    assert ctl.info["leader_visible"] is True
    _, _, status = vpf.FollowerController().step((0, 0, 0), None, (1.0, math.pi), ranges, angles)
    assert status == "leader_unknown"
    with pytest.raises(ValueError, match="unknown key 'rng'"):
        ctl.step((0, 0, 0), {"rng": 2.0}, (1.0, math.pi), ranges, angles)


@pytest.mark.parametrize("kwargs, message", [
    ({"ranges": np.ones(10), "angles": np.ones(9)}, "differ in length"),
    ({"ranges": np.ones((2, 5)), "angles": np.ones(10)}, "1-D"),
    ({"ranges": np.ones(vpf.MAX_RAYS + 1), "angles": np.ones(vpf.MAX_RAYS + 1)}, "at most"),
    ({"ranges": ["x"] * 3, "angles": np.ones(3)}, "ranges"),
    ({"ranges": np.ones(3), "angles": np.ones(3), "hit": [1, 5, 1]}, "hit\\[1\\]"),
    ({"ranges": np.ones(3), "angles": np.ones(3), "hit": [1, 1]}, "hit"),
    ({"ranges": np.ones(3), "angles": np.ones(3), "range_max": -1.0}, "range_max"),
])
def test_bad_scans_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        vpf.GoalController().step((0, 0, 0), (1, 0), **kwargs)


def test_bad_pose_and_goal_raise():
    ranges, angles = ring()
    with pytest.raises(ValueError, match="pose"):
        vpf.GoalController().step((0, 0), (1, 0), ranges, angles)
    with pytest.raises(ValueError, match="goal"):
        vpf.GoalController().step((0, 0, 0), "here", ranges, angles)
