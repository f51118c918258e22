"""The batch runner with real SUMO: process pool and Dask agree, errors become rows, and a
killed batch resumes with every run exactly once."""

import json
import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from occsim.batch.runner import JOURNAL, RUNS_TABLE, run_batch, trace_path
from occsim.batch.dask_runner import DaskRunner
from occsim.batch.grid import load_experiment
from occsim.batch.journal import read_journal
from occsim.batch.pool_runner import ProcessRunner
from occsim.batch.runs_table import comparable


def _check_small_table(table, experiment):
    assert list(table["run_id"]) == [r.run_id for r in experiment.runs]  # grid order, each run once
    ok = table[table["status"] == "ok"]
    assert len(ok) == 4 and set(ok["scenario"]) == {"summit_traffic"}
    assert ok["ticks"].tolist() == [31] * 4 and ok["sim_time_s"].tolist() == [3.0] * 4
    assert sorted(ok["param.traffic.density_scale"]) == [0.5, 0.5, 2.0, 2.0]
    err = table[table["status"] == "error"].iloc[0]
    assert err["scenario"] == "doomed.toml" and "scenario file not found" in err["error"]
    assert err["planner"] == "naive" and err["seed"] == 0


def test_two_workers_and_a_dask_local_cluster_give_the_same_table(small_grid, tmp_path):
    exp_path, doomed = small_grid
    experiment = load_experiment(exp_path)
    doomed.unlink()  # valid when the grid was validated, gone when its run starts
    pool = run_batch(experiment, tmp_path / "pool", ProcessRunner(2), progress=False)
    dask = run_batch(experiment, tmp_path / "dask", DaskRunner("local"), progress=False)
    for result in (pool, dask):
        assert (result.executed, result.skipped, result.errors) == (5, 0, 1)
        _check_small_table(result.table, experiment)
        on_disk = pd.read_parquet(result.out_dir / RUNS_TABLE)
        pd.testing.assert_frame_equal(comparable(on_disk), comparable(result.table))
    pd.testing.assert_frame_equal(comparable(pool.table), comparable(dask.table))
    # kept traces: the seed-0 runs that succeeded, and they match their summary rows
    kept = [r for r in experiment.runs if r.keep_trace]
    for run in kept:
        row = pool.table.set_index("run_id").loc[run.run_id]
        path = trace_path(pool.out_dir, run.run_id)
        assert path.exists() == (row["status"] == "ok")
        if path.exists():
            trace = pd.read_parquet(path)
            assert len(trace) == row["ticks"]
            assert trace["s"].iloc[-1] - trace["s"].iloc[0] == pytest.approx(row["progress_m"])
            pd.testing.assert_frame_equal(trace.drop(columns="plan_ms"),
                                          pd.read_parquet(trace_path(dask.out_dir, run.run_id)).drop(columns="plan_ms"))
    # a second invocation finds everything done; --retry-errors re-runs only the error row
    again = run_batch(experiment, tmp_path / "pool", ProcessRunner(2), progress=False)
    assert (again.executed, again.skipped) == (0, 5)
    retried = run_batch(experiment, tmp_path / "pool", ProcessRunner(1), retry_errors=True, progress=False)
    assert (retried.executed, retried.skipped, retried.errors) == (1, 4, 1)
    assert len(retried.table) == 5 and retried.table["run_id"].is_unique


KILL_GRID = """
name = "killme"
planners = ["naive"]
seeds = 8
scenarios = ["summit_traffic"]
[set]
duration_s = 2.0
"""


def _journal_lines(path):
    return path.read_text().count("\n") if path.exists() else 0


def test_a_batch_killed_mid_way_resumes_with_every_run_exactly_once(experiment_file, tmp_path):
    exp = experiment_file(KILL_GRID)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "occsim.cli", "batch", str(exp), "--workers", "1", "--out", str(out),
           "--no-progress"]
    runner = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    journal = out / JOURNAL
    deadline = time.monotonic() + 60
    while _journal_lines(journal) < 2 and runner.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    os.kill(runner.pid, signal.SIGKILL)  # the runner process only, as a crash would
    # the pipes close only when the orphaned worker, which inherited them, has exited too
    runner.communicate(timeout=30)
    assert runner.returncode == -signal.SIGKILL
    done_before = read_journal(journal)
    assert 2 <= len(done_before) < 8, "the kill must land mid-way"
    # the table on disk is always a complete parquet file (atomic rewrites), maybe a little stale
    if (out / RUNS_TABLE).exists():
        assert len(pd.read_parquet(out / RUNS_TABLE)) <= len(done_before)
    finished = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert finished.returncode == 0, finished.stderr
    assert f"({8 - len(done_before)} run now, {len(done_before)} already done)" in finished.stdout
    table = pd.read_parquet(out / RUNS_TABLE)
    experiment = load_experiment(exp)
    assert len(table) == 8 and table["run_id"].is_unique
    assert sorted(table["run_id"]) == sorted(r.run_id for r in experiment.runs)
    assert (table["status"] == "ok").all() and sorted(table["seed"]) == list(range(8))
    # runs finished before the kill were not executed again: their rows are the journalled ones
    lines = [json.loads(line) for line in journal.read_text().splitlines() if line.strip()]
    assert len(lines) == 8 and len({row["run_id"] for row in lines}) == 8
    for run_id, row in done_before.items():
        assert table.set_index("run_id").loc[run_id, "wall_s"] == pytest.approx(row["wall_s"])


def test_a_second_batch_on_a_folder_in_use_is_refused_before_running(small_grid, tmp_path):
    from occsim.errors import OccsimInputError
    from occsim.batch.runner import exclusive

    experiment = load_experiment(small_grid[0])
    out = tmp_path / "busy"
    out.mkdir()
    with exclusive(out):
        with pytest.raises(OccsimInputError) as info:
            run_batch(experiment, out, ProcessRunner(1), progress=False)
    assert f"in use by another batch (pid {os.getpid()})" in str(info.value)
    assert not (out / JOURNAL).exists()


def test_the_fail_fast_probe_lets_a_real_scheduler_through():
    """The probe that makes a dead --dask address fail in seconds (tests/cli) must not refuse a
    live one: a TCP scheduler greets first, which the probe waits for."""
    import logging
    import time

    from distributed import LocalCluster

    from occsim.batch.dask_runner import probe_scheduler

    with LocalCluster(n_workers=0, processes=False, protocol="tcp", host="127.0.0.1", dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        t0 = time.monotonic()
        probe_scheduler(address)
        with DaskRunner(address) as runner:
            assert runner.workers == 0
        assert time.monotonic() - t0 < 3.0
