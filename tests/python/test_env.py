# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""vpf.env.ParallelEnv: PettingZoo's ParallelEnv methods by name, without the dependency."""

import numpy as np
import pytest

import vpf
from vpf.env import ParallelEnv


def test_parallel_env_round_trip():
    env = ParallelEnv("narrow_passage", seed=0)
    obs, infos = env.reset()
    assert env.agents == env.possible_agents == ["L", "F1", "F2"]
    assert all(isinstance(o, np.ndarray) for o in obs.values())
    assert env.observation_space("L")["shape"] == (len(obs["L"]),)
    assert env.action_space("F1")["high"][0] == vpf.Params.follower().v_max
    steps = 0
    while env.agents:
        actions = {a: None for a in env.agents}  # vpf's own controller for all
        obs, rew, term, trunc, infos = env.step(actions)
        assert set(obs) == set(rew) == set(term) == set(trunc) == set(infos)
        steps += 1
    assert steps > 10
    # the same run as the batch API
    batch = vpf.run("narrow_passage", seeds=[0], trajectories=False)
    assert env.sim.outcomes == list(batch.robots["outcome"])


def test_parallel_env_rejects_bad_actions():
    env = ParallelEnv("narrow_passage", seed=0)
    with pytest.raises(RuntimeError, match="reset"):
        env.step({})
    env.reset(seed=1)
    with pytest.raises(ValueError, match="unknown agent"):
        env.step({"X": (0.1, 0.0)})
    with pytest.raises(ValueError, match="not finite"):
        env.step({"L": (np.nan, 0.0)})
    with pytest.raises(TypeError):
        env.step([(0.1, 0.0)])
    env.step({"L": (0.2, 0.0)})


def test_max_cycles_truncates():
    env = ParallelEnv("narrow_passage", seed=0, max_cycles=3)
    env.reset()
    for _ in range(3):
        _, _, term, trunc, _ = env.step({})
    assert all(trunc.values()) and not any(term.values())
    assert env.agents == []
