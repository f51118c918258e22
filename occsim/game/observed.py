"""Observed vehicles as flat arrays, with their bounded motion prediction."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.road.lane_graph import LaneGraph


@dataclass(frozen=True, eq=False)
class Observed:
    """The game's per-vehicle record: N vehicles the ego currently sees, as parallel arrays
    (footprint centres, SI units). A planner's ``Observation`` holds two of them (obstacles,
    and every detected vehicle); the game's kernels read them as they are.

    Prediction model (what the closed-loop game assumes of them): each vehicle drives along its
    current lane's centreline, continuing straight past the lane's end (a vehicle off the lane
    graph, ``lane == -1``, along its heading), anywhere between braking at the ODD's ``d_obs``
    since the snapshot and keeping its current speed: ``predict`` gives the constant-speed end,
    and the checks take the whole interval.

    Attributes:
        ids: vehicle ids.
        lane: (N,) int index into the LaneGraph, or -1.
        lane_s: (N,) arc length of the centre along that lane [m] (ignored for lane -1).
        speed: (N,) speed [m/s].
        length: (N,) footprint length [m].
        width: (N,) footprint width [m].
        x: (N,) centre x [m].
        y: (N,) centre y [m].
        yaw: (N,) heading [rad], counter-clockwise from +x.
        t: time of the snapshot [s].
        occludes: (N,) whether it blocks the view: a real vehicle does; a stop line's wall
            (``game.signals``), which the planners must keep clear of like a stopped
            vehicle, does not. None: every one does.
    """

    ids: tuple[str, ...]
    lane: np.ndarray
    lane_s: np.ndarray
    speed: np.ndarray
    length: np.ndarray
    width: np.ndarray
    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    t: float = 0.0
    occludes: np.ndarray | None = None

    def __post_init__(self) -> None:
        n = len(self.ids)
        occ = np.ones(n, dtype=bool) if self.occludes is None else np.asarray(self.occludes, dtype=bool)
        if occ.shape != (n,):
            raise ValueError(f"Observed.occludes has shape {occ.shape}, expected ({n},)")
        object.__setattr__(self, "occludes", occ)
        object.__setattr__(self, "lane", np.ascontiguousarray(self.lane, dtype=np.int64))
        for name in ("lane_s", "speed", "length", "width", "x", "y", "yaw"):
            a = np.ascontiguousarray(getattr(self, name), dtype=np.float64)
            if a.shape != (n,):
                raise ValueError(f"Observed.{name} has shape {a.shape}, expected ({n},)")
            object.__setattr__(self, name, a)
        if self.lane.shape != (n,):
            raise ValueError(f"Observed.lane has shape {self.lane.shape}, expected ({n},)")
        if np.any(self.speed < 0):
            raise ValueError("Observed.speed must be >= 0")

    def __len__(self) -> int:
        return len(self.ids)

    @staticmethod
    def empty(t: float = 0.0) -> "Observed":
        z = np.zeros(0)
        return Observed(ids=(), lane=np.zeros(0, dtype=np.int64), lane_s=z, speed=z, length=z,
                        width=z, x=z, y=z, yaw=z, t=t)

    @staticmethod
    def on_lanes(graph: LaneGraph, ids, lane, lane_s, speed, length, width, t: float = 0.0) -> "Observed":
        """Vehicles given by lane position; x, y, yaw are taken from the lane centreline."""
        lane = np.asarray(lane, dtype=np.int64)
        lane_s = np.asarray(lane_s, dtype=float)
        x, y, yaw = _lane_pose(graph, lane, lane_s)
        return Observed(ids=tuple(ids), lane=lane, lane_s=lane_s, speed=np.asarray(speed, float),
                        length=np.asarray(length, float), width=np.asarray(width, float),
                        x=x, y=y, yaw=yaw, t=t)

    def predict(self, tau: float, graph: LaneGraph | None = None) -> "Observed":
        """The constant-speed prediction ``tau`` seconds ahead.

        With ``graph``, vehicles on a lane move along its centreline (x, y, yaw follow it);
        without it every vehicle moves straight along its current heading.
        """
        lane_s = np.where(self.lane >= 0, self.lane_s + self.speed * tau, self.lane_s)
        sx, sy = self.straight_ahead(tau)
        if graph is not None and len(self):
            x, y, yaw = _lane_pose(graph, self.lane, lane_s)
            off = self.lane < 0
            x = np.where(off, sx, x)
            y = np.where(off, sy, y)
            yaw = np.where(off, self.yaw, yaw)
        else:
            x, y, yaw = sx, sy, self.yaw
        return Observed(ids=self.ids, lane=self.lane, lane_s=lane_s, speed=self.speed,
                        length=self.length, width=self.width, x=x, y=y, yaw=yaw, t=self.t + tau,
                        occludes=self.occludes)

    def straight_ahead(self, tau) -> tuple[np.ndarray, np.ndarray]:
        """Positions (x, y) after driving straight along the current heading for ``tau`` [s]
        (a float, or an array of shape (T, 1) for T times at once: (T, N) each)."""
        return self.x + self.speed * tau * np.cos(self.yaw), self.y + self.speed * tau * np.sin(self.yaw)

    def straight_reach(self, tau, braking: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The box each vehicle may occupy after ``tau`` [s] straight along its heading, if it
        brakes at most ``braking`` [m/s^2] and never speeds up: centre (x, y) and length [m],
        covering it from where braking since now puts it to where its constant speed does.
        ``tau`` as in ``straight_ahead``."""
        tau = np.asarray(tau, dtype=float)
        far = self.speed * tau
        if braking <= 0.0:
            near = far
        else:
            t_stop = self.speed / braking
            near = np.where(tau < t_stop, self.speed * tau - 0.5 * braking * tau * tau,
                            self.speed * t_stop / 2)
        mid = 0.5 * (near + far)
        return (self.x + mid * np.cos(self.yaw), self.y + mid * np.sin(self.yaw),
                self.length + (far - near))

    def without(self, vehicle_id: str | None) -> "Observed":
        """The same vehicles minus one id (no change when the id is absent or None)."""
        if vehicle_id is None or vehicle_id not in self.ids:
            return self
        keep = np.array([i != vehicle_id for i in self.ids])
        return Observed(ids=tuple(i for i in self.ids if i != vehicle_id), lane=self.lane[keep],
                        lane_s=self.lane_s[keep], speed=self.speed[keep], length=self.length[keep],
                        width=self.width[keep], x=self.x[keep], y=self.y[keep], yaw=self.yaw[keep],
                        t=self.t, occludes=self.occludes[keep])

    def plus(self, other: "Observed") -> "Observed":
        """These vehicles followed by ``other``'s (at this snapshot's time)."""
        if not len(other):
            return self
        if not len(self):
            return Observed(**{**other.__dict__, "t": self.t})
        cat = {name: np.concatenate([getattr(self, name), getattr(other, name)])
               for name in ("lane", "lane_s", "speed", "length", "width", "x", "y", "yaw", "occludes")}
        return Observed(ids=self.ids + other.ids, t=self.t, **cat)


def _lane_pose(graph: LaneGraph, lane: np.ndarray, lane_s: np.ndarray):
    x = np.zeros(len(lane))
    y = np.zeros(len(lane))
    yaw = np.zeros(len(lane))
    for i, (k, s) in enumerate(zip(lane, lane_s)):
        if k < 0:
            continue
        c = graph.lanes[int(k)].centre
        x[i], y[i] = c.position(s)
        yaw[i] = float(c.heading(s))
    return x, y, yaw
