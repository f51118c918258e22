"""A 3-D polyline parametrised by 2-D arc length: the geometry of lanes and reference paths.

Arc length ``s`` is measured in the horizontal plane (as SUMO's lane positions are, up to
SUMO's own length rescaling); the elevation ``z(s)`` is linear between vertices.
Frenet coordinates are ``(s, l)`` with ``l`` positive to the left of the travel direction.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


@dataclass(frozen=True, eq=False)
class Polyline:
    """A polyline with cumulative arc length.

    Attributes:
        xy: (N, 2) vertices [m].
        z: (N,) elevation of each vertex [m].
        s: (N,) cumulative horizontal arc length at each vertex [m], ``s[0] == 0``.
        s3d: (N,) cumulative 3-D arc length at each vertex [m]; SUMO's lane positions use it.
    """

    xy: np.ndarray
    z: np.ndarray
    s: np.ndarray = field(repr=False)
    s3d: np.ndarray = field(repr=False)
    _tangent: np.ndarray = field(repr=False)  # (N-1, 2) unit tangent per segment
    _seg_len: np.ndarray = field(repr=False)  # (N-1,) [m]

    @staticmethod
    def from_points(points: np.ndarray) -> "Polyline":
        """Build from (N, 2) or (N, 3) vertices; repeated vertices are dropped."""
        pts = np.asarray(points, dtype=float)
        if pts.ndim != 2 or pts.shape[0] < 2 or pts.shape[1] not in (2, 3):
            raise ValueError(f"a polyline needs (N>=2, 2|3) points, got shape {pts.shape}")
        xy = pts[:, :2]
        z = pts[:, 2] if pts.shape[1] == 3 else np.zeros(len(pts))
        d = np.hypot(*np.diff(xy, axis=0).T)
        keep = np.concatenate([[True], d > 1e-9])
        xy, z = xy[keep].copy(), z[keep].copy()
        if len(xy) < 2:
            raise ValueError("a polyline needs two distinct points")
        seg = np.diff(xy, axis=0)
        seg_len = np.hypot(seg[:, 0], seg[:, 1])
        s = np.concatenate([[0.0], np.cumsum(seg_len)])
        s3d = np.concatenate([[0.0], np.cumsum(np.hypot(seg_len, np.diff(z)))])
        for a in (xy, z, s, s3d, seg_len):
            a.setflags(write=False)
        tangent = seg / seg_len[:, None]
        tangent.setflags(write=False)
        return Polyline(xy=xy, z=z, s=s, s3d=s3d, _tangent=tangent, _seg_len=seg_len)

    @property
    def length(self) -> float:
        """Total horizontal arc length [m]."""
        return float(self.s[-1])

    def _segment(self, s: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self._seg_len) - 1)

    def position(self, s, l=0.0) -> np.ndarray:
        """Cartesian (x, y) of Frenet (s, l); beyond the ends the end segments are extended.

        Returns shape (..., 2).
        """
        s = np.asarray(s, dtype=float)
        l = np.asarray(l, dtype=float)
        k = self._segment(s)
        t = self._tangent[k]
        base = self.xy[k] + t * (s - self.s[k])[..., None]
        normal = np.stack([-t[..., 1], t[..., 0]], axis=-1)
        return base + normal * l[..., None]

    @cached_property
    def _scalar_tables(self) -> tuple[list[float], list[tuple[float, float, float, float]]]:
        rows = [(float(x), float(y), float(tx), float(ty))
                for (x, y), (tx, ty) in zip(self.xy[:-1], self._tangent)]
        return [float(v) for v in self.s], rows

    def point(self, s: float, l: float = 0.0) -> tuple[float, float]:
        """``position`` for one scalar pose, without numpy (called per search node); the same
        arithmetic, so the same floats."""
        ss, rows = self._scalar_tables
        k = min(max(bisect.bisect_right(ss, s) - 1, 0), len(rows) - 1)
        x, y, tx, ty = rows[k]
        d = s - ss[k]
        return x + tx * d + -ty * l, y + ty * d + tx * l

    def heading(self, s) -> np.ndarray:
        """Heading of the path at ``s`` [rad], counter-clockwise from +x."""
        k = self._segment(np.asarray(s, dtype=float))
        t = self._tangent[k]
        return np.arctan2(t[..., 1], t[..., 0])

    def elevation(self, s) -> np.ndarray:
        """Elevation z at arc length ``s`` [m] (clamped at the ends)."""
        return np.interp(np.asarray(s, dtype=float), self.s, self.z)

    @cached_property
    def _scalar_profile(self) -> tuple[list[float], list[float], list[float]]:
        # per segment, the heading exactly as ``heading`` computes it (the same numpy call on
        # the same 0-d values), so the scalar path returns the same floats
        headings = [float(np.arctan2(t[..., 1], t[..., 0])) for t in self._tangent]
        return [float(v) for v in self.s], [float(v) for v in self.z], headings

    def heading_at(self, s: float) -> float:
        """``heading`` of one scalar arc length, without numpy (called per search node)."""
        ss, _, headings = self._scalar_profile
        return headings[min(max(bisect.bisect_right(ss, s) - 1, 0), len(headings) - 1)]

    def elevation_at(self, s: float) -> float:
        """``elevation`` of one scalar arc length, without numpy (called per search node):
        ``np.interp``'s own arithmetic (ends clamped, a vertex's own z at a vertex, else
        ``slope * (s - s_j) + z_j``), so the same float."""
        ss, zz, _ = self._scalar_profile
        if s != s:
            return s  # nan
        if s <= ss[0]:
            return zz[0]
        if s >= ss[-1]:
            return zz[-1]
        j = bisect.bisect_right(ss, s) - 1
        if ss[j] == s:
            return zz[j]
        slope = (zz[j + 1] - zz[j]) / (ss[j + 1] - ss[j])
        return slope * (s - ss[j]) + zz[j]

    def to_3d_length(self, s) -> np.ndarray:
        """3-D arc length (SUMO lane position) at horizontal arc length ``s``."""
        return np.interp(np.asarray(s, dtype=float), self.s, self.s3d)

    def from_3d_length(self, pos) -> np.ndarray:
        """Horizontal arc length at 3-D arc length ``pos`` (SUMO lane position)."""
        return np.interp(np.asarray(pos, dtype=float), self.s3d, self.s)

    def project(self, xy) -> tuple[np.ndarray, np.ndarray]:
        """Frenet (s, l) of Cartesian points (..., 2): the nearest point of the polyline.

        Ties between segments go to the first; beyond the ends the end segments extend,
        so a point ahead of the path gets ``s > length``.
        """
        p = np.asarray(xy, dtype=float)
        flat = p.reshape(-1, 2)
        a = self.xy[:-1]
        rel = flat[:, None, :] - a[None, :, :]                      # (P, K, 2)
        along = np.einsum("pkd,kd->pk", rel, self._tangent)          # (P, K)
        lo = np.zeros_like(along)
        hi = np.broadcast_to(self._seg_len, along.shape).copy()
        lo[:, 0] = -np.inf
        hi[:, -1] = np.inf
        along_c = np.clip(along, lo, hi)
        foot = a[None] + along_c[..., None] * self._tangent[None]
        dist2 = np.sum((flat[:, None, :] - foot) ** 2, axis=-1)
        k = np.argmin(dist2, axis=1)
        idx = np.arange(len(flat))
        s = self.s[k] + along_c[idx, k]
        t = self._tangent[k]
        r = rel[idx, k]
        l = t[:, 0] * r[:, 1] - t[:, 1] * r[:, 0]
        shape = p.shape[:-1]
        return s.reshape(shape), l.reshape(shape)

    def max_curvature(self) -> float:
        """Largest curvature [1/m] at a vertex: the turning angle there over the mean length of
        the two segments it joins (0 for a straight line or a single segment)."""
        xy = self.xy
        if len(xy) < 3:
            return 0.0
        d = np.diff(xy, axis=0)
        ln = np.hypot(d[:, 0], d[:, 1])
        hd = np.arctan2(d[:, 1], d[:, 0])
        turn = np.abs(np.angle(np.exp(1j * np.diff(hd))))
        return float((turn / (0.5 * (ln[:-1] + ln[1:]))).max())

    def resample(self, spacing: float, start: float = 0.0, stop: float | None = None) -> np.ndarray:
        """Arc lengths from ``start`` to ``stop`` (default: the end) every ``spacing`` [m]."""
        stop = self.length if stop is None else stop
        n = int(np.floor((stop - start) / spacing + 1e-9)) + 1
        return start + spacing * np.arange(max(n, 0))


def concatenate(lines: list[Polyline]) -> Polyline:
    """Join polylines end to start (duplicate joint vertices are dropped)."""
    pts = [np.column_stack([ln.xy, ln.z]) for ln in lines]
    return Polyline.from_points(np.vstack(pts))
