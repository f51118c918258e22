"""Vehicle footprints: exact overlap of oriented rectangles (separating axis test). The
harness uses it as the collision signal and the planners to keep clear of observed vehicles."""

from __future__ import annotations

import numpy as np


def rectangle_corners(x, y, yaw, length, width) -> np.ndarray:
    """(N, 4, 2) corners of centre-based oriented rectangles (counter-clockwise)."""
    x, y, yaw, length, width = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (x, y, yaw, length, width))
    c, s = np.cos(yaw), np.sin(yaw)
    hl, hw = length / 2.0, width / 2.0
    local = np.array([[1, -1], [1, 1], [-1, 1], [-1, -1]], dtype=float)
    dx = local[None, :, 0] * hl[:, None]
    dy = local[None, :, 1] * hw[:, None]
    cx = x[:, None] + dx * c[:, None] - dy * s[:, None]
    cy = y[:, None] + dx * s[:, None] + dy * c[:, None]
    return np.stack([cx, cy], axis=-1)


def overlaps(ego_corners: np.ndarray, others: np.ndarray) -> np.ndarray:
    """Boolean (N,) whether the (4,2) ego rectangle overlaps each of the (N,4,2) rectangles.

    Rectangles that only touch along an edge or at a corner do not overlap.
    """
    if len(others) == 0:
        return np.zeros(0, dtype=bool)
    a = np.broadcast_to(ego_corners, others.shape)
    sep = np.zeros(len(others), dtype=bool)
    for rect in (a, others):
        for k in (0, 1):
            edge = rect[:, k + 1] - rect[:, k]
            axis = np.stack([-edge[:, 1], edge[:, 0]], axis=-1)
            pa = np.einsum("nkd,nd->nk", a, axis)
            pb = np.einsum("nkd,nd->nk", others, axis)
            sep |= (pa.max(1) <= pb.min(1)) | (pb.max(1) <= pa.min(1))
    return ~sep


def gaps(ego_corners: np.ndarray, others: np.ndarray) -> np.ndarray:
    """Euclidean distance between the ego rectangle and each rectangle (0 when overlapping)."""
    from shapely import polygons, distance

    if len(others) == 0:
        return np.zeros(0)
    ego = polygons(ego_corners)
    return np.asarray(distance(ego, polygons(others)), dtype=float)
