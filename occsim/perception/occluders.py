"""Occluders: infinitely tall 2-D polygons (vehicle footprints and static polygons such as
buildings) packed into flat arrays for the visibility kernel.

Static polygons are packed once per scenario; each tick (or each predicted time) only the
vehicle boxes are appended with :meth:`Occluders.with_vehicles`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Sequence

import numpy as np

from occsim.perception.kernels.boxes import append_boxes
from occsim.perception.kernels.layout import OccluderArrays

_MIN_SIZE = 1e-3  # [m]; smaller boxes could round to non-convex quadrilaterals


def vehicle_corners(x, y, yaw, length, width) -> np.ndarray:
    """Corners of centre-based oriented rectangles, counter-clockwise from the rear right.

    Args:
        x, y: footprint centres [m], scalars or (N,) arrays.
        yaw: headings [rad], counter-clockwise from +x.
        length, width: footprint size [m] (broadcast against ``x``).

    Returns:
        (N, 4, 2) corners [m]: rear right, front right, front left, rear left.
    """
    x, y, yaw, length, width = np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, dtype=float))
                                                     for a in (x, y, yaw, length, width)))
    c, s = np.cos(yaw), np.sin(yaw)
    hl, hw = 0.5 * length, 0.5 * width
    # body-frame corner signs (along, across) in counter-clockwise order
    along = np.array([-1.0, 1.0, 1.0, -1.0])
    across = np.array([-1.0, -1.0, 1.0, 1.0])
    dx = along[None, :] * hl[:, None]
    dy = across[None, :] * hw[:, None]
    out = np.empty((x.shape[0], 4, 2))
    out[..., 0] = x[:, None] + c[:, None] * dx - s[:, None] * dy
    out[..., 1] = y[:, None] + s[:, None] * dx + c[:, None] * dy
    return out


def _clean_polygon(poly: np.ndarray, name: str) -> np.ndarray:
    """(K, 2) counter-clockwise vertices without a repeated closing vertex."""
    p = np.asarray(poly, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"{name}: a polygon needs (K, 2) vertices, got shape {p.shape}")
    if len(p) > 1 and np.array_equal(p[0], p[-1]):
        p = p[:-1]
    if len(p) < 3 or not np.all(np.isfinite(p)):
        raise ValueError(f"{name}: a polygon needs at least 3 finite vertices")
    area2 = np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
    if not abs(area2) > 0:
        raise ValueError(f"{name}: polygon has zero area")
    return p[::-1].copy() if area2 < 0 else p.copy()


@dataclass(frozen=True, eq=False)
class Occluders:
    """A set of occluder polygons as flat arrays (vertices in counter-clockwise order).

    Polygon ``k`` has vertices ``xy[offsets[k]:offsets[k+1]]``; its edges join consecutive
    vertices and the last to the first. Static polygons come first, vehicle boxes after.
    Polygons are closed sets: a sight line touching an edge or corner is blocked.

    Attributes:
        xy: (V, 2) vertices of all polygons [m].
        offsets: (P+1,) int64 start of each polygon in ``xy``.
        is_vehicle: (P,) True for observed vehicle footprints: samples inside them count as
            occupied (an observed vehicle is there, so no hidden one can be).
        is_convex: (P,) True for strictly convex polygons (the kernel's fast path).
        bbox: (P, 4) xmin, ymin, xmax, ymax of each polygon [m].
    """

    xy: np.ndarray
    offsets: np.ndarray
    is_vehicle: np.ndarray
    is_convex: np.ndarray
    bbox: np.ndarray

    def __post_init__(self) -> None:
        for a in (self.xy, self.offsets, self.is_vehicle, self.is_convex, self.bbox):
            a.setflags(write=False)

    def __len__(self) -> int:
        return int(self.offsets.shape[0] - 1)

    @property
    def n_vehicles(self) -> int:
        return int(np.count_nonzero(self.is_vehicle))

    @staticmethod
    def empty() -> "Occluders":
        global _EMPTY
        if _EMPTY is None:  # immutable, so one shared instance
            _EMPTY = Occluders(xy=np.zeros((0, 2)), offsets=np.zeros(1, dtype=np.int64),
                               is_vehicle=np.zeros(0, dtype=bool), is_convex=np.zeros(0, dtype=bool),
                               bbox=np.zeros((0, 4)))
        return _EMPTY

    @staticmethod
    def from_polygons(polygons: Sequence[np.ndarray]) -> "Occluders":
        """Static occluders from (K, 2) outlines (e.g. SUMO building polygons); each must be
        a simple polygon (no self-intersection). Orientation is normalised."""
        clean = [_clean_polygon(p, f"static polygon {i}") for i, p in enumerate(polygons)]
        _check_simple(clean)
        return Occluders.empty()._append(clean, vehicle=False)

    @staticmethod
    def from_vehicles(x, y, yaw, length, width, observed: bool = True) -> "Occluders":
        """Vehicle footprints only (see :meth:`with_vehicles`)."""
        return Occluders.empty().with_vehicles(x, y, yaw, length, width, observed)

    def with_vehicles(self, x, y, yaw, length, width, observed: bool = True) -> "Occluders":
        """These occluders plus the given vehicle footprints (centre-based boxes; see
        :func:`vehicle_corners`). Cheap: one kernel call, static data is only copied.

        ``observed=False`` adds boxes that block the view but do not mark the samples under
        them occupied (vehicles present in the simulation but not detected by the ego).
        """
        args = [np.ascontiguousarray(a, dtype=float).reshape(-1) for a in (x, y, yaw, length, width)]
        n = max(len(a) for a in args)
        if n == 0:
            return self
        for i, a in enumerate(args):
            if len(a) != n:
                if len(a) != 1:
                    raise ValueError("vehicle arrays must have one length (or be scalars)")
                args[i] = np.full(n, a[0])
        xy, off, veh, convex, bbox = append_boxes(self.kernel_arrays(), *args, _MIN_SIZE)
        if not observed:
            veh[len(self):] = False
        return Occluders(xy, off, veh, convex, bbox)

    def with_corners(self, corners: np.ndarray) -> "Occluders":
        """These occluders plus vehicle boxes given as (N, 4, 2) counter-clockwise corners
        (each a strictly convex quadrilateral)."""
        corners = np.asarray(corners, dtype=float)
        n = corners.shape[0]
        if n == 0:
            return self
        if corners.shape[1:] != (4, 2):
            raise ValueError(f"vehicle corners must be (N, 4, 2), got {corners.shape}")
        e = np.roll(corners, -1, axis=1) - corners
        turn = e[..., 0] * np.roll(e[..., 1], -1, axis=1) - e[..., 1] * np.roll(e[..., 0], -1, axis=1)
        if not np.all(turn > 0):
            raise ValueError("vehicle corners must form counter-clockwise convex quadrilaterals")
        mins, maxs = corners.min(axis=1), corners.max(axis=1)
        return Occluders(
            xy=np.concatenate([self.xy, corners.reshape(-1, 2)]),
            offsets=np.concatenate([self.offsets, self.offsets[-1] + 4 * np.arange(1, n + 1)]),
            is_vehicle=np.concatenate([self.is_vehicle, np.ones(n, dtype=bool)]),
            is_convex=np.concatenate([self.is_convex, [_strictly_convex(c) for c in corners]]).astype(bool),
            bbox=np.concatenate([self.bbox, np.hstack([mins, maxs])]),
        )

    def _append(self, polys: list[np.ndarray], vehicle: bool) -> "Occluders":
        if not polys:
            return self
        sizes = np.array([len(p) for p in polys], dtype=np.int64)
        bbox = np.array([[*p.min(axis=0), *p.max(axis=0)] for p in polys])
        return Occluders(
            xy=np.concatenate([self.xy, *polys]),
            offsets=np.concatenate([self.offsets, self.offsets[-1] + np.cumsum(sizes)]),
            is_vehicle=np.concatenate([self.is_vehicle, np.full(len(polys), vehicle)]),
            is_convex=np.concatenate([self.is_convex, [_strictly_convex(p) for p in polys]]).astype(bool),
            bbox=np.concatenate([self.bbox, bbox]),
        )

    def kernel_arrays(self) -> OccluderArrays:
        """The same arrays (shared, not copied) as the kernels' one occluder argument (made
        once: a planner asks for the occluders of a node time at every node of that time)."""
        return self._kernel_arrays

    @cached_property
    def _kernel_arrays(self) -> OccluderArrays:
        return OccluderArrays(self.xy, self.offsets, self.is_vehicle, self.is_convex, self.bbox)

    def polygon(self, k: int) -> np.ndarray:
        """(K, 2) vertices of polygon ``k``."""
        return self.xy[self.offsets[k]:self.offsets[k + 1]]

    def polygons(self) -> list[np.ndarray]:
        return [self.polygon(k) for k in range(len(self))]


_EMPTY: Occluders | None = None


def _strictly_convex(p: np.ndarray) -> bool:
    """Every turn of the counter-clockwise outline is strictly left (exact predicate)."""
    from occsim.perception.kernels.predicates import orient

    n = len(p)
    return all(orient(*p[i], *p[(i + 1) % n], *p[(i + 2) % n]) > 0 for i in range(n))


def _check_simple(polys: list[np.ndarray]) -> None:
    from shapely.geometry import Polygon

    for i, p in enumerate(polys):
        if not Polygon(p).is_valid:
            raise ValueError(f"static polygon {i} is not simple (it intersects itself)")
