"""The batch journal: one JSON line per finished run, fsync'd before the run counts as done.

It is the durable record a killed batch resumes from; ``runs.parquet`` is rebuilt from it.
A kill mid-write leaves at most one partial last line, which reading skips and the next
append seals off with a newline.
"""

from __future__ import annotations

import json
import os
from pathlib import Path


def _plain(value):
    if hasattr(value, "item"):  # numpy scalars
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


class Journal:
    """Append-only JSON-lines file of run rows (each with a ``run_id``)."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self._fh = None

    def __enter__(self) -> "Journal":
        self.path.parent.mkdir(parents=True, exist_ok=True)
        needs_newline = self.path.exists() and self.path.stat().st_size > 0 and not self._ends_with_newline()
        self._fh = open(self.path, "a", encoding="utf-8")
        if needs_newline:
            self._fh.write("\n")
            self._sync()
        return self

    def __exit__(self, *exc) -> None:
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    def _ends_with_newline(self) -> bool:
        with open(self.path, "rb") as fh:
            fh.seek(-1, os.SEEK_END)
            return fh.read(1) == b"\n"

    def _sync(self) -> None:
        self._fh.flush()
        os.fsync(self._fh.fileno())

    def append(self, row: dict) -> None:
        """Write one row and make it durable before returning."""
        if self._fh is None:
            raise RuntimeError("journal is not open (use it as a context manager)")
        self._fh.write(json.dumps(row, default=_plain) + "\n")
        self._sync()

    def read(self) -> dict[str, dict]:
        """run_id -> its latest row (a run journalled twice keeps the last record)."""
        return read_journal(self.path)


def read_journal(path: Path) -> dict[str, dict]:
    """run_id -> latest row; unparseable (partial) lines are skipped."""
    rows: dict[str, dict] = {}
    if not Path(path).exists():
        return rows
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            line = line.strip()
            if not line:
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            if isinstance(row, dict) and "run_id" in row:
                rows.pop(row["run_id"], None)
                rows[row["run_id"]] = row
    return rows
