# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""vpf: velocity-potential-field control of mobile robots, from Python (issue #25).

Batch API (the same numbers as ``vpfsim`` for the same seed)::

    sc = vpf.load_scenario("narrow_passage", set={"controller.k_t": 0.3})
    res = vpf.run(sc, seeds=range(100), jobs=2, controller="vpf")
    res.summary, res.robots          # pandas DataFrames, the columns of summary.csv / robots.csv
    res.trajectory(0)                # one seed's trajectory as a DataFrame
    vpf.read_run("runs/np")          # the same object for a vpfsim run directory

Step API (your controller in the loop)::

    sim = vpf.Simulation(sc, seed=0)
    while not sim.done:
        obs = sim.observe()          # one Observation per robot, scenario order
        sim.step([None if o.done else my_policy(o) for o in obs])   # (v, omega) or None
    sim.outcomes

The core controllers on recorded scans: ``vpf.GoalController``, ``vpf.FollowerController``
with ``vpf.Params``. A multi-agent environment with PettingZoo's ParallelEnv methods:
``vpf.env.ParallelEnv``.
"""

from __future__ import annotations

import io
import math
import os
import pathlib
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from . import _vpf
from ._vpf import (
    MAX_RAYS,
    FollowerController,
    GoalController,
    Method,
    Observation,
    ObstacleMode,
    OmegaMode,
    Params,
    Scenario,
    ScenarioError,
    SpeedMode,
    VortexSign,
    controller_names,
    list_scenarios,
)

__all__ = [
    "FollowerController", "GoalController", "MAX_RAYS", "Method", "Observation", "ObstacleMode",
    "OmegaMode", "Params", "RunResult", "Scenario", "ScenarioError", "Simulation", "SpeedMode",
    "VortexSign", "controller_names", "list_scenarios", "load_scenario", "read_run", "run",
    "SUMMARY_COLUMNS", "ROBOTS_COLUMNS", "TRAJECTORY_COLUMNS",
]

SUMMARY_COLUMNS: List[str] = _vpf.SUMMARY_CSV_HEADER.split(",")
ROBOTS_COLUMNS: List[str] = _vpf.ROBOTS_CSV_HEADER.split(",")
TRAJECTORY_COLUMNS: List[str] = _vpf.TRAJECTORY_CSV_HEADER.split(",")

# an installed package carries the built-in scenarios beside it (see python/CMakeLists.txt)
_PACKAGED_SCENARIOS = pathlib.Path(__file__).with_name("scenarios")
if _PACKAGED_SCENARIOS.is_dir():
    _path = os.environ.get("VPF_SCENARIO_PATH", "")
    os.environ["VPF_SCENARIO_PATH"] = (_path + ":" if _path else "") + str(_PACKAGED_SCENARIOS)

_STRING_COLUMNS = {"name", "role", "outcome", "crash_reason", "mode", "status"}


def _toml_value(key: str, value: Any) -> str:
    """A Python value as the TOML value text an override takes (vpfsim --set KEY=VALUE)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        out = '"'
        for c in value:
            if c in '"\\':
                out += "\\" + c
            elif ord(c) < 0x20 or ord(c) == 0x7F:
                out += "\\u%04x" % ord(c)
            else:
                out += c
        return out + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(key, v) for v in value) + "]"
    raise TypeError(f"set: {key!r}: a {type(value).__name__} is not a TOML value "
                    "(use bool, int, float, str or a list of them)")


def _overrides(set: Optional[Mapping[str, Any]]) -> List[Tuple[str, str]]:
    if set is None:
        return []
    if not isinstance(set, Mapping):
        raise TypeError(f"set: expected a dict of key -> value, got {type(set).__name__}")
    out = []
    for k, v in set.items():
        if not isinstance(k, str) or not k:
            raise TypeError(f"set: keys are dotted scenario keys such as 'controller.k_t', got {k!r}")
        out.append((k, _toml_value(k, v)))
    return out


