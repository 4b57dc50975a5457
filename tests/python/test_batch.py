# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""Batch API: vpf.load_scenario, vpf.run, vpf.read_run; the same bytes as vpfsim."""

import subprocess

import pandas as pd
import pandas.testing as pdt
import pytest

import vpf


def cli_run(vpfsim, out, scenario, seeds, *extra):
    subprocess.run([vpfsim, "--scenario", scenario, "--seeds", seeds, "--out", str(out), "--quiet",
                    "--no-pictures", "--jobs", "2", *extra], check=True)
    return out


def test_load_scenario_and_its_robots():
    sc = vpf.load_scenario("narrow_passage")
    assert sc.name == "narrow_passage"
    assert [r["role"] for r in sc.robots] == ["leader", "follower", "follower"]
    assert sc.default_seeds[1] > sc.default_seeds[0]
    assert "narrow_passage" in dict(vpf.list_scenarios())
    assert "vpf" in vpf.controller_names()


def test_overrides_are_validated_like_the_file():
    sc = vpf.load_scenario("narrow_passage", set={"controller.k_t": 0.3, "termination.t_max": 20})
    assert "k_t = 0.3" in sc.canonical_text
    with pytest.raises(vpf.ScenarioError, match="no_such_key"):
        vpf.load_scenario("narrow_passage", set={"controller.no_such_key": 1})
    with pytest.raises(ValueError, match="k_t"):  # ScenarioError is a ValueError
        vpf.load_scenario("narrow_passage", set={"controller.k_t": "fast"})
    with pytest.raises(vpf.ScenarioError):
        vpf.load_scenario("no_such_scenario")
    with pytest.raises(TypeError, match="not a TOML value"):
        vpf.load_scenario("narrow_passage", set={"controller.k_t": object()})
    with pytest.raises(TypeError):
        vpf.load_scenario("narrow_passage", set=["controller.k_t", 1])


def test_run_has_the_columns_of_the_csv_files():
    res = vpf.run("narrow_passage", seeds=range(3), jobs=2)
    assert list(res.summary.columns) == vpf.SUMMARY_COLUMNS
    assert list(res.robots.columns) == vpf.ROBOTS_COLUMNS
    assert list(res.summary["seed"]) == [0, 1, 2]
    assert len(res.robots) == 9
    t = res.trajectory(1)
    assert list(t.columns) == vpf.TRAJECTORY_COLUMNS
    assert set(t["seed"]) == {1}
    assert res.trajectory_seeds == [0, 1, 2]
    with pytest.raises(KeyError):
        res.trajectory(7)


def test_same_seed_same_bytes_as_vpfsim(vpfsim, tmp_path):
    out = cli_run(vpfsim, tmp_path / "np", "narrow_passage", "0:4")
    res = vpf.run("narrow_passage", seeds=range(4), jobs=2)
    assert res.summary_csv == (out / "summary.csv").read_text()
    assert res.robots_csv == (out / "robots.csv").read_text()
    for seed in range(4):
        assert res.trajectory_csv(seed) == (out / "trajectories" / ("seed_%06d.csv" % seed)).read_text()


def test_controller_and_set_as_the_cli(vpfsim, tmp_path):
    out = cli_run(vpfsim, tmp_path / "c", "clutter", "2:5", "--controller", "apf",
                  "--set", "termination.t_max=40")
    res = vpf.run("clutter", seeds=[2, 3, 4], controller="apf", set={"termination.t_max": 40},
                  trajectories=False)
    assert res.summary_csv == (out / "summary.csv").read_text()
    assert res.robots_csv == (out / "robots.csv").read_text()
    assert res.trajectory_seeds == []


def test_read_run_is_the_same_object(vpfsim, tmp_path):
    out = cli_run(vpfsim, tmp_path / "u", "u_trap", "0:3")
    read = vpf.read_run(out)
    res = vpf.run("u_trap", seeds=range(3))
    pdt.assert_frame_equal(read.summary, res.summary, check_exact=True)
    pdt.assert_frame_equal(read.robots, res.robots, check_exact=True)
    pdt.assert_frame_equal(read.trajectory(2), res.trajectory(2), check_exact=True)
    assert read.seeds == [0, 1, 2]
    assert read.trajectory_seeds == [0, 1, 2]
    # numbers are the very doubles of the text (round trip), not a near value
    first = (out / "robots.csv").read_text().splitlines()[1].split(",")
    assert repr(float(read.robots["path_length_m"][0])) == repr(float(first[6]))


