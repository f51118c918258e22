"""What a worker process does with one run: load, simulate, summarise; a failure becomes an
error row instead of an exception, so one bad run never stops a batch."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import pandas as pd

from occsim.batch.code_version import run_code_digest
from occsim.batch.grid import RunSpec, load_scenario_values

# libsumo holds one simulation per process: a Dask worker with several threads must still run
# its episodes one after another.
_SUMO_LOCK = threading.Lock()

STATUS_OK = "ok"
STATUS_ERROR = "error"


@dataclass(frozen=True, eq=False)
class RunOutcome:
    """Attributes:
        row: the run's parameters, status, error message and summary fields (one table row).
        trace: the per-tick trace when the run keeps it and succeeded, else None.
        scene: other vehicles' per-tick poses when the run keeps them and succeeded, else None.
    """

    row: dict
    trace: pd.DataFrame | None
    scene: pd.DataFrame | None = None


def parameter_row(spec: RunSpec) -> dict:
    """The columns that identify a run (before any summary field)."""
    row = {"run_id": spec.run_id, "status": "", "error": "", "scenario": spec.scenario,
           "planner": spec.planner, "seed": spec.seed, "overrides": spec.overrides_text(),
           "scenario_name": spec.scenario_name, "variant": spec.variant, "scenario_digest": spec.digest,
           "code_digest": run_code_digest(spec.planner)}
    for key, value in spec.overrides:
        row[f"param.{key}"] = value
    return row


def one_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".rstrip(": ")


def execute(spec: RunSpec) -> RunOutcome:
    """Run one episode in this process and return its row (never raises for a failing run)."""
    from occsim.episode.loop import run_episode

    row = parameter_row(spec)
    t0 = time.perf_counter()
    try:
        with _SUMO_LOCK:
            scenario = load_scenario_values(spec.scenario_path, spec.overrides)
            result = run_episode(scenario, spec.planner, seed=spec.seed, record_scene=spec.keep_scene)
    except Exception as exc:  # the batch goes on; the message is kept in the table
        row.update(status=STATUS_ERROR, error=one_line(exc), wall_s=time.perf_counter() - t0)
        return RunOutcome(row, None)
    # the identifying columns come from the run itself (the experiment's name for the scenario)
    summary = {k: v for k, v in result.summary.items() if k not in ("scenario", "variant", "planner", "seed")}
    row.update(summary)
    row["status"] = STATUS_OK
    return RunOutcome(row, result.trace if spec.keep_trace else None, result.scene if spec.keep_scene else None)


def warm_up(spec: RunSpec | None = None) -> int:
    """Import what a run needs and run ``spec`` (default: 0.5 s of the summit), so that later
    timings exclude process start-up, compiled-kernel loading and network parsing.
    Returns the pid."""
    import os

    import occsim.episode.loop  # noqa: F401
    from occsim.planning.base import PlannerKind
    from occsim.scenarios.sumo_home import sumo_home

    sumo_home()
    import libsumo  # noqa: F401

    execute(spec or RunSpec("summit", PlannerKind.NAIVE, 0, (("duration_s", 0.5),), "summit"))
    return os.getpid()
