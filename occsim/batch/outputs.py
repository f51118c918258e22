"""Writing run outputs atomically: nothing half-written survives a crash."""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import pandas as pd


def _clean(value):
    if isinstance(value, float) and (math.isnan(value) or math.isinf(value)):
        return None
    if hasattr(value, "item"):
        return _clean(value.item())
    return value


def atomic_write_bytes(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_summary(path: Path, summary: dict) -> None:
    """One flat JSON object (NaN becomes null)."""
    clean = {k: _clean(v) for k, v in summary.items()}
    atomic_write_bytes(path, (json.dumps(clean, indent=2, sort_keys=False) + "\n").encode())


def write_trace(path: Path, trace: pd.DataFrame) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".parquet")
    os.close(fd)
    try:
        trace.to_parquet(tmp, index=False)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
