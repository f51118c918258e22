"""Writing run outputs atomically: nothing half-written survives a crash or a full disk.

Every writer goes through a temporary file in the target's folder and renames it into place;
a failed write (``ENOSPC``, no permission) removes the temporary, leaves whatever was there
before untouched and raises :class:`OccsimInputError` naming the file (one line, exit 2).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Callable

import pandas as pd

from occsim.errors import OccsimInputError


def _clean(value):
    if isinstance(value, float) and (math.isnan(value) or math.isinf(value)):
        return None
    if hasattr(value, "item"):
        return _clean(value.item())
    return value


def write_failed(path: Path, exc: OSError) -> OccsimInputError:
    """A failed write as the one-line input error: ``cannot write DIR/x: No space left on device``."""
    reason = exc.strerror or (str(exc).strip().splitlines() or [type(exc).__name__])[0]
    return OccsimInputError(f"cannot write {path}: {reason}")


def temporary_beside(path: Path, write: Callable[[str], None], suffix: str = "") -> str:
    """Call ``write(tmp)`` on a new temporary file next to ``path`` (same file system, so the
    rename that follows is atomic) and return its name; on failure nothing is left behind."""
    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
        os.close(fd)
        write(tmp)
        return tmp
    except BaseException as exc:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise write_failed(path, exc) from None
        raise


def _bytes_writer(data: bytes, sync: bool = False) -> Callable[[str], None]:
    def write(tmp: str) -> None:
        with open(tmp, "wb") as fh:
            fh.write(data)
            if sync:
                fh.flush()
                os.fsync(fh.fileno())
    return write


def _replace(tmp: str, path: Path) -> None:
    try:
        os.replace(tmp, path)
    except OSError as exc:
        os.unlink(tmp)
        raise write_failed(path, exc) from None


def atomic_write_bytes(path: Path, data: bytes) -> None:
    _replace(temporary_beside(path, _bytes_writer(data)), Path(path))


def _summary_bytes(summary: dict) -> bytes:
    clean = {k: _clean(v) for k, v in summary.items()}
    return (json.dumps(clean, indent=2, sort_keys=False) + "\n").encode()


def write_summary(path: Path, summary: dict) -> None:
    """One flat JSON object (NaN becomes null)."""
    atomic_write_bytes(path, _summary_bytes(summary))


def _parquet_writer(frame: pd.DataFrame) -> Callable[[str], None]:
    return lambda tmp: frame.to_parquet(tmp, index=False)


def write_trace(path: Path, trace: pd.DataFrame) -> None:
    _replace(temporary_beside(path, _parquet_writer(trace), ".parquet"), Path(path))


def write_run_outputs(trace_file: Path, trace: pd.DataFrame, summary_file: Path, summary: dict) -> None:
    """``occsim run``'s pair, both or neither: both temporaries are written before either is
    renamed into place, so a full disk leaves no trace without its summary."""
    trace_tmp = temporary_beside(trace_file, _parquet_writer(trace), ".parquet")
    try:
        summary_tmp = temporary_beside(summary_file, _bytes_writer(_summary_bytes(summary)))
    except BaseException:
        os.unlink(trace_tmp)
        raise
    _replace(trace_tmp, Path(trace_file))
    _replace(summary_tmp, Path(summary_file))
