# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""Step API: vpf.Simulation with a controller in the loop; bad input raises, never crashes."""

import math

import numpy as np
import pytest

import vpf


def test_none_commands_are_the_batch_run():
    sc = vpf.load_scenario("narrow_passage")
    sim = vpf.Simulation(sc, 2)
    ticks = 0
    while not sim.done:
        obs = sim.observe()
        if not obs:
            break
        sim.step([None] * len(obs))
        ticks += 1
    assert ticks > 10
    batch = vpf.run(sc, seeds=[2])
    res = sim.result()
    assert res.summary_csv == batch.summary_csv
    assert res.robots_csv == batch.robots_csv
    assert res.trajectory_csv(2) == batch.trajectory_csv(2)
    assert sim.outcomes == list(batch.robots["outcome"])


def test_observations_in_scenario_order():
    sim = vpf.Simulation("narrow_passage", 0)
    obs = sim.observe()
    assert [o.robot for o in obs] == [0, 1, 2]
    assert [o.name for o in obs] == [r["name"] for r in sim.scenario.robots]
    leader, follower = obs[0], obs[1]
    assert leader.ranges.dtype == np.float64 and leader.angles.shape == leader.ranges.shape
    assert np.all(np.diff(leader.angles) > 0)
    assert set(np.unique(leader.hit)) <= {0, 1, 2}
    assert leader.labels == "neighbours"  # the default: its own classifier and radio
    assert leader.goal is not None and follower.goal is None
    assert leader.leader is None
    assert follower.leader["robot_id"] == 0 and follower.leader["range"] > 0
    # sensing happens once a tick
    assert sim.observe()[0].pose == leader.pose
    assert sim.outcomes == ["running"] * 3


def test_labels_follow_the_scenario():
    sim = vpf.Simulation("narrow_passage", 0, set={"sensor.labels": "none"})
    o = sim.observe()[1]
    assert o.labels == "none"
    assert not np.any(o.hit == 2) and np.all(o.robot_id == -1)


def straight_to_goal(o, p):
    """A 20-line controller: turn to the goal, drive, slow down near walls ahead."""
    x, y, th = o.pose
    gx, gy = o.goal
    err = math.atan2(gy - y, gx - x) - th
    err = math.atan2(math.sin(err), math.cos(err))
    ahead = np.abs(o.angles) < 0.5
    front = np.nanmin(np.where(ahead, o.ranges, np.inf)) if ahead.any() else np.inf
    v = p.v_max * max(0.0, math.cos(err)) * min(1.0, max(0.0, (front - 0.4) / 0.6))
    return (v, 2.0 * err)


def test_a_python_controller_drives_under_the_same_rules():
    sim = vpf.Simulation("narrow_passage", 0)
    p = sim.params(0)
    while not sim.done:
        obs = sim.observe()
        if not obs:
            break
        sim.step([straight_to_goal(obs[0], p) if not obs[0].done else None, None, None])
    assert sim.done
    assert all(o in ("success", "stuck", "collision", "timeout", "circulation_failed")
               for o in sim.outcomes)
    t = sim.result().trajectory(0)
    lead = t[t["robot"] == 0]
    assert (lead["v_mps"] <= p.v_max).all()
    assert (lead["mode"].isin(["free", "delivered", "done"])).all()


def test_firmware_controller_in_python_reproduces_vpf():
    # vpf.GoalController fed the observations, its commands sent back: the robot moves exactly
    # as under vpf's own controller in the simulator (the same code on the same inputs)
    sc = vpf.load_scenario("clutter")
    sim = vpf.Simulation(sc, 1)
    ctl = vpf.GoalController(sim.params(0))
    while not sim.done:
        obs = sim.observe()
        if not obs:
            break
        o = obs[0]
        v, w, status = ctl.step(o.pose, o.goal, o.ranges, o.angles, hit=o.hit,
                                robot_id=o.robot_id, range_max=o.range_max,
                                full_circle=o.full_circle)
        sim.step([(v, w)])
    ours = sim.result().trajectory(1)
    theirs = vpf.run(sc, seeds=[1]).trajectory(1)
    n = min(len(ours), len(theirs))
    assert n > 50
    for c in ("x_m", "y_m", "theta_rad", "v_mps", "omega_radps"):
        assert list(ours[c][:n]) == list(theirs[c][:n]), c
    assert sim.outcomes == list(vpf.run(sc, seeds=[1], trajectories=False).robots["outcome"])


@pytest.mark.parametrize("commands, error, message", [
    ([None, None], ValueError, "2 commands for 3 robots"),
    ([(0.1, 0.0)] * 4, ValueError, "4 commands for 3 robots"),
    ([(float("nan"), 0.0), None, None], ValueError, "not finite"),
    ([None, (0.1, math.inf), None], ValueError, "not finite"),
    ([(0.1, 0.2, 0.3), None, None], ValueError, "expected 2 numbers"),
    ([("a", "b"), None, None], ValueError, "expected 2 numbers"),
    ([[[0.1], [0.2]], None, None], ValueError, "expected 2 numbers"),
    ("fast", TypeError, "one \\(v, omega\\)"),
    (3.0, TypeError, "one \\(v, omega\\)"),
])
def test_bad_commands_raise_with_a_clear_message(commands, error, message):
    sim = vpf.Simulation("narrow_passage", 0)
    with pytest.raises(error, match=message):
        sim.step(commands)
    # the simulation is still usable afterwards
    assert sim.step([None, None, None])


def test_numpy_commands_are_accepted():
    sim = vpf.Simulation("narrow_passage", 0)
    assert sim.step(np.array([[0.1, 0.0], [0.0, 0.0], [0.0, 0.0]]))


def test_bad_simulation_arguments_raise():
    with pytest.raises(ValueError, match="seed"):
        vpf.Simulation("narrow_passage", -3)
    with pytest.raises(vpf.ScenarioError):
        vpf.Simulation("narrow_passage", 0, set={"nope": 1})
    sim = vpf.Simulation("narrow_passage", 0)
    with pytest.raises(IndexError):
        sim.params(3)