def test_read_run_reads_zstd_trajectories(vpfsim, tmp_path):
    # vpfsim --compress zstd (issue #21): the same frames as the plain run's CSV files
    plain = cli_run(vpfsim, tmp_path / "plain", "u_trap", "0:2")
    packed = cli_run(vpfsim, tmp_path / "zst", "u_trap", "0:2", "--compress", "zstd")
    assert not list((packed / "trajectories").glob("*.csv"))
    a, b = vpf.read_run(plain), vpf.read_run(packed)
    assert b.trajectory_seeds == [0, 1]
    assert b.trajectory_csv(1) == a.trajectory_csv(1)
    pdt.assert_frame_equal(b.trajectory(1), a.trajectory(1), check_exact=True)


def test_read_run_refuses_what_is_not_a_run(tmp_path):
    with pytest.raises(FileNotFoundError, match="summary.csv"):
        vpf.read_run(tmp_path)
    (tmp_path / "summary.csv").write_text("a,b\n1,2\n")
    (tmp_path / "robots.csv").write_text(vpf._vpf.ROBOTS_CSV_HEADER + "\n")
    with pytest.raises(ValueError, match="header"):
        vpf.read_run(tmp_path)


def test_read_run_of_an_older_run_has_its_columns(vpfsim, tmp_path):
    # before robots_delivered_fraction (issue #26) summary.csv ended at robots_circulation_failed
    out = cli_run(vpfsim, tmp_path / "old", "u_trap", "0:2")
    lines = (out / "summary.csv").read_text().splitlines()
    (out / "summary.csv").write_text("".join(",".join(l.split(",")[:-1]) + "\n" for l in lines))
    read = vpf.read_run(out)
    assert list(read.summary.columns) == vpf.SUMMARY_COLUMNS[:-1]
    assert list(read.summary["seed"]) == [0, 1]


def test_jobs_do_not_change_the_numbers():
    a = vpf.run("narrow_passage", seeds=[5, 1, 3], jobs=1, trajectories=False)
    b = vpf.run("narrow_passage", seeds=[1, 3, 5, 3], jobs=3, trajectories=False)
    assert a.summary_csv == b.summary_csv
    assert list(a.summary["seed"]) == [1, 3, 5]


def test_threads_inside_a_seed_do_not_change_the_numbers():
    a = vpf.run("narrow_passage", seeds=[2], jobs=1, threads=1)
    b = vpf.run("narrow_passage", seeds=[2], jobs=1, threads=2)
    assert a.summary_csv == b.summary_csv
    assert a.trajectory(2).equals(b.trajectory(2))
    s1 = vpf.Simulation("narrow_passage", seed=2, threads=1)
    s2 = vpf.Simulation("narrow_passage", seed=2, threads=3)
    while s1.step():
        assert s2.step()
    assert not s2.step()
    assert s1.result().summary_csv == s2.result().summary_csv == a.summary_csv


def test_bad_run_arguments_raise():
    with pytest.raises(ValueError, match="threads"):
        vpf.run("narrow_passage", seeds=[0], threads=0)
    with pytest.raises(ValueError, match="threads"):
        vpf.Simulation("narrow_passage", threads=True)
    with pytest.raises(ValueError, match="jobs"):
        vpf.run("narrow_passage", seeds=[0], jobs=0)
    with pytest.raises(ValueError, match="seed"):
        vpf.run("narrow_passage", seeds=[-1])
    with pytest.raises(TypeError, match="seeds"):
        vpf.run("narrow_passage", seeds="0:3")
    with pytest.raises(vpf.ScenarioError, match="controller"):
        vpf.run("narrow_passage", seeds=[0], controller="no_such_controller")


def test_success_vs_parameter_sweep_is_a_dataframe_operation():
    rows = []
    for k_t in (0.1, 0.3):
        res = vpf.run("u_trap", seeds=range(2), set={"controller.k_t": k_t}, trajectories=False)
        rows.append({"k_t": k_t, "success": res.success_rate()})
    df = pd.DataFrame(rows)
    assert df["success"].between(0, 1).all()


def test_ctrl_c_stops_a_run_after_the_seeds_in_flight():
    import os
    import signal
    import threading
    import time

    threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT)).start()
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        vpf.run("narrow_passage", seeds=range(1000), jobs=2, trajectories=False)
    # 1,000 seeds take minutes; it stopped within a few seeds of the signal
    assert time.perf_counter() - start < 20
