"""The game drawn into sumo-gui each tick: the ego's field of view, the tracked hidden set and
the danger zone of the ego's state, as map-frame outlines handed to ``sim.gui.GuiView``.

``danger_intervals`` is also what the bird's-eye snapshots draw (``reporting/snapshots.py``).
"""

from __future__ import annotations

import numpy as np
from shapely.geometry import LineString

from occsim.game.danger import danger_zone
from occsim.game.ego import EgoState
from occsim.game.observed import Observed
from occsim.perception.fov import fov_polygon
from occsim.planning.base import Observation
from occsim.road.lanes import Lane
from occsim.sim.gui import LAYERS, GuiView
from occsim.sim.snapshot import Snapshot

#: spacing of the pursuer rear positions tested for danger along each lane [m]
DANGER_SPACING_M = 1.0


def _runs(mask: np.ndarray, s: np.ndarray, half: float) -> np.ndarray:
    """(P, 2) intervals covering the runs of True samples (each sample stands for +-half)."""
    if not mask.any():
        return np.zeros((0, 2))
    d = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1
    return np.column_stack([s[starts] - half, s[ends] + half])


def danger_intervals(ego: EgoState, obstacles: Observed, game, lane: int) -> np.ndarray:
    """Rear positions on ``lane`` where a pursuer at the lane's top (ODD) speed is in the
    danger zone of ``ego``, as (P, 2) intervals [m]."""
    ln = game.graph.lanes[lane]
    rear = np.arange(0.0, ln.length, DANGER_SPACING_M)
    speed = np.full(len(rear), game.odd.v_max(ln.speed_limit))
    inside = danger_zone(ego, obstacles, game, lane, rear, speed, game.odd.l_min)
    return _runs(np.asarray(inside, dtype=bool), rear, DANGER_SPACING_M / 2)


def lane_outline(lane: Lane, lo: float, hi: float) -> np.ndarray:
    """(K, 2) outline of the lane's ribbon over lane arc length [lo, hi] [m] (empty when the
    interval is shorter than a millimetre)."""
    c = lane.centre
    lo, hi = max(float(lo), 0.0), min(float(hi), float(c.length))
    if hi - lo < 1e-3:
        return np.zeros((0, 2))
    s = np.concatenate([[lo], c.s[(c.s > lo) & (c.s < hi)], [hi]])
    ribbon = LineString(c.position(s)).buffer(0.5 * lane.width, cap_style="flat", join_style="mitre")
    return np.asarray(ribbon.exterior.coords)[:, :2] if not ribbon.is_empty else np.zeros((0, 2))


class Overlays:
    """Per tick, the enabled layers' outlines, drawn into ``view``."""

    def __init__(self, view: GuiView, sensing, game):
        self.view, self.sensing, self.game = view, sensing, game

    def fov(self, snap: Snapshot) -> list[np.ndarray]:
        e, o = snap.ego, snap.others
        occ = self.sensing.statics.with_vehicles(o.x, o.y, o.yaw, o.length, o.width) if len(o) else self.sensing.statics
        poly = fov_polygon(self.sensing.sensor(e.x, e.y, e.z), occ)
        return [] if poly.is_empty else [np.asarray(poly.exterior.coords)[:, :2]]

    def hidden(self, obs: Observation) -> list[np.ndarray]:
        sh = obs.hidden.as_arrays()
        lanes = self.game.graph.lanes
        return [lane_outline(lanes[int(k)], lo, hi) for k, lo, hi in zip(sh.lane, sh.lo, sh.hi)]

    def danger(self, obs: Observation) -> list[np.ndarray]:
        lanes = self.game.graph.lanes
        shadow_lanes = sorted({int(k) for k in obs.hidden.as_arrays().lane})
        return [lane_outline(lanes[k], lo, hi) for k in shadow_lanes
                for lo, hi in danger_intervals(obs.ego, obs.obstacles, self.game, k)]

    def draw(self, obs: Observation, snap: Snapshot) -> dict[str, int]:
        """Redraw every enabled layer; returns polygons drawn per layer."""
        layers = self.view.layers
        shapes = {"fov": self.fov(snap) if "fov" in layers else [],
                  "hidden": self.hidden(obs) if "hidden" in layers else [],
                  "danger": self.danger(obs) if "danger" in layers else []}
        return {name: self.view.draw(name, shapes[name]) for name in LAYERS}
