"""A digest of occsim's own source code: a batch resumes only rows that the same code
produced, so results in one table never mix code versions (the scenario digest sees the
scenario and network files, not the planner)."""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path


@functools.lru_cache(maxsize=1)
def code_digest() -> str:
    """16 hex digits over the relative paths and bytes of every ``.py`` file of the package;
    the same for any checkout of the same code."""
    # The package folder itself (checkout or site-packages alike): the paths are relative to
    # it, so an installed copy of the same code has the same digest.
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py"), key=lambda p: p.relative_to(root).as_posix()):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


def run_code_digest(planner: str) -> str:
    """The code digest a run of ``planner`` records: occsim's own, combined with the plug-in
    module's source for a plugged-in planner (so its rows rerun when either changes)."""
    from occsim.planning.registry import planner_digest

    extra = planner_digest(planner)
    if not extra:
        return code_digest()
    return hashlib.sha256(f"{code_digest()}+{extra}".encode()).hexdigest()[:16]
