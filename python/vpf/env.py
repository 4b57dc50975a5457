# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""A multi-agent environment over vpf.Simulation with PettingZoo's ``ParallelEnv`` interface.

PettingZoo is not a Debian package, so this class does not depend on it: it has the same
methods and attributes by name (``possible_agents``, ``agents``, ``reset``, ``step``,
``observation_space``, ``action_space``, ``render``, ``close``, ``metadata``), and works with code
written against ``pettingzoo.ParallelEnv``; the spaces are plain descriptions (dicts with
``shape``, ``low``, ``high``) rather than gymnasium spaces.

- agents: the robots' names, scenario order; an agent leaves ``agents`` when it is done.
- observation: the agent's scan ranges (numpy float64, REP-117: inf no return); the whole
  vpf.Observation (pose, angles, labels, goal, leader) is ``infos[agent]["observation"]``.
- action: ``(v, omega)``; an agent missing from the actions dict (or given None) drives with
  vpf's own controller this tick.
- reward: the decrease of the distance to the goal this tick [m] (goal seekers; 0 for others),
  +1 on success, -1 on a collision, stuck or circulation failure.
- termination: the agent's outcome is decided; truncation: the run reached t_max (outcome
  timeout) or ``max_cycles``.
"""

from __future__ import annotations

import math
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np

__all__ = ["ParallelEnv"]


class ParallelEnv:
    """vpf's scenarios as a parallel multi-agent environment (see the module's docstring)."""

    metadata = {"name": "vpf_parallel_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, scenario, seed: int = 0, set: Optional[Mapping[str, Any]] = None,
                 controller: Optional[str] = None, max_cycles: Optional[int] = None):
        from . import Simulation, _scenario

        self._Simulation = Simulation
        self.scenario = _scenario(scenario, set, controller)
        self.possible_agents = [r["name"] for r in self.scenario.robots]
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._params = [r["params"] for r in self.scenario.robots]
        self._goals = [r["goal"] for r in self.scenario.robots]
        self._seed = seed
        self.max_cycles = max_cycles
        self.agents: list = []
        self.sim = None
        self.render_mode = None

    def observation_space(self, agent: str) -> Dict[str, Any]:
        """The scan of `agent`: ``{"shape": (rays,), "low": 0, "high": inf}`` (after reset())."""
        i = self._index[agent]
        rays = len(self._last[i].ranges) if self.sim is not None else None
        return {"shape": (rays,), "low": 0.0, "high": math.inf, "dtype": np.float64}

    def action_space(self, agent: str) -> Dict[str, Any]:
        """``(v, omega)`` within the robot's limits."""
        p = self._params[self._index[agent]]
        return {"shape": (2,), "low": np.array([p.v_min, -p.omega_max]),
                "high": np.array([p.v_max, p.omega_max]), "dtype": np.float64}

    def _distance(self, i: int, o) -> float:
        g = self._goals[i]
        if g is None or o.done:
            return 0.0
        return math.hypot(g[0] - o.pose[0], g[1] - o.pose[1])

    def reset(self, seed: Optional[int] = None, options: Optional[dict] = None
              ) -> Tuple[Dict[str, np.ndarray], Dict[str, dict]]:
        """Starts the seed `seed` (default: the constructor's, then the same again)."""
        if seed is not None:
            self._seed = seed
        self.sim = self._Simulation(self.scenario, self._seed, record_trajectory=False)
        self._cycles = 0
        self._last = self.sim.observe()
        self._dist = [self._distance(i, o) for i, o in enumerate(self._last)]
        self.agents = [a for a, o in zip(self.possible_agents, self._last) if not o.done]
        obs = {a: self._last[self._index[a]].ranges for a in self.agents}
        infos = {a: {"observation": self._last[self._index[a]]} for a in self.agents}
        return obs, infos

    def step(self, actions: Mapping[str, Any]):
        """One tick: returns (observations, rewards, terminations, truncations, infos) for the
        agents that were live before it."""
        if self.sim is None:
            raise RuntimeError("ParallelEnv.step before reset()")
        if not isinstance(actions, Mapping):
            raise TypeError(f"actions: expected a dict agent -> (v, omega), got {type(actions).__name__}")
        commands: list = [None] * len(self.possible_agents)
        for a, act in actions.items():
            if a not in self._index:
                raise ValueError(f"actions: unknown agent {a!r} (agents: {self.possible_agents})")
            commands[self._index[a]] = None if act is None else tuple(np.asarray(act, float).ravel())
        live = list(self.agents)
        self.sim.step(commands)
        self._cycles += 1
        outcomes = self.sim.outcomes
        new = self.sim.observe()
        if new:
            self._last = new
        truncated_run = self.sim.done and not new
        cap = self.max_cycles is not None and self._cycles >= self.max_cycles
        obs, rew, term, trunc, infos = {}, {}, {}, {}, {}
        for a in live:
            i = self._index[a]
            o = self._last[i]
            d = self._distance(i, o)
            r = self._dist[i] - d if self._goals[i] is not None and not o.done else 0.0
            self._dist[i] = d
            out = outcomes[i]
            if out == "success":
                r += 1.0
            elif out in ("collision", "stuck", "circulation_failed"):
                r -= 1.0
            obs[a] = o.ranges
            rew[a] = float(r)
            term[a] = out not in ("running", "timeout")
            trunc[a] = (not term[a]) and (out == "timeout" or truncated_run or cap)
            infos[a] = {"observation": o, "outcome": out}
        self.agents = [a for a in live if not (term[a] or trunc[a])]
        return obs, rew, term, trunc, infos

    def render(self):
        """No rendering (vpfsim render draws a run directory)."""
        return None

    def close(self):
        self.sim = None
        self.agents = []
