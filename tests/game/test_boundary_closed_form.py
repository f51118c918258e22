"""PlanSafe's accept/reject boundary against hand-derived ones, on geometries simple enough
to solve: a stopped car hidden beyond the summit's crest, a car crossing a right-angle
junction (the four-way example's network) in front of an ego that must drive on, and an
oncoming car on the straight road of the overtaking family while the ego returns to its lane.

Each case sweeps the gap D between the ego and the shadow's near edge through the derived
boundary in 5 cm steps and asserts that PlanSafe rejects every gap below it and accepts every
gap from the boundary plus a stated tolerance (the occupancy tables' inflation) on. Where the
game's step bound (a pursuer's front during a 0.1 s step lies between where braking puts it at
the step's start and full acceleration at its end, docs/DESIGN.md §1.7) is looser than
continuous time, two boundaries are derived: the continuous one, D_true, which any sound check
must respect, and the step bound D_step >= D_true, which this design must meet within the
tolerance. The tolerance is far smaller than what a 10 % error in the pursuer's acceleration or
a 5 % error in its top speed moves the boundary by (``tools/mutate_bounds.py``)."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pytest

from _game_fixtures import PathBank, context, simulate_pursuit
from occsim.game.closed_loop import plan_safe
from occsim.game.danger import rollout_danger
from occsim.game.context import GameContext
from occsim.game.ego import EgoState
from occsim.game.manoeuvres import Longitudinal, RolloutStatus, roll_out
from occsim.hidden.shadows import ShadowArrays
from occsim.road.lane_graph import LaneGraph
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network

from pathlib import Path

FOUR_WAY = Path(__file__).resolve().parents[2] / "examples" / "four_way" / "four_way.net.xml"
STEP = 0.05            # sweep step of the gap [m]
INFLATION = 0.5        # the occupancy tables' inflation along a lane [m] (measured: 0.496 here)
A, D, DT = 4.0, 8.0, 0.1


def _dmax(v, t, V, a=A):
    """Distance covered in t from speed v accelerating at a up to V [m]."""
    if v >= V:
        return v * t
    t1 = (V - v) / a
    return v * t + 0.5 * a * t * t if t <= t1 else v * t1 + 0.5 * a * t1 * t1 + V * (t - t1)


def _one_shadow(ctx, lane: str, lo: float, hi: float, v_hi: float) -> ShadowArrays:
    return ShadowArrays(lane=np.array([ctx.graph.index(lane)], dtype=np.int64), lo=np.array([lo]),
                        hi=np.array([hi]), v_hi=np.array([v_hi]), open_rear=np.array([False]))


def _sweep(accepts, boundary: float, tol: float):
    """Gaps from boundary - 1.5 m to boundary + tol + 1.5 m: (gaps, verdicts)."""
    gaps = np.arange(boundary - 1.5, boundary + tol + 1.5, STEP)
    return gaps, np.array([accepts(g) for g in gaps])


# ------------------------------------------------------------------ a stopped car beyond the crest

@pytest.mark.parametrize("v", [10.0, 20.0, 30.0])
@pytest.mark.parametrize("v_hi", [0.0, 15.0, 30.0])
def test_stopped_car_beyond_the_crest(v, v_hi):
    """The summit's road, a hidden car ahead in the ego's lane with its rear anywhere from the
    shadow's rear end (gap D ahead of the ego's front bumper) to the lane's end, at any speed
    up to v_hi. Its worst state is standing at the rear end (a moving one may brake at d_max
    and stops further on); the ego's only answer is to stop (one lane each way: a swerve would
    end on the oncoming lane, outside Ω) and its hardest braking is 8 m/s^2, so it stops within
    v^2 / 16 m: the boundary is D* = v^2 / 16, the same for every v_hi, and braking to a stop is
    exact in the steps (no step slack). PlanSafe must reject every D < D* and accept every
    D >= D* + 0.5 m (the tables' inflation)."""
    ctx = context("summit")
    crest = 329.16      # the profile's top vertex (10 m up), route s
    boundary = v * v / (2 * D)
    s = crest + 10.0 - boundary - ctx.limits.length / 2   # the car's rear ~10 m beyond the crest at the boundary

    def accepts(gap):
        lo = s + ctx.limits.length / 2 + gap
        return plan_safe(EgoState(s, 0.0, v), _one_shadow(ctx, "E0_0", lo, 658.0, v_hi), None, ctx)

    gaps, ok = _sweep(accepts, boundary, INFLATION)
    assert not ok[gaps < boundary].any(), gaps[ok & (gaps < boundary)]
    assert ok[gaps >= boundary + INFLATION + 1e-9].all()


# ------------------------------------------------------------------ a car crossing a right-angle junction

@lru_cache(maxsize=None)
def _four_way() -> GameContext:
    """The four-way example's network (square arms, one 3.5 m lane each way at 13.89 m/s, the
    junction centred at the origin), the ego going straight north (route S2J, J2N: the junction
    area spans s = 142.5-157.5 m, x = 1.75), and one crossing lane of interest: E2J_0 into the
    junction's straight lane :J_4_0 westbound at y = 1.75 and on to J2W_0 (no turns, so the
    crossing car has one way)."""
    net = load_network(FOUR_WAY)
    route = build_route(net, ["S2J", "J2N"])
    graph = LaneGraph.from_lanes(net, list(route.lane_ids) + ["E2J_0", ":J_4_0", "J2W_0"])
    return GameContext.build(net, route, graph)


def _crossing_boundaries(s0: float, v_hi: float, V: float):
    """(D_true, D_step) for the ego at rest at s0 inside the junction. The ego's footprint is
    4.5 x 1.8 m; the crossing lane's strip covers route s in [150, 153.5]. At rest beyond the
    creep line it is outside Ω, so it must drive on: every rollout but full acceleration
    (4 m/s^2) stays where it is, and s(t) = s0 + 2 t^2; its rear leaves the strip at
    T = sqrt((153.5 + 2.25 - s0) / 2). On the crossing car's way (E2J_0, 142.5 m, then :J_4_0
    with x = 7.5 - arc length), the ego covers x in [0.85, 2.65], so the car's front touches it
    from path coordinate P = 142.5 + 7.5 - 2.65 = 147.35 m on. A car with its front at f0 and
    speed at most v_hi can be there before T iff P - f0 <= dmax(v_hi, T) (slower states of the
    box can brake and linger, so if the fastest arrives before T some state is there while the
    ego is): D_true = dmax(v_hi, T). The step bound takes the car's front at the end of the step
    in which the ego leaves: D_step = dmax(v_hi, (floor(T / 0.1) + 1) 0.1)."""
    T = math.sqrt((153.5 + 2.25 - s0) / 2.0)
    return _dmax(v_hi, T, V), _dmax(v_hi, (math.floor(T / DT) + 1) * DT, V), T


P_CROSS = 142.5 + 7.5 - 2.65


@pytest.mark.parametrize("s0", [143.0, 144.5, 146.0])
@pytest.mark.parametrize("v_hi", [0.0, 4.0, 8.0, 13.89])
def test_crossing_car_at_a_right_angle_junction(s0, v_hi):
    """The ego at rest with its front in the near lane, the crossing car's shadow on E2J_0 with
    its front end D before the ego's side (``_crossing_boundaries`` derives D_true <= D_step).
    PlanSafe must reject every D < D_step (so every D < D_true) and accept every
    D >= D_step + 0.5 m."""
    ctx = _four_way()
    V = float(ctx.lane_vmax[ctx.graph.index("E2J_0")])
    d_true, d_step, _ = _crossing_boundaries(s0, v_hi, V)
    assert d_true <= d_step

    def accepts(gap):
        f0 = P_CROSS - gap
        return plan_safe(EgoState(s0, 0.0, 0.0), _one_shadow(ctx, "E2J_0", max(0.0, f0 - 60.0), f0, v_hi), None, ctx)

    gaps, ok = _sweep(accepts, d_step, INFLATION)
    assert not ok[gaps < d_step - 1e-9].any(), (d_true, d_step, gaps[ok & (gaps < d_step)])
    assert ok[gaps >= d_step + INFLATION + 1e-9].all(), (d_step, gaps[~ok & (gaps >= d_step + INFLATION)])


def test_crossing_car_from_the_accepted_boundary_only_just_misses():
    """At the smallest accepted gap of each case above, the crossing car at its speed bound
    accelerating at a_max the whole way (and braking at d_max from every 0.1 s on, which makes it
    linger) is simulated against the one feasible rollout, full acceleration, with exact
    rectangles every 0.01 s: it never touches the ego and comes within 1.3 m in every case (the
    step bound and the inflation are all the slack there is: the car's 13.89 m/s x 0.1 s)."""
    ctx = _four_way()
    k = ctx.graph.index("E2J_0")
    V = float(ctx.lane_vmax[k])
    bank = PathBank(ctx, ctx.paths_of(k))
    closest = []
    for s0 in (143.0, 144.5, 146.0):
        ego = EgoState(s0, 0.0, 0.0)
        ro = roll_out(ego, None, ctx)
        feasible = [m for m in range(len(ro)) if ro.status[m] == RolloutStatus.FEASIBLE]
        assert {ro.manoeuvres[m].longitudinal for m in feasible} == {Longitudinal.MAX_ACCEL}
        man = ro.manoeuvres[feasible[0]]
        for v_hi in (0.0, 4.0, 8.0, 13.89):
            _, d_step, T = _crossing_boundaries(s0, v_hi, V)
            gaps = np.arange(d_step - 0.5, d_step + INFLATION + 0.5, 0.01)
            ok = [plan_safe(ego, _one_shadow(ctx, "E2J_0", 0.0, P_CROSS - g, v_hi), None, ctx) for g in gaps]
            g = gaps[int(np.argmax(ok))]
            t = np.arange(0.0, 6.0, 0.01)
            strat = np.array([np.where(t < ts, A, -D) for ts in np.arange(0.1, 6.0, 0.1)] + [np.full_like(t, A)])
            hit, gap = simulate_pursuit(ctx, [ego], [man], bank, np.zeros(1, dtype=np.int64),
                                        np.array([P_CROSS - g]), np.array([v_hi]), np.array([3.0]),
                                        np.array([3.49]), strat[None], np.array([V]), 0.01, np.array([6.0]),
                                        gap_within=3.0)
            assert not hit.any(), (s0, v_hi, g)
            closest.append(gap.min())
    assert max(closest) < 1.3, np.round(closest, 2)


# ------------------------------------------------------------------ an oncoming car on a straight road

@lru_cache(maxsize=None)
def _return_exposure(s0: float, v: float, T: float):
    """Times t [s] and, while the ego's footprint still reaches into the oncoming lane's strip
    (route l in [1.75, 5.25]), the largest route s of the part inside it [m] (-inf after),
    for the ego holding speed v from (s0, l = 3.5) and moving to l = 0 by the cubic Hermite
    l(t) = 3.5 (1 - 3 u^2 + 2 u^3), u = t / T, heading atan(l'(t) / v); exact polygon clipping
    every 1 ms."""
    import shapely

    strip = shapely.box(s0 - 50.0, 1.75, s0 + 200.0, 5.25)
    ts = np.arange(0.0, T, 0.001)
    u = ts / T
    lat = 3.5 * (1 - 3 * u ** 2 + 2 * u ** 3)
    psi = np.arctan2(3.5 * (6 * u ** 2 - 6 * u) / T, v)
    front = np.full(len(ts), -np.inf)
    for i, t in enumerate(ts):
        c, h = np.array([s0 + v * t, lat[i]]), np.array([math.cos(psi[i]), math.sin(psi[i])])
        n = np.array([-h[1], h[0]])
        body = shapely.Polygon([c + a * 2.25 * h + b * 0.9 * n for a, b in ((1, 1), (-1, 1), (-1, -1), (1, -1))])
        part = body.intersection(strip)
        if not part.is_empty:
            front[i] = part.bounds[2]
    return ts, front


@pytest.mark.parametrize("v", [8.0, 14.0, 20.0])
@pytest.mark.parametrize("v_hi", [0.0, 10.0, 20.0])
def test_oncoming_car_while_the_ego_returns_to_its_lane(v, v_hi):
    """The overtaking family's straight road, no truck: the ego on the oncoming lane's centre
    (l = 3.5) at v, the manoeuvre "hold speed, back to the own lane's centre". Its lateral move
    is the cubic Hermite as short as |a_lat| <= 4 m/s^2 allows (peak 6 x 3.5 / T^2), so
    T = sqrt(6 x 3.5 / 4) = 2.291 s (the heading bound, peak lateral speed 1.5 x 3.5 / T = 2.29 m/s
    against v tan 0.4, does not bind from 5.5 m/s on). An oncoming car (the strip's whole
    width, front at D ahead of the ego's front bumper, speed at most v_hi, a_max 4 up to the
    lane's 20 m/s) catches it iff its front reaches the part of the footprint still inside the
    strip before that part leaves: D_true = max over t of [front_in_strip(t) - front(0) +
    dmax(v_hi, t)] (``_return_exposure``, by exact clipping). The danger test's boundary for
    this manoeuvre must lie in [D_true, D_late], where D_late takes the ego's whole front bumper
    as in the lane for 0.3 s after the footprint has left it (the step bound plus the tables'
    inflation, which a lane change crosses at a shallow angle):
    D_late = v (T_x + 0.3) + dmax(v_hi, T_x + 0.3). The boundary measured, 5-12 m beyond D_true
    at these speeds, is why the extremal test's overtaking cases need a pursuer 6 m closer."""
    ctx = context("overtake")
    k = ctx.graph.index("-E0_0")
    s0 = 800.0
    ego = EgoState(s0, 3.5, v)
    r = roll_out(ego, None, ctx)
    m = [q for q in range(len(r)) if r.status[q] == RolloutStatus.FEASIBLE
         and r.manoeuvres[q].longitudinal is Longitudinal.HOLD and r.manoeuvres[q].l_target == 0.0][0]
    T = math.sqrt(6 * 3.5 / ctx.manoeuvres.a_lat)
    assert r.manoeuvres[m].lat_duration == pytest.approx(T, abs=1e-3) and r.manoeuvres[m].lat_delay == 0.0
    ts, front = _return_exposure(s0, v, T)
    inside = np.isfinite(front)
    t_x = float(ts[inside].max())
    V = float(ctx.lane_vmax[k])
    d_true = max(front[i] - (s0 + 2.25) + _dmax(v_hi, ts[i], V) for i in np.nonzero(inside)[0])
    d_late = v * (t_x + 0.3) + _dmax(v_hi, t_x + 0.3, V)

    def caught(gap):
        rear = 2000.0 - (s0 + 2.25 + gap) - 3.0     # the lane runs against the route
        return bool(rollout_danger(ego, None, ctx, k, [rear], [v_hi], 3.0)[m, 0])

    gaps = np.arange(d_true - 1.5, d_late + 1.5, 4 * STEP)
    verdict = np.array([caught(g) for g in gaps])
    assert verdict[gaps <= d_true].all(), (d_true, gaps[~verdict & (gaps <= d_true)])
    assert not verdict[gaps >= d_late].any(), (d_late, gaps[verdict & (gaps >= d_late)])
