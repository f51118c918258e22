"""Ego-footprint-to-lane occupancy tables against exact shapely geometry."""

import numpy as np
import pytest
import shapely

from _game_fixtures import context
from occsim.game.kernels.occupancy import step_occupancy
from occsim.game.occupancy import footprint_polygon, lane_polygon, reference_interval


def _random_poses(ctx, rng, n):
    g = ctx.grid
    s = rng.uniform(0.0, ctx.route.length, n)
    l = rng.uniform(g.l0 + 0.1, g.l0 + g.n_l * g.dl - 0.1, n)
    psi = rng.uniform(-g.psi_max + 1e-6, g.psi_max - 1e-6, n)
    return s, l, psi


@pytest.mark.parametrize("scene", ["summit", "junction", "overtake"])
def test_table_contains_exact_footprint_extent(scene):
    """Soundness: wherever the exact footprint meets a lane, the table's interval contains the
    exact arc-length extent of the intersection (curved junction lanes included)."""
    ctx = context(scene)
    rng = np.random.default_rng(1)
    s, l, psi = _random_poses(ctx, rng, 300 if scene == "junction" else 200)
    feet = [footprint_polygon(ctx.route, s[q], l[q], psi[q], ctx.limits) for q in range(len(s))]
    checked = 0
    for k, lane in enumerate(ctx.graph.lanes):
        touching = shapely.intersects(lane_polygon(lane), feet)
        for q in np.nonzero(touching)[0]:
            exact = reference_interval(ctx.route, lane, s[q], l[q], psi[q], ctx.limits)
            if exact is None:
                continue
            got = ctx.tables.interval(k, s[q], l[q], psi[q])
            assert got is not None, (lane.id, s[q], l[q], psi[q])
            assert got[0] <= exact[0] + 1e-4 and got[1] >= exact[1] - 1e-4, (lane.id, exact, got)
            checked += 1
    assert checked > 150


def test_table_is_tight_for_lane_keeping():
    """An ego centred in its lane (psi = 0) covers its own lane over [s - L/2, s + L/2] up to
    the cell inflation, and leaves the oncoming lane untouched."""
    ctx = context("overtake")
    own, opp = ctx.graph.index("E0_0"), ctx.graph.index("-E0_0")
    r = float(ctx.tables.r_cell.max())
    assert r < 0.4
    for s in np.linspace(50, 1900, 25):
        lo, hi = ctx.tables.interval(own, s, 0.0, 0.0)
        assert s - 2.25 - r - 0.26 <= lo <= s - 2.25 + 1e-6
        assert s + 2.25 - 1e-6 <= hi <= s + 2.25 + r + 0.26
        assert ctx.tables.interval(opp, s, 0.0, 0.0) is None
        assert ctx.tables.present(own, s, 0.0, 0.0)
        assert not ctx.tables.present(opp, s, 0.0, 0.0)


@pytest.mark.parametrize("scene", ["junction", "overtake"])
def test_presence_and_certain_rear_are_certain(scene):
    """'Present' implies the exact footprint overlaps the lane with its centre within half
    the lane plus half the ego width; the certain lower bound bounds the exact rear from above."""
    ctx = context(scene)
    tab = ctx.tables
    rng = np.random.default_rng(2)
    s, l, psi = _random_poses(ctx, rng, 400)
    seen = 0
    for q in range(len(s)):
        i, j, p = ctx.grid.cell(s[q], l[q], psi[q])
        for k, lane in enumerate(ctx.graph.lanes):
            if not tab.present(k, s[q], l[q], psi[q]):
                continue
            seen += 1
            foot = footprint_polygon(ctx.route, s[q], l[q], psi[q], ctx.limits)
            assert foot.intersects(lane_polygon(lane))
            centre = ctx.route.path.position(s[q], l[q])
            assert shapely.LineString(lane.centre.xy).distance(shapely.Point(centre)) <= lane.width / 2 + ctx.limits.width / 2
            row = tab._row(k, i)
            exact = reference_interval(ctx.route, lane, s[q], l[q], psi[q], ctx.limits)
            if np.isfinite(tab.CERT[row, j, p]) and exact is not None:
                assert exact[0] <= tab.CERT[row, j, p] + 1e-4
    assert seen > 100


