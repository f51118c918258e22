"""Batch throughput with one and two worker processes (docs/DESIGN.md §6.3: 2 workers >= 1.7x of 1).

Steady-state numbers: the workers are started and warmed up (imports, compiled kernels,
network cache) before the clock starts, because that one-off cost is not what a long batch
pays per run.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from occsim.batch.runner import run_batch
from occsim.batch.grid import RunSpec, parse_experiment
from occsim.batch.pool_runner import ProcessRunner
from occsim.planning.base import PlannerKind

SCENARIO = "junction_pass_traffic"


def bench_grid(runs: int, duration_s: float) -> dict:
    """A raw experiment table: ``runs`` seeds of the junction with traffic, naive planner."""
    return {"name": "bench_batch", "planners": ["naive"], "seeds": runs, "scenarios": [SCENARIO],
            "set": {"duration_s": duration_s}}


def runs_per_second(workers: int, runs: int, duration_s: float) -> float:
    """Runs per second of wall time for a fresh grid on ``workers`` warmed-up processes."""
    with tempfile.TemporaryDirectory(prefix="occsim_bench_batch_") as tmp:
        experiment = parse_experiment(bench_grid(runs, duration_s), Path(tmp) / "bench_batch.toml")
        with ProcessRunner(workers) as runner:
            # the same network and planner as the grid, a seed outside it
            runner.warm_up(RunSpec(SCENARIO, PlannerKind.NAIVE, 10_000, (("duration_s", 1.0),), SCENARIO))
            t0 = time.perf_counter()
            result = run_batch(experiment, Path(tmp) / "out", runner, progress=False, table_interval_s=1.0)
            elapsed = time.perf_counter() - t0
    if result.errors:
        first = result.table.loc[result.table["status"] == "error", "error"].iloc[0]
        raise RuntimeError(f"benchmark runs failed: {first}")
    return result.executed / elapsed


def bench_batch(quick: bool = False) -> dict:
    """{"batch_runs_per_s_1_worker", "batch_runs_per_s_2_workers", "batch_speedup_2_workers"}."""
    runs, duration_s = (4, 3.0) if quick else (8, 6.0)
    one = runs_per_second(1, runs, duration_s)
    two = runs_per_second(2, runs, duration_s)
    return {"batch_runs_per_s_1_worker": one, "batch_runs_per_s_2_workers": two,
            "batch_speedup_2_workers": two / one}
