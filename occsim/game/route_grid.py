"""The route grid: a regular grid over ego poses along the route, (s, l, heading deviation),
and the geometry of its cells (reference poses, the largest centre displacement and path
heading change over a cell) that makes a table lookup a sound stand-in for the footprint of
any pose in the cell. The occupancy tables (``occupancy``) and the Ω table (``safe_set``) are
built on it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.ego import EgoLimits
from occsim.road.route import Route


@dataclass(frozen=True)
class RouteGrid:
    """A regular grid over ego poses on the route.

    Attributes:
        s0: path arc length of the first cell's lower edge [m].
        ds: cell size along the path [m].
        n_s: number of cells along the path.
        l0: lateral offset of the first cell's lower edge [m].
        dl: cell size across the path [m].
        n_l: number of cells across the path.
        psi_max: largest heading deviation from the path covered by the tables [rad].
        n_psi: number of heading-deviation bins over [-psi_max, psi_max].
    """

    s0: float
    ds: float
    n_s: int
    l0: float
    dl: float
    n_l: int
    psi_max: float
    n_psi: int

    @staticmethod
    def for_route(route: Route, l_lo: float, l_hi: float, *, ds: float = 0.25, dl: float = 0.25,
                  psi_max: float = 0.25, n_psi: int = 3, pad: float = 10.0) -> "RouteGrid":
        """Cover the route (plus ``pad`` metres at both ends) and lateral centres [l_lo, l_hi]."""
        s0 = -pad
        n_s = int(np.ceil((route.length + 2 * pad) / ds))
        l0 = float(np.floor(l_lo / dl) * dl)
        n_l = int(np.ceil((l_hi - l0) / dl))
        return RouteGrid(s0=s0, ds=ds, n_s=n_s, l0=l0, dl=dl, n_l=n_l, psi_max=psi_max, n_psi=n_psi)

    def s_centres(self) -> np.ndarray:
        return self.s0 + (np.arange(self.n_s) + 0.5) * self.ds

    def l_centres(self) -> np.ndarray:
        return self.l0 + (np.arange(self.n_l) + 0.5) * self.dl

    def psi_centres(self) -> np.ndarray:
        w = 2 * self.psi_max / self.n_psi
        return -self.psi_max + (np.arange(self.n_psi) + 0.5) * w

    def cell(self, s: float, l: float, psi: float = 0.0) -> tuple[int, int, int]:
        """Indices of the cell holding the pose; ValueError outside the grid."""
        i = int(np.floor((s - self.s0) / self.ds))
        j = int(np.floor((l - self.l0) / self.dl))
        if not (0 <= i < self.n_s and 0 <= j < self.n_l) or abs(psi) > self.psi_max:
            raise ValueError(f"pose (s={s}, l={l}, psi={psi}) is outside the route grid")
        k = min(int(np.floor((psi + self.psi_max) / (2 * self.psi_max / self.n_psi))), self.n_psi - 1)
        return i, j, k

    def as_vector(self) -> np.ndarray:
        return np.array([self.s0, self.ds, self.l0, self.dl, self.psi_max,
                         self.n_s, self.n_l, self.n_psi], dtype=np.float64)


def cell_pieces(route: Route, grid: RouteGrid):
    """Split every s-cell at the path's vertices into pieces of one path segment each.

    Returns (cell index (P,), reference centres cx, cy (P, n_l), heading (P,), centre
    displacement bound r_trans (P, n_l)). Within a piece the heading is constant and
    positions are affine in (s, l), so the bound is exact and no heading term is needed.
    """
    path = route.path
    edges = grid.s0 + np.arange(grid.n_s + 1) * grid.ds
    cuts = np.union1d(edges, path.s[1:-1][(path.s[1:-1] > edges[0]) & (path.s[1:-1] < edges[-1])])
    a, b = cuts[:-1], cuts[1:]
    keep = b - a > 1e-9
    a, b = a[keep], b[keep]
    cell = np.minimum(np.floor((0.5 * (a + b) - grid.s0) / grid.ds).astype(int), grid.n_s - 1)
    mid = 0.5 * (a + b)
    lc = grid.l_centres()
    pos = path.position(mid[:, None], lc[None, :])
    hd = path.heading(mid)
    eps = 1e-9
    r_trans = np.zeros((len(a), grid.n_l))
    for s_end in (a + eps, b - eps):
        for dl_sign in (-0.5, 0.5):
            p = path.position(s_end[:, None], (lc + dl_sign * grid.dl)[None, :])
            r_trans = np.maximum(r_trans, np.hypot(p[..., 0] - pos[..., 0], p[..., 1] - pos[..., 1]))
    return cell, pos[..., 0].copy(), pos[..., 1].copy(), hd, r_trans


def cell_inflation(route: Route, grid: RouteGrid, limits: EgoLimits):
    """Reference poses of the cells and their inflation radii.

    Returns (cx, cy) (n_s, n_l) centre positions, (n_s,) reference path headings,
    (n_s, n_l) centre displacement bound r_trans and (n_s,) path heading change dtheta.
    """
    path = route.path
    sc = grid.s_centres()
    lc = grid.l_centres()
    pos = path.position(sc[:, None], lc[None, :])
    hd = path.heading(sc)
    eps = 1e-7
    edges = grid.s0 + np.arange(grid.n_s + 1) * grid.ds
    l_edges = grid.l0 + np.array([np.arange(grid.n_l), np.arange(grid.n_l) + 1]) * grid.dl  # (2, n_l)
    # candidate arc lengths: both cell ends (from inside) and both sides of each path vertex
    cand_s = [edges[:-1] + eps, edges[1:] - eps]
    cand_i = [np.arange(grid.n_s), np.arange(grid.n_s)]
    vs = path.s[1:-1]
    vi = np.floor((vs - grid.s0) / grid.ds).astype(int)
    keep = (vi >= 0) & (vi < grid.n_s)
    for sign in (-1.0, 1.0):
        cand_s.append(vs[keep] + sign * eps)
        cand_i.append(vi[keep])
    cs = np.concatenate(cand_s)
    ci = np.concatenate(cand_i)
    r_trans = np.zeros((grid.n_s, grid.n_l))
    dtheta = np.zeros(grid.n_s)
    dh = np.abs(np.angle(np.exp(1j * (path.heading(cs) - hd[ci]))))
    np.maximum.at(dtheta, ci, dh)
    for e in range(2):
        p = path.position(cs[:, None], l_edges[e][None, :])        # (C, n_l, 2)
        d = np.hypot(p[..., 0] - pos[ci, :, 0], p[..., 1] - pos[ci, :, 1])
        np.maximum.at(r_trans, ci, d)
    return pos[..., 0].copy(), pos[..., 1].copy(), hd, r_trans, dtheta
