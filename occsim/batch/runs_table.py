"""``runs.parquet``: one row per run, parameters first, then every summary field."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pandas as pd

from occsim.batch.outputs import temporary_beside, write_failed

ID_COLUMNS = ["run_id", "status", "error", "scenario", "scenario_name", "variant", "planner", "seed", "overrides",
              "scenario_digest", "code_digest"]


def is_timing_column(name: str) -> bool:
    """Fields that measure the machine rather than the episode (wall time, milliseconds of
    computation): they differ between identical runs."""
    return name == "wall_s" or name.endswith("_s_wall") or "_ms_" in name or name.endswith("_ms")


def _cell(value):
    # parquet wants one type per column: lists and tables become JSON text
    if isinstance(value, (list, dict, tuple)):
        return json.dumps(value)
    return value


def runs_frame(rows: list[dict]) -> pd.DataFrame:
    """Rows (in grid order) -> the runs table with a stable column order."""
    columns: list[str] = list(ID_COLUMNS)
    params: list[str] = []
    rest: list[str] = []
    for row in rows:
        for key in row:
            if key in ID_COLUMNS:
                continue
            bucket = params if key.startswith("param.") else rest
            if key not in bucket:
                bucket.append(key)
    columns += sorted(params) + rest
    frame = pd.DataFrame.from_records([{k: _cell(v) for k, v in row.items()} for row in rows],
                                      columns=columns)
    for col in frame.columns:
        if frame[col].dtype == object:
            # missing is None in object columns, as parquet gives it back
            values = [None if isinstance(v, float) and v != v else v for v in frame[col]]
            kinds = {type(v) for v in values if v is not None}
            if len(kinds) > 1 and not kinds <= {int, float}:
                values = [None if v is None else str(v) for v in values]
            frame[col] = pd.Series(values, index=frame.index, dtype=object)
    if len(frame):
        frame["seed"] = frame["seed"].astype("int64")
    return frame


def write_runs_table(path: Path, frame: pd.DataFrame) -> None:
    """Atomic: readers see the old table or the new one, never a partial file (a failed write,
    a full disk say, leaves the old one and raises a one-line :class:`OccsimInputError`)."""
    def write(tmp: str) -> None:
        frame.to_parquet(tmp, index=False)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())

    path = Path(path)
    tmp = temporary_beside(path, write, ".tmp")
    try:
        os.replace(tmp, path)
    except OSError as exc:
        os.unlink(tmp)
        raise write_failed(path, exc) from None


def comparable(frame: pd.DataFrame) -> pd.DataFrame:
    """The table without machine-timing fields, sorted by run id (for equality checks)."""
    drop = [c for c in frame.columns if is_timing_column(c)]
    return frame.drop(columns=drop).sort_values("run_id").reset_index(drop=True)