def load_scenario(name_or_path: Union[str, os.PathLike], set: Optional[Mapping[str, Any]] = None,
                  controller: str = "") -> Scenario:
    """Loads a built-in scenario by NAME (see ``list_scenarios()``) or a TOML file by PATH.

    ``set`` overrides keys like ``vpfsim --set``: ``{"controller.k_t": 0.3, "t_max": 60}``;
    each value is validated exactly like the file. ``controller`` is ``vpfsim --controller``
    ("" keeps each robot's). Raises ``ScenarioError`` (a ValueError) naming file:line:col and the
    key for a bad file, an unknown key or a bad value.
    """
    return _vpf._load_scenario(os.fspath(name_or_path), _overrides(set), controller)


def _scenario(scenario: Union[Scenario, str, os.PathLike], set: Optional[Mapping[str, Any]],
              controller: Optional[str]) -> Scenario:
    if isinstance(scenario, Scenario):
        if set is None and controller is None:
            return scenario
        extra = _overrides(set)
        return _vpf._load_scenario(scenario.source, list(scenario.overrides) + extra,
                                   scenario.controller if controller is None else controller)
    return load_scenario(scenario, set, controller or "")


def _frame(text: str):
    """A CSV table of vpf (summary, robots, trajectory) as a DataFrame: numbers read back to the
    same doubles (round_trip), empty fields NaN, names kept as written."""
    import pandas as pd

    header = text.split("\n", 1)[0].split(",")
    dtypes = {c: str for c in header if c in _STRING_COLUMNS}
    df = pd.read_csv(io.StringIO(text), dtype=dtypes, keep_default_na=False, na_values=[""],
                     float_precision="round_trip")
    for c in dtypes:
        df[c] = df[c].fillna("")
    return df


def _seed_stem(seed: int) -> str:
    return "seed_%06d" % seed


class RunResult:
    """The tables of a run: ``summary`` and ``robots`` (DataFrames with the columns of
    summary.csv and robots.csv, rows in seed order) and one trajectory DataFrame per seed
    (``trajectory(seed)``, ``trajectories``). ``summary_csv`` / ``robots_csv`` are the files'
    text, byte for byte what vpfsim writes for the same seeds."""

    def __init__(self, summary_csv: str, robots_csv: str, trajectory_text: Dict[int, Any],
                 scenario: Optional[Scenario] = None, directory: Optional[str] = None):
        self.summary_csv = summary_csv
        self.robots_csv = robots_csv
        self._trajectory_text = trajectory_text  # seed -> CSV text, or a path to read
        self._trajectories: Dict[int, Any] = {}
        self.scenario = scenario
        self.directory = directory
        self._summary = None
        self._robots = None

    @property
    def summary(self):
        """summary.csv as a DataFrame (one row per seed)."""
        if self._summary is None:
            self._summary = _frame(self.summary_csv)
        return self._summary

    @property
    def robots(self):
        """robots.csv as a DataFrame (one row per seed and robot)."""
        if self._robots is None:
            self._robots = _frame(self.robots_csv)
        return self._robots

    @property
    def seeds(self) -> List[int]:
        return [int(s) for s in self.summary["seed"]]

    @property
    def trajectory_seeds(self) -> List[int]:
        """Seeds with a trajectory."""
        return sorted(self._trajectory_text)

    def trajectory_csv(self, seed: int) -> str:
        """The text of trajectories/seed_NNNNNN.csv of `seed`."""
        if seed not in self._trajectory_text:
            raise KeyError(f"no trajectory of seed {seed} (run with trajectories=True; "
                           f"seeds with one: {self.trajectory_seeds[:10]}...)")
        t = self._trajectory_text[seed]
        # a path: seed_NNNNNN.csv, or .csv.zst (vpfsim --compress zstd), which the binding's
        # libzstd decompresses (pandas would need the zstandard module, not in Debian 12's set)
        return _vpf._read_text(str(t)) if isinstance(t, pathlib.Path) else t

    def trajectory(self, seed: int):
        """One seed's trajectory as a DataFrame (columns of trajectories/seed_NNNNNN.csv)."""
        if seed not in self._trajectories:
            self._trajectories[seed] = _frame(self.trajectory_csv(seed))
        return self._trajectories[seed]

    @property
    def trajectories(self) -> Dict[int, Any]:
        """Every trajectory, seed -> DataFrame (parsed on first use)."""
        return {s: self.trajectory(s) for s in self.trajectory_seeds}

    def success_rate(self) -> float:
        """Fraction of seeds whose outcome is success."""
        s = self.summary
        return float((s["outcome"] == "success").mean()) if len(s) else float("nan")

    def __repr__(self) -> str:
        where = f" from {self.directory}" if self.directory else ""
        return f"<vpf.RunResult {len(self.summary)} seeds{where}>"


