"""What one sensor pose clears of the sampled lanes, in one call: the per-point tests of
``pose.one_pose``, then the maximal runs of samples that are visible or occupied, lane by
lane, as closed intervals of lane arc length (what ``LaneVisibility``'s
``visible | occupied`` gives when turned into runs; the tracker's and a planner node's
"cleared" space)."""

from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.experimental import structref

from occsim.perception.kernels.layout import SampleArrays, TerrainArrays
from occsim.perception.kernels.pose import one_pose

# The samples, the terrain and the sensor's constants of a planning context, built once, as
# one StructRef: a call then unboxes one pointer instead of two tuples of arrays.
CLEARING_FIELDS = (
    "pts",  # (N, 3) sample points on the road [m]
    "blocks",  # (B, 4) boxes of runs of ``block_size`` consecutive samples [m]
    "block_size",  # samples per block
    "lane_of",  # (N,) lane index of each sample (samples grouped by lane, in order)
    "n_lanes",  # number of lanes L
    "s",  # (N,) lane arc length of each sample [m]
    "txy", "toff", "tplane",  # the terrain (``TerrainArrays`` fields xy, off, plane)
    "height",  # [m] eye height above the road
    "range",  # [m] horizontal range
    "h_min",  # [m] target height above the road
    "nbins",  # angular bins of the culling
)


@structref.register
class ClearingArraysType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class ClearingArrays(structref.StructRefProxy):
    """Samples, terrain and sensor constants as one kernel argument (fields:
    ``CLEARING_FIELDS``)."""


structref.define_proxy(ClearingArrays, ClearingArraysType, list(CLEARING_FIELDS))


@njit(cache=True, error_model="numpy")
def cleared_runs(sx, sy, sz, m, occ):
    """The cleared runs seen from a sensor at (sx, sy) [m] over road elevation ``sz`` [m].

    Args:
        m: samples, terrain and sensor constants (``ClearingArrays``).
        occ: the occluders (``OccluderArrays``).

    Returns:
        off (L+1,) int64, lo (M,), hi (M,) [m]: lane ``j`` owns runs ``off[j]:off[j+1]``,
        each ``[s_i, s_j]`` of a maximal run of consecutive visible-or-occupied samples of
        that lane (a lone one gives ``[s_i, s_i]``), in sample order.
    """
    smp = SampleArrays(m.pts, m.blocks, m.block_size, m.lane_of, m.n_lanes, m.s)
    ter = TerrainArrays(m.txy, m.toff, m.tplane)
    n = m.pts.shape[0]
    visible = np.zeros(n, dtype=np.bool_)
    occupied = np.zeros(n, dtype=np.bool_)
    active = np.zeros(m.blocks.shape[0], dtype=np.bool_)
    one_pose(sx, sy, sz + m.height, m.range, m.h_min, smp, occ, ter, m.nbins, visible, occupied, active)
    return _cleared_runs(visible, occupied, active, m.s, m.lane_of, m.n_lanes, m.block_size)


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _cleared_runs(visible, occupied, active, s, lane_of, n_lanes, block_size):
    """Runs of ``visible | occupied`` per lane; samples of inactive blocks are neither, so
    only active blocks are scanned (a run may cross from one active block into the next)."""
    n = visible.shape[0]
    m_max = 0
    for blk in range(active.shape[0]):
        if active[blk]:
            m_max += block_size
    lo = np.empty(m_max)
    hi = np.empty(m_max)
    off = np.zeros(n_lanes + 1, dtype=np.int64)
    m = 0
    for blk in range(active.shape[0]):
        if not active[blk]:
            continue
        for i in range(blk * block_size, min(n, (blk + 1) * block_size)):
            if not (visible[i] or occupied[i]):
                continue
            if i == 0 or not (visible[i - 1] or occupied[i - 1]) or lane_of[i - 1] != lane_of[i]:
                lo[m] = s[i]
                off[lane_of[i] + 1] += 1
            if i + 1 == n or not (visible[i + 1] or occupied[i + 1]) or lane_of[i + 1] != lane_of[i]:
                hi[m] = s[i]
                m += 1
    for j in range(n_lanes):
        off[j + 1] += off[j]
    out_lo = np.empty(m)
    out_hi = np.empty(m)
    for q in range(m):
        out_lo[q] = lo[q]
        out_hi[q] = hi[q]
    return off, out_lo, out_hi
