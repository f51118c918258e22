"""Locating the SUMO installation that the ``eclipse-sumo`` wheel provides."""

from __future__ import annotations

import os
import shutil
from pathlib import Path


def sumo_home() -> Path:
    """Return SUMO_HOME, setting it from the installed ``sumo`` package when it is unset.

    Called lazily (never at import time) so that importing occsim has no side effects.
    """
    env = os.environ.get("SUMO_HOME")
    if env and Path(env).is_dir():
        return Path(env)
    import sumo  # the eclipse-sumo wheel

    home = Path(sumo.SUMO_HOME)
    os.environ["SUMO_HOME"] = str(home)
    return home


def sumo_binary(name: str) -> str:
    """Path of a SUMO executable (``sumo``, ``netconvert``, ...)."""
    home = sumo_home()
    candidate = home / "bin" / name
    if candidate.exists():
        return str(candidate)
    found = shutil.which(name)
    if found is None:
        raise FileNotFoundError(f"SUMO binary {name!r} not found under {home / 'bin'} or on PATH")
    return found
