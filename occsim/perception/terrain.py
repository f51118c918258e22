"""The road surface as a terrain occluder (what hides the far side of a blind summit).

Representation: every lane's centreline segment becomes a planar ribbon quad (the lane
width across, the segment's grade along, level across the lane), and every bend gets a
level triangle closing the wedge-shaped gap on its outer side. The terrain is the upper
envelope of these convex planar pieces ("primitives"); the ground off the road is unknown
to SUMO and not modelled (static polygons model buildings).

Sight-line test (shared by the numba kernel and the reference): the 3-D segment from the
eye ``e`` to the target ``q`` is blocked when, for some primitive, the part of its 2-D
projection inside the primitive is nonempty and the segment is at or below the primitive's
plane at an end of that part. Along the segment the height above a plane is linear, so
its minimum over the part is at one of its ends: the test is exact for this surface.

Soundness: no line of sight that touches or passes below any piece of road surface is
reported clear. The only approximations are conservative: where pieces overlap (the inner
side of bends, bridges over roads) the highest one counts, so a bridge hides what is under
it even when a real sensor could see beneath.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from occsim.road.lanes import RoadNetwork

_MIN_TURN = 1e-9  # |sin| of a bend below which the outer gap is empty


@dataclass(frozen=True, eq=False)
class Terrain:
    """Convex planar road-surface primitives as flat arrays.

    Primitive ``k`` has counter-clockwise vertices ``xy[offsets[k]:offsets[k+1]]`` and the
    surface height ``z = plane[k,0] + plane[k,1] * x + plane[k,2] * y`` over it.

    Attributes:
        xy: (V, 2) vertices [m].
        offsets: (T+1,) int64 start of each primitive in ``xy``.
        plane: (T, 4) plane coefficients a [m], b [-], c [-] and the primitive's highest
            point z_max [m].
    """

    xy: np.ndarray
    offsets: np.ndarray
    plane: np.ndarray

    def __post_init__(self) -> None:
        for a in (self.xy, self.offsets, self.plane):
            a.setflags(write=False)

    def __len__(self) -> int:
        return int(self.offsets.shape[0] - 1)

    @property
    def is_flat(self) -> bool:
        """True when there is nothing to occlude (flat networks)."""
        return len(self) == 0

    @staticmethod
    def flat() -> "Terrain":
        return Terrain(xy=np.zeros((0, 2)), offsets=np.zeros(1, dtype=np.int64), plane=np.zeros((0, 4)))

    @staticmethod
    def from_network(net: RoadNetwork, lane_ids: Sequence[str] | None = None) -> "Terrain":
        """The road surface of all lanes (internal ones included) or of ``lane_ids``.
        A network without elevation gives the flat (empty) terrain: a level road cannot
        come between an eye and a target that are both above it."""
        if not net.has_elevation:
            return Terrain.flat()
        ids = list(net.lanes) if lane_ids is None else list(lane_ids)
        lanes = [net.lane(i) for i in ids]
        return Terrain.from_centrelines([np.column_stack([ln.centre.xy, ln.centre.z]) for ln in lanes],
                                        [ln.width for ln in lanes])

    @staticmethod
    def from_centrelines(lines: Sequence[np.ndarray], widths: Sequence[float]) -> "Terrain":
        """Ribbons along (N, 3) centrelines of the given widths [m]."""
        if len(lines) != len(widths):
            raise ValueError("one width per centreline is needed")
        polys: list[np.ndarray] = []
        planes: list[tuple[float, float, float, float]] = []
        for pts, w in zip(lines, widths):
            pts = np.asarray(pts, dtype=float)
            if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 2:
                raise ValueError(f"a centreline needs (N>=2, 3) points, got {pts.shape}")
            if not w > 0:
                raise ValueError(f"lane width must be positive, got {w}")
            _ribbon(pts, 0.5 * float(w), polys, planes)
        if not polys:
            return Terrain.flat()
        sizes = np.array([len(p) for p in polys], dtype=np.int64)
        return Terrain(xy=np.concatenate(polys), offsets=np.concatenate([[0], np.cumsum(sizes)]),
                       plane=np.array(planes, dtype=float))

    def primitive(self, k: int) -> np.ndarray:
        return self.xy[self.offsets[k]:self.offsets[k + 1]]

    def height_at(self, xy: np.ndarray) -> np.ndarray:
        """Upper envelope of the surface at (M, 2) points [m]; NaN off the road."""
        p = np.atleast_2d(np.asarray(xy, dtype=float))
        out = np.full(len(p), -np.inf)
        for k in range(len(self)):
            v = self.primitive(k)
            e = np.roll(v, -1, axis=0) - v
            rel = p[:, None, :] - v[None, :, :]
            inside = np.all(e[None, :, 0] * rel[..., 1] - e[None, :, 1] * rel[..., 0] >= 0, axis=1)
            a, b, c, _ = self.plane[k]
            out = np.where(inside, np.maximum(out, a + b * p[:, 0] + c * p[:, 1]), out)
        return np.where(np.isfinite(out), out, np.nan)


def _ribbon(pts: np.ndarray, hw: float, polys: list, planes: list) -> None:
    xy, z = pts[:, :2], pts[:, 2]
    seg = np.diff(xy, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    keep = length > 1e-9
    if not np.any(keep):
        return
    starts = np.flatnonzero(keep)
    tangents = seg[starts] / length[starts, None]
    for j, k in enumerate(starts):
        t = tangents[j]
        n = np.array([-t[1], t[0]])
        a, b = xy[k], xy[k + 1]
        quad = np.array([a - hw * n, b - hw * n, b + hw * n, a + hw * n])
        grade = (z[k + 1] - z[k]) / length[k]
        # z = z_a + grade * ((p - a) . t)
        polys.append(quad)
        planes.append((z[k] - grade * (a @ t), grade * t[0], grade * t[1], max(z[k], z[k + 1])))
        if j + 1 < len(starts):
            t2 = tangents[j + 1]
            turn = t[0] * t2[1] - t[1] * t2[0]
            if abs(turn) > _MIN_TURN:
                v = xy[k + 1]
                n2 = np.array([-t2[1], t2[0]])
                side = -1.0 if turn > 0 else 1.0  # the gap opens on the outer side of the bend
                tri = np.array([v, v + side * hw * n, v + side * hw * n2])
                d1, d2 = tri[1] - tri[0], tri[2] - tri[0]
                area2 = d1[0] * d2[1] - d1[1] * d2[0]
                polys.append(tri if area2 > 0 else tri[::-1].copy())
                planes.append((float(z[k + 1]), 0.0, 0.0, float(z[k + 1])))
