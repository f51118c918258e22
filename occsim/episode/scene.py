"""Per-tick poses of every vehicle but the ego (for bird's-eye animations), recorded from the
harness's snapshots when an episode asks for it."""

from __future__ import annotations

from occsim.sim.snapshot import Snapshot

SCENE_COLUMNS = ["t", "id", "kind", "x", "y", "yaw", "length", "width", "speed"]


def scene_records(snap: Snapshot) -> list[tuple]:
    """One record per other vehicle: time [s], id, kind, footprint centre x, y [m], yaw [rad],
    length, width [m], speed [m/s]."""
    o = snap.others
    return [(snap.t, o.ids[k], o.kind[k].value, float(o.x[k]), float(o.y[k]), float(o.yaw[k]),
             float(o.length[k]), float(o.width[k]), float(o.speed[k])) for k in range(len(o))]
