"""The batch runner: the missing runs of an experiment's grid, journalled as they finish.

Layout of the output folder::

    DIR/journal.jsonl      one fsync'd JSON line per finished run (the durable record;
                           ``fresh`` moves it to journal.prev.jsonl)
    DIR/runs.parquet       one row per run of the grid, rewritten atomically as rows arrive
    DIR/traces/<id>.parquet  kept traces (``traces = ...`` in the experiment)
    DIR/traces/<id>.scene.parquet  other vehicles' poses of the runs to animate
    DIR/experiment.toml    a copy of the experiment file
    DIR/batch.lock         held (flock) while a batch writes DIR; the kernel drops it on any exit

Restarting the same command after a crash or a kill runs only the runs the journal lacks.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from occsim.errors import OccsimInputError
from occsim.batch.code_version import run_code_digest
from occsim.batch.grid import Experiment, RunSpec
from occsim.batch.journal import Journal, read_journal
from occsim.batch.outputs import atomic_write_bytes, write_trace
from occsim.batch.runs_table import runs_frame, write_runs_table
from occsim.batch.worker import STATUS_ERROR, STATUS_OK

JOURNAL = "journal.jsonl"
LOCK = "batch.lock"
RUNS_TABLE = "runs.parquet"
TRACES = "traces"


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Attributes:
        out_dir: the output folder.
        table: the final runs table (one row per run of the grid, grid order).
        executed: runs executed by this invocation.
        skipped: runs already journalled by an earlier invocation.
        errors: error rows in the final table.
        elapsed_s: wall time of this invocation's runs [s].
    """

    out_dir: Path
    table: pd.DataFrame
    executed: int
    skipped: int
    errors: int
    elapsed_s: float


def trace_path(out_dir: Path, run_id: str) -> Path:
    return Path(out_dir) / TRACES / f"{run_id}.parquet"


def scene_path(out_dir: Path, run_id: str) -> Path:
    return Path(out_dir) / TRACES / f"{run_id}.scene.parquet"


def _remove_stale_temporaries(out_dir: Path) -> None:
    # a kill during an atomic write leaves its temporary file behind; the target is intact
    for pattern in (f".{RUNS_TABLE}.*", f"{TRACES}/.*.parquet*"):
        for tmp in out_dir.glob(pattern):
            tmp.unlink(missing_ok=True)


def missing_runs(experiment: Experiment, done: dict[str, dict], out_dir: Path, retry_errors: bool) -> list[RunSpec]:
    """Runs of the grid with no journalled row, a stale one (the scenario or its SUMO files
    changed since, or the row came from other occsim code), an error row (if retrying), or a
    kept trace or scene gone missing."""
    out = []
    for run in experiment.runs:
        code = run_code_digest(run.planner)
        row = done.get(run.run_id)
        ok = row is not None and row.get("status") == STATUS_OK
        stale = row is not None and (row.get("scenario_digest") != run.digest or row.get("code_digest") != code)
        if row is None or stale or (retry_errors and not ok):
            out.append(run)
        elif ok and ((run.keep_trace and not trace_path(out_dir, run.run_id).exists())
                     or (run.keep_scene and not scene_path(out_dir, run.run_id).exists())):
            out.append(run)
    return out


class _TableWriter:
    """Rewrites runs.parquet at most every ``interval_s`` (and on ``flush``)."""

    def __init__(self, path: Path, experiment: Experiment, rows: dict[str, dict], interval_s: float):
        self.path, self.experiment, self.rows, self.interval_s = path, experiment, rows, interval_s
        self._last = 0.0

    def frame(self) -> pd.DataFrame:
        return runs_frame([self.rows[r.run_id] for r in self.experiment.runs if r.run_id in self.rows])

    def maybe_write(self) -> None:
        if time.monotonic() - self._last >= self.interval_s:
            self.flush()

    def flush(self) -> pd.DataFrame:
        frame = self.frame()
        write_runs_table(self.path, frame)
        self._last = time.monotonic()
        return frame


@contextlib.contextmanager
def exclusive(out_dir: Path):
    """Hold DIR/batch.lock: two batches writing one folder would interleave their journals.
    An flock dies with its process, so a killed batch never leaves the folder locked."""
    with open(out_dir / LOCK, "a+") as fh:
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.seek(0)
            holder = fh.read().strip() or "?"
            raise OccsimInputError(f"{out_dir} is in use by another batch (pid {holder}); "
                                   "wait for it or choose another --out") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"{os.getpid()}\n")
        fh.flush()
        yield


