"""The batch journal: one JSON line per finished run, fsync'd before the run counts as done.

It is the durable record a killed batch resumes from; ``runs.parquet`` is rebuilt from it.
A kill mid-write leaves at most one partial last line, which reading skips and the next
append seals off with a newline. So does a failed write (a full disk): it raises a one-line
:class:`OccsimInputError` and every line before it stays readable.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from occsim.errors import OccsimInputError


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
        try:
            self._fh = open(self.path, "a", encoding="utf-8")
            if needs_newline:
                self._fh.write("\n")
                self._sync()
        except OSError as exc:
            self.__exit__(OSError)
            raise self._failed(exc) from None
        return self

    def __exit__(self, *exc) -> None:
        if self._fh is not None:
            fh, self._fh = self._fh, None
            try:
                fh.close()
            except OSError as failure:
                # what a failed write left in the buffer cannot be written either; the lines
                # before it are on disk. Report it unless another error is on its way out.
                if not exc or exc[0] is None:
                    raise self._failed(failure) from None

    def _failed(self, exc: OSError) -> OccsimInputError:
        reason = exc.strerror or str(exc)
        return OccsimInputError(f"cannot write {self.path}: {reason}")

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
        line = json.dumps(row, default=_plain) + "\n"
        try:
            self._fh.write(line)
            self._sync()
        except OSError as exc:
            raise self._failed(exc) from None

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