def _seed_list(seeds: Union[None, int, Iterable[int]], scenario: Scenario) -> List[int]:
    if seeds is None:
        first, last = scenario.default_seeds
        return list(range(first, last))
    if isinstance(seeds, (bool, str, bytes)) or not isinstance(seeds, (int, Iterable)):
        raise TypeError(f"seeds: expected an int or an iterable of ints, got {type(seeds).__name__}")
    out = [seeds] if isinstance(seeds, int) else list(seeds)
    for s in out:
        if isinstance(s, bool) or not isinstance(s, int) or s < 0 or s >= 2**64:
            raise ValueError(f"seeds: {s!r} is not a seed (an int in 0..2**64-1)")
    return sorted(dict.fromkeys(out))


def _threads(threads: int) -> int:
    if isinstance(threads, bool) or not isinstance(threads, int) or not 1 <= threads <= 256:
        raise ValueError(f"threads: expected an int in 1..256, got {threads!r}")
    return threads


def run(scenario: Union[Scenario, str, os.PathLike], seeds: Union[None, int, Iterable[int]] = None,
        jobs: Optional[int] = None, controller: Optional[str] = None,
        set: Optional[Mapping[str, Any]] = None, trajectories: bool = True,
        threads: int = 1) -> RunResult:
    """Runs seeds of a scenario, like ``vpfsim --scenario ... --seeds ... --jobs ...``.

    ``scenario`` is a Scenario or a name/path (then ``set`` and ``controller`` are applied as by
    load_scenario; with a Scenario they are added to its own). ``seeds`` defaults to the
    scenario's own range; duplicates are dropped and the rows are in seed order, as in
    summary.csv. ``jobs`` threads run seeds in parallel (default: the usable cores); the numbers
    depend only on the seed. ``trajectories=False`` keeps only the tables. ``threads`` run the
    sensing, control and radio of each seed (``vpfsim --threads``; the numbers do not change).
    """
    sc = _scenario(scenario, set, controller)
    seed_list = _seed_list(seeds, sc)
    if jobs is None:
        jobs = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs: expected an int >= 1, got {jobs!r}")
    rows = _vpf._run_seeds(sc, seed_list, jobs, bool(trajectories), _threads(threads))
    return _result_of(rows, sc)


def _result_of(rows, scenario: Scenario, directory: Optional[str] = None) -> RunResult:
    summary = _vpf.SUMMARY_CSV_HEADER + "\n" + "".join(r.summary + "\n" for r in rows)
    robots = _vpf.ROBOTS_CSV_HEADER + "\n" + "".join(r.robots for r in rows)
    traj = {int(r.seed): r.trajectory for r in rows if r.trajectory is not None}
    return RunResult(summary, robots, traj, scenario, directory)