def test_range_query_equals_union_of_cells():
    """The sparse-table range query agrees with the brute-force union over the cells."""
    ctx = context("summit")
    tab, a = ctx.tables, ctx.arrays
    rng = np.random.default_rng(3)
    for _ in range(300):
        k = int(rng.integers(len(ctx.graph)))
        ia = int(rng.integers(0, ctx.grid.n_s - 40))
        ib = ia + int(rng.integers(0, 30))
        ja = int(rng.integers(0, ctx.grid.n_l - 3))
        jb = ja + int(rng.integers(0, 3))
        pa = int(rng.integers(0, ctx.grid.n_psi))
        pb = min(pa + int(rng.integers(0, 2)), ctx.grid.n_psi - 1)
        lo, hi, pres = step_occupancy(k, (ia, ib, ja, jb, pa, pb), a.LO, a.HI, a.PRES, a.off, a.i0, a.nw)
        blo, bhi, bpres = np.inf, -np.inf, True
        for i in range(ia, ib + 1):
            row = tab._row(k, i)
            if row is None:
                bpres = False
                continue
            blk = (slice(ja, jb + 1), slice(pa, pb + 1))
            blo = min(blo, float(tab.LO[0, row][blk].min()))
            bhi = max(bhi, float(tab.HI[0, row][blk].max()))
            bpres &= bool(tab.PRES[0, row][blk].all())
        assert lo == blo and hi == bhi and pres == bpres


def test_presence_holds_across_lane_joints():
    """The summit's lanes are straight in plan but have polyline vertices where the slope
    changes (250 m, the crest at 329.16 m, 408.32 m): an ego centred in its lane is certainly
    in it there too. (Presence used to be judged inside one segment only, so it lapsed for
    half a metre at each vertex and the follower rule with it: PlanSafe then rejected a 30 m/s
    ego whose full stop ends on a vertex, with a follower 100 m behind.)"""
    from _game_fixtures import shadows
    from occsim.game.closed_loop import plan_safe
    from occsim.game.ego import EgoState

    ctx = context("summit")
    own, opp = ctx.graph.index("E0_0"), ctx.graph.index("-E0_0")
    vertices = ctx.graph.lanes[own].centre.s[1:-1]
    assert len(vertices) == 3
    for s in np.arange(5.0, 650.0, 0.25):
        assert ctx.tables.present(own, float(s), 0.0, 0.0), s
        assert not ctx.tables.present(opp, float(s), 0.0, 0.0), s
    unsafe = []
    for s in np.arange(150.0, 420.0, 0.5):
        rear = s - 2.25 - 100.0 - 3.0
        sh = shadows(ctx, [("E0_0", rear, rear + 3.0, 30.0, False)])
        if not plan_safe(EgoState(s=float(s), l=0.0, v_lon=30.0, v_lat=0.0), sh, None, ctx):
            unsafe.append(float(s))
    assert unsafe == []


@pytest.mark.parametrize("scene", ["summit", "junction"])
def test_presence_near_lane_joints_is_certain(scene):
    """Soundness where presence is judged across a joint: at poses within 2 m of the lanes'
    interior vertices (the overtaking road has none), 'present' still implies the exact centre is within half the lane plus
    half the ego width of the centreline and the footprint overlaps the lane."""
    ctx = context(scene)
    tab, g = ctx.tables, ctx.grid
    rng = np.random.default_rng(4)
    seen = 0
    for k, lane in enumerate(ctx.graph.lanes):
        line = shapely.LineString(lane.centre.xy)
        for vx, vy in lane.centre.xy[1:-1]:
            s0, _ = ctx.route.path.project(np.array([vx, vy]))
            s = float(s0) + rng.uniform(-2.0, 2.0, 60)
            l = rng.uniform(g.l0 + 0.1, g.l0 + g.n_l * g.dl - 0.1, 60)
            psi = rng.uniform(-g.psi_max + 1e-6, g.psi_max - 1e-6, 60)
            for q in range(60):
                if not (0.0 <= s[q] <= ctx.route.length) or not tab.present(k, s[q], l[q], psi[q]):
                    continue
                seen += 1
                centre = ctx.route.path.position(s[q], l[q])
                assert line.distance(shapely.Point(centre)) <= lane.width / 2 + ctx.limits.width / 2
                foot = footprint_polygon(ctx.route, s[q], l[q], psi[q], ctx.limits)
                assert foot.intersects(lane_polygon(lane))
    assert seen > 20
