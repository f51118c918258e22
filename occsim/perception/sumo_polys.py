"""Static occluder outlines from SUMO additional files (``<poly>`` elements), without SUMO.

The running harness reads the same polygons through libsumo's polygon API; this reader
serves the SUMO-free layers (benchmarks, figures, tests).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np


def read_polygons(path: str | Path, types: tuple[str, ...] | None = ("building",)) -> dict[str, np.ndarray]:
    """Polygon id -> (K, 2) outline [m] for every ``<poly>`` whose ``type`` is in ``types``
    (all polygons when ``types`` is None). Geo-referenced (lon/lat) polygons are rejected."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ValueError(f"cannot read SUMO additional file {path}: {exc}") from None
    out: dict[str, np.ndarray] = {}
    for el in root.iter("poly"):
        pid = el.get("id", f"poly{len(out)}")
        if types is not None and el.get("type", "") not in types:
            continue
        if el.get("geo", "false").lower() in ("1", "true"):
            raise ValueError(f"{path}: polygon {pid!r} is geo-referenced; convert it to net coordinates")
        try:
            pts = [tuple(float(v) for v in p.split(",")[:2]) for p in el.get("shape", "").split()]
        except ValueError:
            raise ValueError(f"{path}: polygon {pid!r} has a malformed shape") from None
        if len(pts) < 3:
            raise ValueError(f"{path}: polygon {pid!r} needs at least 3 points")
        out[pid] = np.array(pts, dtype=float)
    return out
