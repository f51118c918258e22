"""Lane-sample visibility: what the ego's sensor sees of the lanes of interest.

A lane sample (a point on the centreline at ``h_min`` above the road) is visible iff it is
within the sensor's horizontal range, the closed 2-D segment from the sensor to it meets no
occluder polygon (so a point inside or on an occluder is not visible, and a sensor inside
one sees nothing), and the 3-D line of sight from the eye clears the terrain. The kernel is
in ``kernels/``; ``reference.py`` implements the same definition with shapely.

A sample is *occupied* when it is within range and in the closed footprint of a vehicle
occluder (an observed vehicle is there, so no hidden one can be).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from occsim.perception import kernels as _kernels
from occsim.perception.occluders import Occluders
from occsim.perception.terrain import Terrain
from occsim.road.lanes import Lane, RoadNetwork

DEFAULT_BINS = 256
BLOCK_SIZE = 32  # consecutive samples culled together (out of range, or nothing in their bearings)


def _block_boxes(xyz: np.ndarray) -> np.ndarray:
    if len(xyz) == 0:
        return np.zeros((0, 4))
    starts = np.arange(0, len(xyz), BLOCK_SIZE)
    x, y = xyz[:, 0], xyz[:, 1]
    return np.column_stack([np.minimum.reduceat(x, starts), np.minimum.reduceat(y, starts),
                            np.maximum.reduceat(x, starts), np.maximum.reduceat(y, starts)])


@dataclass(frozen=True)
class Sensor:
    """An all-around line-of-sight sensor.

    Attributes:
        x, y: position [m] (the ego footprint centre unless a scenario says otherwise).
        z: road elevation under the sensor [m].
        height: eye height above the road [m].
        range: horizontal range [m].
    """

    x: float
    y: float
    z: float = 0.0
    height: float = 1.6
    range: float = 100.0

    def __post_init__(self) -> None:
        if not (self.height > 0 and self.range > 0):
            raise ValueError(f"sensor height and range must be positive, got {self.height}, {self.range}")
        if not (math.isfinite(self.x) and math.isfinite(self.y) and math.isfinite(self.z)):
            raise ValueError(f"sensor position must be finite, got ({self.x}, {self.y}, {self.z})")

    @property
    def eye_z(self) -> float:
        """Elevation of the eye [m]."""
        return self.z + self.height


@dataclass(frozen=True, eq=False)
class LaneSamples:
    """Sample points along the centrelines of some lanes, flattened for the kernel.

    Lane ``k`` owns samples ``offsets[k]:offsets[k+1]`` at arc lengths 0, spacing,
    2 spacing, ... and the lane's end.

    Attributes:
        lane_ids: the lanes, in order.
        offsets: (L+1,) int64 start of each lane's samples.
        s: (N,) horizontal arc length of each sample along its lane [m].
        xyz: (N, 3) sample positions on the road surface [m].
        spacing: nominal distance between samples [m].
        lane_of: (N,) int64 index of each sample's lane.
        blocks: (B, 4) bounding boxes of runs of ``BLOCK_SIZE`` consecutive samples [m].
    """

    lane_ids: tuple[str, ...]
    offsets: np.ndarray
    s: np.ndarray
    xyz: np.ndarray
    spacing: float
    lane_of: np.ndarray = field(repr=False)
    blocks: np.ndarray = field(repr=False)
    _index: dict = field(repr=False, compare=False)

    @staticmethod
    def from_lanes(lanes: Sequence[Lane], spacing: float = 0.5) -> "LaneSamples":
        if not spacing > 0:
            raise ValueError(f"sample spacing must be positive, got {spacing}")
        ids, ss, pts = [], [], []
        for ln in lanes:
            s = ln.centre.resample(spacing)
            if ln.length - s[-1] > 1e-6:
                s = np.append(s, ln.length)
            ids.append(ln.id)
            ss.append(s)
            pts.append(np.column_stack([ln.centre.position(s), ln.centre.elevation(s)]))
        if len(set(ids)) != len(ids):
            raise ValueError("lane ids must be distinct")
        sizes = np.array([len(s) for s in ss], dtype=np.int64)
        offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
        s_all = np.concatenate(ss) if ss else np.zeros(0)
        xyz = np.ascontiguousarray(np.concatenate(pts)) if pts else np.zeros((0, 3))
        blocks = _block_boxes(xyz)
        lane_of = np.repeat(np.arange(len(ids), dtype=np.int64), sizes)
        for a in (offsets, s_all, xyz, blocks, lane_of):
            a.setflags(write=False)
        return LaneSamples(lane_ids=tuple(ids), offsets=offsets, s=s_all, xyz=xyz, spacing=float(spacing),
                           lane_of=lane_of, blocks=blocks, _index={lid: k for k, lid in enumerate(ids)})

    @staticmethod
    def from_network(net: RoadNetwork, lane_ids: Sequence[str], spacing: float = 0.5) -> "LaneSamples":
        return LaneSamples.from_lanes([net.lane(l) for l in lane_ids], spacing)

    def __len__(self) -> int:
        return int(self.s.shape[0])

    def lane_index(self, lane_id: str) -> int:
        try:
            return self._index[lane_id]
        except KeyError:
            raise KeyError(f"lane {lane_id!r} is not sampled") from None

    def lane_slice(self, lane_id: str) -> slice:
        k = self.lane_index(lane_id)
        return slice(int(self.offsets[k]), int(self.offsets[k + 1]))

    def lane_s(self, lane_id: str) -> np.ndarray:
        return self.s[self.lane_slice(lane_id)]


@dataclass(frozen=True, eq=False)
class LaneVisibility:
    """What one sensor pose sees of the sampled lanes.

    Attributes:
        samples: the lane samples this refers to.
        visible: (N,) True where a sample is visible.
        occupied: (N,) True where a sample is within range and inside (or on) the footprint
            of an observed vehicle; the hidden-set tracker treats these as cleared too.
        interval_s: (M, 2) visible intervals [s_i, s_j] in lane arc length [m], lane by lane.
        interval_offsets: (L+1,) int64 start of each lane's intervals.
    """

    samples: LaneSamples
    visible: np.ndarray
    occupied: np.ndarray
    interval_s: np.ndarray
    interval_offsets: np.ndarray

    def mask(self, lane_id: str) -> np.ndarray:
        return self.visible[self.samples.lane_slice(lane_id)]

    def occupied_mask(self, lane_id: str) -> np.ndarray:
        return self.occupied[self.samples.lane_slice(lane_id)]

    def intervals(self, lane_id: str) -> np.ndarray:
        """(K, 2) visible intervals of one lane: each a maximal run of consecutive visible
        samples from s_i to s_j (a lone visible sample gives [s_i, s_i])."""
        k = self.samples.lane_index(lane_id)
        return self.interval_s[self.interval_offsets[k]:self.interval_offsets[k + 1]]

    @property
    def visible_fraction(self) -> float:
        """Share of all lane samples that are visible (samples are evenly spaced, so this is
        the visible share of the sampled lane length up to the lanes' end pieces)."""
        n = self.visible.shape[0]
        return float(np.count_nonzero(self.visible)) / n if n else 0.0

    def lane_visible_fraction(self, lane_id: str) -> float:
        m = self.mask(lane_id)
        return float(np.count_nonzero(m)) / len(m) if len(m) else 0.0

    def any_visible(self, lane_id: str, s_lo: float, s_hi: float) -> bool:
        """Whether a sample of ``lane_id`` in [s_lo, s_hi] is visible: the detection rule for
        a vehicle whose body covers that stretch of its lane."""
        sl = self.samples.lane_slice(lane_id)
        s = self.samples.s[sl]
        i0, i1 = np.searchsorted(s, s_lo, side="left"), np.searchsorted(s, s_hi, side="right")
        return bool(np.any(self.visible[sl][i0:i1]))


@dataclass(frozen=True, eq=False)
class VisibilityBatch:
    """Visibility of the same lane samples from K sensor poses.

    Attributes:
        samples: the lane samples.
        visible: (K, N) True where sample i is visible from pose k.
        occupied: (K, N) True where it is in range of pose k and in an observed vehicle.
        interval_s: (M, 2) visible intervals [m], pose by pose, lane by lane.
        interval_offsets: (K L + 1,) int64: pose k, lane l owns rows
            interval_offsets[k L + l]:interval_offsets[k L + l + 1].
    """

    samples: LaneSamples
    visible: np.ndarray
    occupied: np.ndarray
    interval_s: np.ndarray
    interval_offsets: np.ndarray

    def __len__(self) -> int:
        return int(self.visible.shape[0])

    def __getitem__(self, k: int) -> LaneVisibility:
        """Pose ``k``'s visibility (views, no copies)."""
        n_l = len(self.samples.lane_ids)
        off = self.interval_offsets[k * n_l:(k + 1) * n_l + 1]
        return LaneVisibility(samples=self.samples, visible=self.visible[k], occupied=self.occupied[k],
                              interval_s=self.interval_s[off[0]:off[-1]], interval_offsets=off - off[0])


_FLAT = Terrain.flat()


def _run(poses: np.ndarray, height: float, range_: float, occluders: Occluders, pts: np.ndarray,
         blocks: np.ndarray, terrain: Terrain | None, h_min: float, lane_of: np.ndarray, n_lanes: int,
         s: np.ndarray, nbins: int):
    ter = _FLAT if terrain is None else terrain
    if not h_min > 0:
        raise ValueError(f"h_min must be positive, got {h_min}")
    smp = _kernels.SampleArrays(pts, blocks, BLOCK_SIZE, lane_of, n_lanes, s)
    return _kernels.visibility(poses, float(height), float(range_), float(h_min), smp, occluders.kernel_arrays(),
                               _kernels.TerrainArrays(ter.xy, ter.offsets, ter.plane), int(nbins))


def _pose(sensor: Sensor) -> np.ndarray:
    return np.array([[sensor.x, sensor.y, sensor.z]], dtype=float)


def lane_visibility(sensor: Sensor, occluders: Occluders, samples: LaneSamples, terrain: Terrain | None = None,
                    h_min: float = 1.0, nbins: int = DEFAULT_BINS) -> LaneVisibility:
    """Visibility of every lane sample from ``sensor`` (definition in the module docstring).

    ``terrain`` None (or flat) skips terrain occlusion; ``h_min`` [m] is the height above the
    road at which a vehicle must be seen; ``nbins`` only affects speed.
    """
    visible, occupied, ivl, ioff = _run(_pose(sensor), sensor.height, sensor.range, occluders, samples.xyz,
                                        samples.blocks, terrain, h_min, samples.lane_of, len(samples.lane_ids),
                                        samples.s, nbins)
    return LaneVisibility(samples=samples, visible=visible[0], occupied=occupied[0], interval_s=ivl,
                          interval_offsets=ioff)


def lane_visibility_batch(poses: np.ndarray, occluders: Occluders, samples: LaneSamples,
                          terrain: Terrain | None = None, h_min: float = 1.0, height: float = 1.6,
                          range: float = 100.0, nbins: int = DEFAULT_BINS) -> VisibilityBatch:
    """``lane_visibility`` from many sensor poses at once (e.g. the children of a planner node,
    which share the predicted occluders): poses are (K, 3) x, y and road elevation z [m]."""
    p = np.ascontiguousarray(np.array(poses, dtype=float).reshape(-1, 3))
    Sensor(0.0, 0.0, 0.0, height, range)  # validates height and range
    if not np.all(np.isfinite(p)):
        raise ValueError("sensor poses must be finite")
    vis, occ, ivl, ioff = _run(p, height, range, occluders, samples.xyz, samples.blocks, terrain, h_min,
                               samples.lane_of, len(samples.lane_ids), samples.s, nbins)
    return VisibilityBatch(samples=samples, visible=vis, occupied=occ, interval_s=ivl, interval_offsets=ioff)


def visible_points(sensor: Sensor, occluders: Occluders, xyz: np.ndarray, terrain: Terrain | None = None,
                   h_min: float = 1.0, nbins: int = DEFAULT_BINS) -> tuple[np.ndarray, np.ndarray]:
    """(visible, occupied) masks of arbitrary road points (M, 3) [m], same definition."""
    pts = np.ascontiguousarray(np.array(xyz, dtype=float).reshape(-1, 3))  # a copy: made read-only below
    pts.setflags(write=False)
    lane_of = np.zeros(len(pts), dtype=np.int64)
    s = np.zeros(len(pts))
    blocks = _block_boxes(pts)
    for a in (lane_of, s, blocks):
        a.setflags(write=False)
    visible, occupied, _, _ = _run(_pose(sensor), sensor.height, sensor.range, occluders, pts, blocks, terrain,
                                   h_min, lane_of, 1, s, nbins)
    return visible[0], occupied[0]
