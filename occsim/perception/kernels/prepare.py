"""Per-pose preparation of the polygons: what every sight line from one sensor position
reuses (vertex offsets from the sensor, edge sides, front chains, terrain plane heights),
and each polygon's angular extent and distance for the culling."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.perception.kernels.culling import extent, front_chain, near_limit2
from occsim.perception.kernels.layout import PLANE_A, PLANE_B, PLANE_C, PLANE_ZMAX
from occsim.perception.kernels.predicates import in_closed_polygon, orient


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def prepare_occluders(sx, sy, r_cull, occ, nbins, b0, b1, dlim2):
    """Per-call data of the occluders ``occ`` (``OccluderArrays``); fills their rows of b0,
    b1, dlim2."""
    oxy, ooff, oconvex = occ.xy, occ.off, occ.convex
    n_occ = ooff.shape[0] - 1
    esign = np.empty(oxy.shape[0], dtype=np.int64)
    chain = np.empty(oxy.shape[0] + n_occ, dtype=np.int64)
    coff = np.zeros(n_occ + 1, dtype=np.int64)
    ux = np.empty(oxy.shape[0])
    uy = np.empty(oxy.shape[0])
    for i in range(oxy.shape[0]):
        ux[i] = oxy[i, 0] - sx
        uy[i] = oxy[i, 1] - sy
    sensor_blocked = False
    c = 0
    for k in range(n_occ):
        a, b = ooff[k], ooff[k + 1]
        for i in range(a, b):
            j = i + 1 if i + 1 < b else a
            esign[i] = orient(oxy[i, 0], oxy[i, 1], oxy[j, 0], oxy[j, 1], sx, sy)
        if in_closed_polygon(sx, sy, oxy, a, b):
            sensor_blocked = True
        elif oconvex[k]:
            c = front_chain(esign, a, b, chain, c)
        coff[k + 1] = c
        lo, hi, dmin = extent(ux, uy, a, b, nbins)
        if dmin <= r_cull:
            b0[k], b1[k] = lo, hi
            dlim2[k] = near_limit2(dmin)
    return ux, uy, esign, chain, coff, sensor_blocked


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def prepare_terrain(sx, sy, eye_z, zmin, r_cull, ter, nbins, b0, b1, dlim2, base):
    """Per-call data of the terrain primitives ``ter`` (``TerrainArrays``); fills rows base..
    of b0, b1, dlim2.

    Returns m0 (sight-line height above each plane at the eye [m]) and g0 (per edge,
    cross(edge, s - start vertex), >= 0 when the sensor is on the primitive's side).
    """
    txy, toff, tplane = ter.xy, ter.off, ter.plane
    n_ter = toff.shape[0] - 1
    tux = np.empty(txy.shape[0])
    tuy = np.empty(txy.shape[0])
    for i in range(txy.shape[0]):
        tux[i] = txy[i, 0] - sx
        tuy[i] = txy[i, 1] - sy
    g0 = np.empty(txy.shape[0])
    m0 = np.zeros(n_ter)
    for k in range(n_ter):
        a, b = toff[k], toff[k + 1]
        if tplane[k, PLANE_ZMAX] < zmin:
            continue  # every sight line stays above it
        m0[k] = eye_z - (tplane[k, PLANE_A] + tplane[k, PLANE_B] * sx + tplane[k, PLANE_C] * sy)
        for i in range(a, b):
            j = i + 1 if i + 1 < b else a
            g0[i] = (txy[j, 0] - txy[i, 0]) * (sy - txy[i, 1]) - (txy[j, 1] - txy[i, 1]) * (sx - txy[i, 0])
        lo, hi, dmin = extent(tux, tuy, a, b, nbins)
        if dmin <= r_cull:
            b0[base + k], b1[base + k] = lo, hi
            dlim2[base + k] = near_limit2(dmin)
    return m0, g0
