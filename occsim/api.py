"""occsim from Python (a notebook, a script): the four calls that ``occsim`` exports.

They are the command line's own code paths without the command line: the same validation
(bad input raises :class:`occsim.errors.OccsimInputError` with a one-line message), the same
episode loop, batch runners, journal and report.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from occsim.batch.grid import Experiment, load_experiment, load_scenario_values, parse_experiment
from occsim.errors import OccsimInputError
from occsim.planning.base import PlannerKind
from occsim.scenarios.model import Scenario
from occsim.sim.session import Backend


def load_scenario(name_or_path: str | Path, **overrides: Any) -> Scenario:
    """A built-in scenario (``"junction_pass"``) or a scenario TOML, fully validated, with
    overrides as keywords: ``duration_s=12.0``; a dotted key is written with double
    underscores (``sensor__range_m=80.0``, ``pursuer__0__spawn_time_s=3.5``) or passed as
    ``**{"sensor.range_m": 80.0}``. Values are Python values (numbers, strings, lists)."""
    items = tuple(sorted((key.replace("__", "."), value) for key, value in overrides.items()))
    return load_scenario_values(str(name_or_path), items)


def _planner_name(planner: Any) -> str:
    """A planner name, or a ``Planner`` subclass as its ``module:ClassName`` reference (a class
    defined in a notebook is ``__main__:ClassName``: it runs in this process, not in batch
    workers, which import it by name)."""
    if isinstance(planner, (str, PlannerKind)):
        return planner.value if isinstance(planner, PlannerKind) else planner
    if isinstance(planner, type):
        if "<locals>" in planner.__qualname__:
            raise OccsimInputError(f"planner class {planner.__qualname__!r} is defined inside a function; "
                                   "define it at module level so that it can be imported by name")
        return f"{planner.__module__}:{planner.__qualname__}"
    raise OccsimInputError(f"a planner is a name or a Planner class, got {planner!r}")


def run_episode(scenario: Scenario | str | Path, planner: Any = "hybrid", seed: int = 0, *,
                backend: Backend | str = Backend.LIBSUMO) -> tuple[dict, pd.DataFrame]:
    """One episode: ``(summary, trace)``, the ``summary.json`` object and the per-tick trace
    (docs/DESIGN.md §6.1). ``scenario`` is a ``Scenario`` or a name or path; ``planner`` a
    built-in kind, an entry point, ``package.module:ClassName`` or a ``Planner`` subclass;
    ``backend`` ``"libsumo"`` (default) or ``"traci"`` (the same trace)."""
    from occsim.episode.loop import run_episode as episode
    from occsim.planning.registry import parse_planner

    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    try:
        backend = Backend(backend)
    except ValueError:
        raise OccsimInputError(f"unknown backend {backend!r} (choose from libsumo, traci, gui)") from None
    result = episode(scenario, parse_planner(_planner_name(planner)), seed=int(seed), backend=backend)
    return result.summary, result.trace


def run_batch(experiment: Experiment | dict | str | Path, workers: int | None = None, dask: str | None = None, *,
              out: str | Path | None = None, progress: bool = False, fresh: bool = False) -> pd.DataFrame:
    """Run an experiment grid and return its runs table (one row per run, docs/DESIGN.md
    §6.2). ``experiment`` is an experiment TOML, its contents as a dict, or a loaded
    ``Experiment``; ``workers`` local processes (default 2) or ``dask`` a scheduler address or
    ``"local"``. Results go to ``out`` (default ``results/<name>``), so a rerun resumes."""
    from occsim.batch.runner import make_runner, run_batch as batch

    if isinstance(experiment, dict):
        experiment = parse_experiment(experiment, Path.cwd() / f"{experiment.get('name', 'experiment')}.toml")
    elif not isinstance(experiment, Experiment):
        experiment = load_experiment(experiment)
    if workers is not None and dask is not None:
        raise OccsimInputError("give workers or dask, not both")
    if workers is not None and workers < 1:
        raise OccsimInputError(f"workers must be >= 1, got {workers}")
    folder = Path(out) if out is not None else Path("results") / experiment.name
    return batch(experiment, folder, make_runner(workers, dask), fresh=fresh, progress=progress).table


def report(runs: pd.DataFrame, out: str | Path | None = None) -> pd.DataFrame:
    """The grouped summary of a runs table (per scenario x planner and sweep point: progress,
    time to goal, collisions with a 95% Wilson interval, planning times), as ``occsim report``
    computes it; with ``out``, also written there as ``summary.md`` and ``summary.csv``."""
    from occsim.reporting.report import summarise_runs, write_report

    if not isinstance(runs, pd.DataFrame) or not len(runs):
        raise OccsimInputError("report needs a non-empty runs table (from run_batch)")
    if out is not None:
        Path(out).mkdir(parents=True, exist_ok=True)
        return write_report(runs, Path(out))[0]
    return summarise_runs(runs)
