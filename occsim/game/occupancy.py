"""Ego footprint -> lane occupancy: for every lane of interest, the interval of lane arc length
that the ego's footprint may touch, tabulated over an (s, l, heading deviation) grid of the
route so that the danger kernel does a lookup instead of geometry.

What "touch" means. A lane is the union of its cross-sections (segments of the lane's width
perpendicular to its centreline) plus a disc of half the width at each turning vertex (a round
join). A hidden vehicle whose body spans lane arc lengths [a, b] occupies the cross-sections
in [a, b] (any vehicle no wider than its lane and aligned with it lies inside them on a
straight lane). The ego footprint is the rectangle centred at ``path.position(s, l)`` with
heading ``path.heading(s) + psi``, ``psi = atan2(v_lat, v_lon)``.

Soundness of a table cell. For the cell's reference pose (cell centre, bin centre heading)
every footprint of the cell lies within ``r = r_trans + 2 rho sin((dtheta + psi_half)/2)`` of
the reference rectangle R (``r_trans``: largest centre displacement over the cell, exact
because positions are piecewise affine in (s, l); ``dtheta``: largest path heading change over
the cell; ``rho``: half diagonal). A cross-section at segment coordinate u meeting such a
footprint therefore has a point within r of R: that point of R has |w| <= W/2 + r and u-coordinate
within r of u. Hence u lies in [min u, max u] of R clipped to the slab |w| <= W/2 + r, widened
by r, and intersected with the segment's span: the table stores the hull of these intervals
over the lane's segments (plus the join discs tested at distance W/2 + r). The hull may be
larger than the true set, never smaller.

Also stored: *certain presence* (every pose's centre lies within W/2 + W_ego/2 - margin of the
lane's centreline, and clear of its two flat end caps: the follower trigger, see danger.py;
the distance is to the whole polyline, so presence carries across the lane's joints) and the
smallest arc length certainly covered (from R eroded by r, which lies inside every footprint
of the cell), an upper bound of the ego's rear on that lane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.ego import EgoLimits
from occsim.game.kernels.occupancy import occupancy_base_kernel
from occsim.game.route_grid import RouteGrid, cell_pieces
from occsim.road.lane_graph import LaneGraph
from occsim.road.lanes import runs_on
from occsim.road.route import Route


@dataclass(frozen=True, eq=False)
class OccupancyTables:
    """Occupancy of each lane of interest by the ego, per route grid cell.

    Rows are stored per lane over the window of s-cells where the lane can be touched; level p
    of LO/HI/PRES holds the union over 2**p consecutive cells (a sparse table for range queries).

    Attributes:
        grid: the route grid.
        lane_ids: lanes in LaneGraph index order.
        LO: (P, rows, n_l, n_psi) lowest touched lane arc length [m] (+inf: untouched).
        HI: (P, rows, n_l, n_psi) highest touched lane arc length [m] (-inf: untouched).
        PRES: (P, rows, n_l, n_psi) 1 where the ego is certainly in the lane.
        CERT: (rows, n_l, n_psi) lowest lane arc length the ego certainly covers [m].
        off: (K,) first row of each lane.
        i0: (K,) first s-cell of each lane's window.
        nw: (K,) window length in cells (0: the ego never touches the lane).
        r_cell: (n_s, n_l, n_psi) inflation radius used per cell [m].
    """

    grid: RouteGrid
    lane_ids: tuple[str, ...]
    LO: np.ndarray
    HI: np.ndarray
    PRES: np.ndarray
    CERT: np.ndarray
    off: np.ndarray
    i0: np.ndarray
    nw: np.ndarray
    r_cell: np.ndarray

    def _row(self, k: int, i: int) -> int | None:
        if self.nw[k] == 0 or not (self.i0[k] <= i < self.i0[k] + self.nw[k]):
            return None
        return int(self.off[k] + i - self.i0[k])

    def interval(self, k: int, s: float, l: float, psi: float = 0.0) -> tuple[float, float] | None:
        """Lane-k arc-length interval the ego at (s, l, psi) may touch, or None."""
        i, j, p = self.grid.cell(s, l, psi)
        row = self._row(k, i)
        if row is None or self.LO[0, row, j, p] > self.HI[0, row, j, p]:
            return None
        return float(self.LO[0, row, j, p]), float(self.HI[0, row, j, p])

    def present(self, k: int, s: float, l: float, psi: float = 0.0) -> bool:
        """True when the ego at this pose is certainly in lane k."""
        i, j, p = self.grid.cell(s, l, psi)
        row = self._row(k, i)
        return row is not None and bool(self.PRES[0, row, j, p])


def _lane_segments(graph: LaneGraph):
    seg = {n: [] for n in ("lane", "x", "y", "tx", "ty", "len", "s", "hw")}
    jv = {n: [] for n in ("lane", "x", "y", "s", "hw")}
    for k, lane in enumerate(graph.lanes):
        xy = lane.centre.xy
        d = np.diff(xy, axis=0)
        ln = np.hypot(d[:, 0], d[:, 1])
        t = d / ln[:, None]
        seg["lane"].append(np.full(len(ln), k))
        seg["x"].append(xy[:-1, 0])
        seg["y"].append(xy[:-1, 1])
        seg["tx"].append(t[:, 0])
        seg["ty"].append(t[:, 1])
        seg["len"].append(ln)
        seg["s"].append(lane.centre.s[:-1])
        seg["hw"].append(np.full(len(ln), lane.width / 2))
        if len(ln) > 1:
            turn = np.abs(np.angle(np.exp(1j * (np.arctan2(t[1:, 1], t[1:, 0]) - np.arctan2(t[:-1, 1], t[:-1, 0])))))
            sel = np.nonzero(turn > 1e-6)[0] + 1
            jv["lane"].append(np.full(len(sel), k))
            jv["x"].append(xy[sel, 0])
            jv["y"].append(xy[sel, 1])
            jv["s"].append(lane.centre.s[sel])
            jv["hw"].append(np.full(len(sel), lane.width / 2))
    out_seg = {k: np.concatenate(v) if v else np.zeros(0) for k, v in seg.items()}
    out_jv = {k: np.concatenate(v) if v else np.zeros(0) for k, v in jv.items()}
    out_seg["lane"] = out_seg["lane"].astype(np.int64)
    out_jv["lane"] = out_jv["lane"].astype(np.int64)
    return out_seg, out_jv


def run_ends(graph: LaneGraph) -> tuple[np.ndarray, np.ndarray]:
    """(open start, open end) per lane of the graph (uint8): 1 where the lane continues from,
    or into, another lane of the graph as one physical lane (``lanes.runs_on``)."""
    start = np.zeros(len(graph), dtype=np.uint8)
    end = np.zeros(len(graph), dtype=np.uint8)
    for k, lane in enumerate(graph.lanes):
        for j in graph.successors[k]:
            if runs_on(lane, graph.lanes[j]):
                end[k] = 1
                start[j] = 1
    return start, end


def body_margins(graph: LaneGraph, design_length: float = 5.0, design_width: float = 2.0) -> np.ndarray:
    """(K,) how far [m] a rectangular vehicle (design size) following a curved lane reaches
    beyond the lane section of its nominal arc-length span: (L/2)(W/2) times the lane's largest
    curvature (turning angle per metre at its polyline vertices); 0 on straight lanes."""
    out = np.zeros(len(graph))
    for k, lane in enumerate(graph.lanes):
        out[k] = 0.5 * design_length * 0.5 * design_width * lane.centre.max_curvature()
    return out


def build_occupancy_tables(route: Route, graph: LaneGraph, grid: RouteGrid, limits: EgoLimits,
                           *, max_cells_per_query: int = 16, presence_margin: float = 0.1,
                           design_length: float = 5.0, design_width: float = 2.0) -> OccupancyTables:
    """Tabulate the occupancy of every lane of ``graph`` by the ego over ``grid``.

    Curved lanes get their intervals widened by ``body_margins`` so that rectangular vehicles
    of the design size (not only lane sections) are covered."""
    cell, cx, cy, hd, r_trans = cell_pieces(route, grid)
    hl, hw = limits.length / 2, limits.width / 2
    rho = float(np.hypot(hl, hw))
    psi_half = grid.psi_max / grid.n_psi
    r_piece = r_trans[:, :, None] + 2 * rho * np.sin(psi_half / 2) + np.zeros(grid.n_psi)[None, None, :]
    seg, jv = _lane_segments(graph)
    nk = len(graph)
    shape = (nk, len(cell), grid.n_l, grid.n_psi)
    plo = np.full(shape, np.inf, dtype=np.float32)
    phi = np.full(shape, -np.inf, dtype=np.float32)
    ppres = np.zeros(shape, dtype=np.uint8)
    pcert = np.full(shape, np.inf, dtype=np.float32)
    occupancy_base_kernel((cx, cy, hd, r_piece, r_trans, grid.psi_centres()), (hl, hw, presence_margin),
                          tuple(seg[n] for n in ("lane", "x", "y", "tx", "ty", "len", "s", "hw")),
                          tuple(jv[n] for n in ("lane", "x", "y", "s", "hw")), run_ends(graph),
                          (plo, phi, ppres, pcert))
    # a cell is the union of its pieces: touched where any piece is, present and certainly
    # covering only what every piece is / covers
    cshape = (nk, grid.n_s, grid.n_l, grid.n_psi)
    lo = np.full(cshape, np.inf, dtype=np.float32)
    hi = np.full(cshape, -np.inf, dtype=np.float32)
    pres = np.ones(cshape, dtype=np.uint8)
    cert = np.full(cshape, -np.inf, dtype=np.float32)
    np.minimum.at(lo, (slice(None), cell), plo)
    np.maximum.at(hi, (slice(None), cell), phi)
    np.minimum.at(pres, (slice(None), cell), ppres)
    np.maximum.at(cert, (slice(None), cell), pcert)
    cert[np.isneginf(cert)] = np.inf
    r_cell = np.zeros((grid.n_s, grid.n_l, grid.n_psi))
    np.maximum.at(r_cell, cell, r_piece)
    margin = body_margins(graph, design_length, design_width)
    lo -= margin[:, None, None, None].astype(np.float32)
    hi += margin[:, None, None, None].astype(np.float32)
    levels = max(1, int(np.ceil(np.log2(max_cells_per_query))))
    off = np.zeros(nk, dtype=np.int64)
    i0 = np.zeros(nk, dtype=np.int64)
    nw = np.zeros(nk, dtype=np.int64)
    rows: dict[int, tuple] = {}
    row = 0
    for k in range(nk):
        touched = np.nonzero((lo[k] <= hi[k]).any(axis=(1, 2)))[0]
        off[k] = row
        if touched.size == 0:
            continue
        a, b = int(touched[0]), int(touched[-1]) + 1
        i0[k], nw[k] = a, b - a
        rows[k] = (lo[k, a:b], hi[k, a:b], pres[k, a:b], cert[k, a:b])
        row += b - a
    total = max(row, 1)
    LO = np.full((levels, total, grid.n_l, grid.n_psi), np.inf, dtype=np.float32)
    HI = np.full((levels, total, grid.n_l, grid.n_psi), -np.inf, dtype=np.float32)
    PRES = np.zeros((levels, total, grid.n_l, grid.n_psi), dtype=np.uint8)
    CERT = np.full((total, grid.n_l, grid.n_psi), np.inf, dtype=np.float32)
    for k in range(nk):
        if nw[k] == 0:
            continue
        a, n = int(off[k]), int(nw[k])
        LO[0, a:a + n], HI[0, a:a + n], PRES[0, a:a + n], CERT[a:a + n] = rows[k]
        for p in range(1, levels):
            h = 1 << (p - 1)
            for arr, op, pad in ((LO, np.minimum, np.inf), (HI, np.maximum, -np.inf), (PRES, np.minimum, 0)):
                prev = arr[p - 1, a:a + n]
                shifted = np.full_like(prev, pad)
                shifted[:n - h] = prev[h:] if n > h else shifted[:0]
                arr[p, a:a + n] = op(prev, shifted)
    for arr in (LO, HI, PRES, CERT, off, i0, nw, r_cell):
        arr.setflags(write=False)
    return OccupancyTables(grid=grid, lane_ids=graph.lane_ids, LO=LO, HI=HI, PRES=PRES, CERT=CERT,
                           off=off, i0=i0, nw=nw, r_cell=r_cell)


def footprint_polygon(route: Route, s: float, l: float, psi: float, limits: EgoLimits):
    """The ego footprint (shapely Polygon) at Frenet pose (s, l, psi)."""
    from shapely.geometry import Polygon

    x, y = route.path.position(s, l)
    h = float(route.path.heading(s)) + psi
    c, sn = np.cos(h), np.sin(h)
    hl, hw = limits.length / 2, limits.width / 2
    pts = [(x + a * hl * c - b * hw * sn, y + a * hl * sn + b * hw * c)
           for a, b in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    return Polygon(pts)


def lane_polygon(lane):
    """The lane region: its centreline buffered by half its width, flat caps, round joins."""
    from shapely.geometry import LineString

    return LineString(lane.centre.xy).buffer(lane.width / 2, cap_style="flat", join_style="round")


def reference_interval(route: Route, lane, s: float, l: float, psi: float,
                       limits: EgoLimits, spacing: float = 0.02) -> tuple[float, float] | None:
    """Exact (shapely) lane arc-length extent of footprint ∩ lane region at one pose, or None.

    Arc lengths are those of the nearest centreline point of the intersection's boundary,
    densified to ``spacing`` metres (the extremes of that projection lie on the boundary).
    """
    import shapely
    from shapely.geometry import LineString

    inter = footprint_polygon(route, s, l, psi, limits).intersection(lane_polygon(lane))
    if inter.is_empty or inter.area < 1e-9:
        return None
    pts = shapely.points(shapely.get_coordinates(shapely.segmentize(inter.boundary, spacing)))
    sig = shapely.line_locate_point(LineString(lane.centre.xy), pts)
    return float(sig.min()), float(sig.max())