def read_run(directory: Union[str, os.PathLike]) -> RunResult:
    """Reads a vpfsim run directory (summary.csv, robots.csv, trajectories/ of .csv or, from
    ``--compress zstd``, .csv.zst files) into a RunResult, the same object vpf.run returns. A run
    written before later columns were appended reads with the columns it has. Raises FileNotFoundError without summary.csv or robots.csv and ValueError
    when a table's header is not vpf's."""
    d = pathlib.Path(directory)
    texts = {}
    for name, header in (("summary.csv", _vpf.SUMMARY_CSV_HEADER),
                         ("robots.csv", _vpf.ROBOTS_CSV_HEADER)):
        p = d / name
        if not p.is_file():
            raise FileNotFoundError(f"{p}: not a vpfsim run directory (no {name})")
        text = p.read_text()
        first = text.split("\n", 1)[0].rstrip("\r").split(",")
        # columns are only ever appended: an older run's header is a prefix of today's
        if first != header.split(",")[:len(first)] or len(first) < 5:
            raise ValueError(f"{p}:1: not the header vpf writes: {','.join(first)[:80]!r}")
        texts[name] = text
    traj: Dict[int, Any] = {}
    tdir = d / "trajectories"
    if tdir.is_dir():
        for pattern in ("seed_*.csv", "seed_*.csv.zst"):
            for f in tdir.glob(pattern):
                stem = f.name.split(".", 1)[0][len("seed_"):]
                if stem.isdigit():
                    traj[int(stem)] = f
    return RunResult(texts["summary.csv"], texts["robots.csv"], traj, None, str(d))


class Simulation:
    """One seed of a scenario stepped tick by tick, with your controller in the loop.

    ``observe()`` returns one Observation per robot in scenario order (what its controller gets
    this tick); ``step(commands)`` takes one ``(v, omega)`` per robot, or ``None`` for a robot
    left on vpf's own controller (``step()`` / ``step(None)``: every robot on its own). External
    commands are clamped to the robot's v_min..v_max and +/-omega_max; a goal seeker driven from
    outside is delivered within eps_goal of its goal by its localised pose. World, sensors,
    noise, clearance and outcome rules are those of vpfsim: with every command None the run is
    the same as ``vpf.run`` of the seed.
    """

    def __init__(self, scenario: Union[Scenario, str, os.PathLike], seed: int = 0,
                 record_trajectory: bool = True, set: Optional[Mapping[str, Any]] = None,
                 controller: Optional[str] = None, threads: int = 1):
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ValueError(f"seed: expected an int >= 0, got {seed!r}")
        self.scenario = _scenario(scenario, set, controller)
        self._sim = _vpf._Simulation(self.scenario, seed, bool(record_trajectory),
                                     _threads(threads))
        self.names: List[str] = [r["name"] for r in self.scenario.robots]

    def observe(self) -> List[Observation]:
        """This tick's observations (sensing happens once per tick; empty once done)."""
        return self._sim.observe()

    def step(self, commands: Optional[Sequence[Optional[Sequence[float]]]] = None) -> bool:
        """Advances one control tick; False once the run has ended. One entry per robot in
        scenario order: (v, omega) [m/s, rad/s], or None for vpf's own controller; the commands
        of robots already done are ignored. Raises ValueError for a wrong number of commands or a
        command that is not two finite numbers, TypeError for other types."""
        return self._sim.step(commands)

    @property
    def done(self) -> bool:
        """True once the run has ended (every robot done, paper stop, or t_max)."""
        return self._sim.done

    @property
    def time(self) -> float:
        """Simulated time of the current tick [s]."""
        return self._sim.time

    @property
    def seed(self) -> int:
        return self._sim.seed

    @property
    def outcomes(self) -> List[str]:
        """Each robot's outcome so far in scenario order ("running" until it is done)."""
        return self._sim.outcomes

    def params(self, robot: int) -> Params:
        """The controller parameters robot `robot` runs with."""
        return self._sim.params(robot)

    def result(self) -> RunResult:
        """The run so far as a one-seed RunResult (robots not done count as timeout)."""
        return _result_of([self._sim._rows()], self.scenario)

    def run(self) -> bool:
        """Steps with every robot on its own controller to the end."""
        while self._sim.step(None):
            pass
        return True


from . import env  # noqa: E402  (the environment uses Simulation)