def _progress(total: int, initial: int, name: str, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="run", desc=name, disable=not enabled, dynamic_ncols=True,
                smoothing=0.1)


def run_batch(experiment: Experiment, out_dir: Path, runner, *, retry_errors: bool = False, fresh: bool = False,
              progress: bool = True, table_interval_s: float = 1.0) -> BatchResult:
    """Run the experiment's missing runs on ``runner`` (a ``ProcessRunner`` or ``DaskRunner``;
    it is entered only if there is something to run, and may already be open). Rows that
    another version of occsim's code or other scenario files produced are rerun; ``fresh``
    runs everything again (e.g. after a SUMO upgrade, which neither digest sees)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with exclusive(out_dir):
        return _run_locked(experiment, out_dir, runner, retry_errors, fresh, progress, table_interval_s)


def _run_locked(experiment: Experiment, out_dir: Path, runner, retry_errors: bool, fresh: bool, progress: bool,
                table_interval_s: float) -> BatchResult:
    _remove_stale_temporaries(out_dir)
    if experiment.source.exists():
        atomic_write_bytes(out_dir / "experiment.toml", experiment.source.read_bytes())
    grid_ids = {r.run_id for r in experiment.runs}
    if fresh and (out_dir / JOURNAL).exists():
        # set aside, so that a fresh batch killed half-way cannot resume from the old rows
        os.replace(out_dir / JOURNAL, out_dir / "journal.prev.jsonl")
    rows = {k: v for k, v in read_journal(out_dir / JOURNAL).items() if k in grid_ids}
    todo = missing_runs(experiment, rows, out_dir, retry_errors)
    skipped = len(experiment.runs) - len(todo)
    writer = _TableWriter(out_dir / RUNS_TABLE, experiment, rows, table_interval_s)
    todo_ids = {r.run_id for r in todo}
    n_err = sum(1 for k, row in rows.items() if row.get("status") == STATUS_ERROR and k not in todo_ids)
    t0 = time.perf_counter()
    executed = 0
    bar = _progress(len(experiment.runs), skipped, experiment.name, progress)
    bar.set_postfix(failed=n_err, refresh=False)
    try:
        if todo:
            with runner as r, Journal(out_dir / JOURNAL) as journal:
                for outcome in r.run(todo):
                    row = outcome.row
                    try:
                        if outcome.trace is not None:
                            write_trace(trace_path(out_dir, row["run_id"]), outcome.trace)
                        if outcome.scene is not None:
                            write_trace(scene_path(out_dir, row["run_id"]), outcome.scene)
                        journal.append(row)
                        rows[row["run_id"]] = row
                        writer.maybe_write()
                    except OccsimInputError as exc:  # a full disk: what is journalled stays
                        raise _kept(exc, out_dir, len(rows)) from None
                    executed += 1
                    n_err += row["status"] == STATUS_ERROR
                    bar.set_postfix(failed=n_err, refresh=False)
                    bar.update(1)
    except BaseException:
        bar.close()
        try:
            writer.flush()
        except OccsimInputError:
            pass  # the journal is the record; runs.parquet is rebuilt from it on resume
        raise
    bar.close()
    try:
        frame = writer.flush()
    except OccsimInputError as exc:
        raise _kept(exc, out_dir, len(rows)) from None
    errors = int((frame["status"] == STATUS_ERROR).sum()) if len(frame) else 0
    return BatchResult(out_dir, frame, executed, skipped, errors, time.perf_counter() - t0)


def _kept(exc: OccsimInputError, out_dir: Path, journalled: int) -> OccsimInputError:
    """A failed write of a batch, with what survives it: every run journalled so far."""
    return OccsimInputError(f"{exc}; the {journalled} runs journalled so far are kept in {out_dir / JOURNAL}: "
                            "free space and rerun the same command to resume")


def make_runner(workers: int | None = None, dask: str | None = None):
    """The runner the command line asks for (Dask when an address is given)."""
    if dask:
        from occsim.batch.dask_runner import DaskRunner

        return DaskRunner(dask)
    from occsim.batch.pool_runner import ProcessRunner

    return ProcessRunner(workers or max(1, min(os.cpu_count() or 1, 2)))
