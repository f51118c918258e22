"""Visibility of target points from many sensor poses, and the visible runs per lane."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.perception.kernels.pose import one_pose


@njit(cache=True, error_model="numpy")
def visibility(poses, height, r, h_min, smp, occ, ter, nbins):
    """Visibility of sample points from K sensor poses (definition in ``occsim.perception.kernels``).

    Args:
        poses: (K, 3) sensor x, y and road elevation z [m]; height: eye height above the
            road [m]; r: range [m]; h_min: target height above the road [m].
        smp: the target points, their blocks and lanes (``SampleArrays``; L = ``n_lanes``).
        occ: the occluders (``OccluderArrays``); ter: the terrain (``TerrainArrays``).
        nbins: number of angular bins.

    Returns:
        visible (K, N), occupied (K, N), the visible intervals (M, 2) [m] pose by pose and
        lane by lane, and their offsets (K L + 1,): pose k, lane l owns rows
        ioff[k L + l]:ioff[k L + l + 1].
    """
    n = smp.pts.shape[0]
    visible = np.zeros((poses.shape[0], n), dtype=np.bool_)
    occupied = np.zeros((poses.shape[0], n), dtype=np.bool_)
    active = np.zeros((poses.shape[0], smp.blocks.shape[0]), dtype=np.bool_)
    for k in range(poses.shape[0]):
        one_pose(poses[k, 0], poses[k, 1], poses[k, 2] + height, r, h_min, smp, occ, ter, nbins,
                 visible[k], occupied[k], active[k])
    ivl, ioff = _runs(visible, smp.s, smp.lane_of, smp.n_lanes, active, smp.block_size)
    return visible, occupied, ivl, ioff


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _runs(visible, s, lane_of, n_lanes, active, block_size):
    """Per pose and lane, [s_i, s_j] of every maximal run of consecutive visible samples;
    inactive blocks hold no visible sample, so only active ones are scanned."""
    n_pose, n = visible.shape
    m_max = n_pose
    for k in range(n_pose):
        for blk in range(active.shape[1]):
            if active[k, blk]:
                m_max += block_size  # one-sample lanes can start a run at every sample
    buf = np.empty((m_max, 2))
    ioff = np.zeros(n_pose * n_lanes + 1, dtype=np.int64)
    m = 0
    for k in range(n_pose):
        v = visible[k]
        for blk in range(active.shape[1]):
            if not active[k, blk]:
                continue
            for i in range(blk * block_size, min(n, (blk + 1) * block_size)):
                if not v[i]:
                    continue
                if i == 0 or not v[i - 1] or lane_of[i - 1] != lane_of[i]:
                    buf[m, 0] = s[i]
                    ioff[k * n_lanes + lane_of[i] + 1] += 1
                if i + 1 == n or not v[i + 1] or lane_of[i + 1] != lane_of[i]:
                    buf[m, 1] = s[i]
                    m += 1
    for q in range(n_pose * n_lanes):
        ioff[q + 1] += ioff[q]
    out = np.empty((m, 2))
    for q in range(m):
        out[q, 0] = buf[q, 0]
        out[q, 1] = buf[q, 1]
    return out, ioff
