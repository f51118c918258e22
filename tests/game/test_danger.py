"""Danger zones against hand computations: stopping distance on the summit, the junction's
two bang-bang windows, the oncoming car when overtaking, and the follower rule."""

import numpy as np
import pytest
import shapely

from _game_fixtures import context
from occsim.game.danger import danger_zone, rollout_danger
from occsim.game.ego import EgoState
from occsim.game.manoeuvres import Longitudinal, RolloutStatus, roll_out
from occsim.game.observed import Observed
from occsim.game.occupancy import footprint_polygon, lane_polygon

L_MIN = 3.0


def _dmin(v, t, d=8.0):
    return v * t - 0.5 * d * t * t if t < v / d else v * v / (2 * d)


def _dmax(v, t, V, a=4.0):
    if v >= V:
        return v * t
    t1 = (V - v) / a
    return v * t + 0.5 * a * t * t if t <= t1 else v * t1 + 0.5 * a * t1 * t1 + V * (t - t1)


def _threshold(mask, values):
    """Smallest value where mask is False, checking mask is True below and False above it."""
    safe = np.nonzero(~mask)[0]
    assert len(safe) > 0
    k = safe[0]
    assert mask[:k].all() and not mask[k:].any(), "the danger zone is not an interval"
    return values[k]


# ------------------------------------------------------------------ blind summit

@pytest.mark.parametrize("v", [5.0, 10.0, 20.0, 30.0])
@pytest.mark.parametrize("s", [150.0, 333.0])
def test_summit_stopped_vehicle_ahead_is_the_stopping_distance(v, s):
    """A stopped hidden vehicle ahead in the ego lane at bumper gap g is dangerous iff
    g < v^2 / (2 * 8) + margin, the margin being the tables' inflation (< 0.5 m)."""
    ctx = context("summit")
    k = ctx.graph.index("E0_0")
    g = np.arange(0.0, v * v / 16 + 5.0, 0.01)
    d = danger_zone(EgoState(s, 0.0, v), None, ctx, k, s + 2.25 + g, np.zeros_like(g), L_MIN)
    margin = _threshold(d, g) - v * v / 16
    assert 0.0 < margin <= 0.5 + ctx.grid.ds


@pytest.mark.parametrize("v_ego,v_follow", [(10.0, 20.0), (20.0, 30.0), (0.0, 15.0), (25.0, 10.0)])
def test_summit_follower_behind_braking_ego(v_ego, v_follow):
    """Follower rule: a hidden vehicle behind in the ego's lane brakes with the ego; it can hit
    it only if (v_f^2 - v_e^2) / (2 * 8) exceeds the gap (both stop at 8 m/s^2), plus what it
    covers in the follower reaction delay (one tick, during which it may still accelerate)."""
    ctx = context("summit")
    k = ctx.graph.index("E0_0")
    s = 300.0
    g = np.arange(0.0, 60.0, 0.01)
    d = danger_zone(EgoState(s, 0.0, v_ego), None, ctx, k, s - 2.25 - g - L_MIN, np.full_like(g, v_follow), L_MIN)
    need = max(0.0, (v_follow ** 2 - v_ego ** 2) / 16)
    dly = ctx.danger.follower_delay
    u1 = min(30.0, v_follow + 4.0 * dly)
    need_late = max(0.0, _dmax(v_follow, dly, 30.0) + u1 ** 2 / 16 - v_ego ** 2 / 16)
    # the step bound compares the follower at a step's end with the ego at its start
    assert need - 1e-9 <= _threshold(d, g) <= need_late + 0.5 + ctx.grid.ds + v_follow * ctx.manoeuvres.dt


# ------------------------------------------------------------------ T junction

def _conflict_window(ctx, inflate: float):
    """Route arc lengths where the ego footprint (grown by ``inflate``) touches :J_5_0 and the
    lane arc-length hull it touches there (exact shapely geometry)."""
    lane = ctx.net.lane(":J_5_0")
    poly, line = lane_polygon(lane), shapely.LineString(lane.centre.xy)
    ss = np.arange(88.0, 112.0, 0.01)
    feet = [footprint_polygon(ctx.route, s, 0.0, 0.0, ctx.limits).buffer(inflate, join_style="mitre") for s in ss]
    hit = shapely.intersects(feet, poly)
    sig = []
    for f in np.array(feet, dtype=object)[hit][::5]:
        b = shapely.segmentize(f.intersection(poly).boundary, 0.05)
        sig.append(shapely.line_locate_point(line, shapely.points(shapely.get_coordinates(b))))
    sig = np.concatenate(sig)
    return ss[hit].min(), ss[hit].max(), sig.min(), sig.max()


def _time_to(s0, v0, a, vcap, s):
    """Closed-form time to reach s under constant acceleration a capped at vcap."""
    t1 = (vcap - v0) / a
    s1 = s0 + v0 * t1 + 0.5 * a * t1 * t1
    return (-v0 + np.sqrt(v0 * v0 + 2 * a * (s - s0))) / a if s <= s1 else t1 + (s - s1) / vcap


@pytest.mark.parametrize("s0,v0", [(86.0, 10.0), (88.0, 12.0), (90.0, 6.0)])
def test_junction_accelerate_through_window(s0, v0):
    """Committed to the junction, the max-accel rollout's danger zone for a pursuer on W2J_0
    (crossing at :J_5_0) is the closed-form window: it reaches the conflict area before the
    ego's exit time and has not left it by the entry time. Far edge: front at the conflict
    start by t_out; near edge (pursuers already on :J_5_0): rear past the conflict end at t_in.
    The kernel lies between the exact closed form and the one for the inflated footprint."""
    ctx = context("junction")
    ego = EgoState(s0, 0.0, v0)
    ro = roll_out(ego, None, ctx)
    acc = [m for m, man in enumerate(ro.manoeuvres) if man.longitudinal is Longitudinal.MAX_ACCEL][0]
    brake = [m for m, man in enumerate(ro.manoeuvres) if man.longitudinal is Longitudinal.MAX_BRAKE][0]
    assert ro.status[acc] == RolloutStatus.FEASIBLE
    assert ro.status[brake] == RolloutStatus.NO_OMEGA      # it would stop inside the junction
    r_tab = float(ctx.tables.r_cell[:, :, ctx.grid.n_psi // 2].max())
    exact = _conflict_window(ctx, 0.0)
    inflated = _conflict_window(ctx, r_tab + ctx.grid.ds / 2)
    w, j5 = ctx.graph.index("W2J_0"), ctx.graph.index(":J_5_0")
    offset = float(ctx.graph.length[w])
    sig_w = np.arange(120.0, offset - L_MIN, 0.02)
    sig_j = np.arange(0.0, 12.0, 0.02)
    for v in (0.0, 5.0, 10.0, 15.0):
        far = []
        near = []
        for s_in, s_out, c_lo, c_hi in (exact, inflated):
            t_in, t_out = _time_to(s0, v0, 4.0, 15.0, s_in), _time_to(s0, v0, 4.0, 15.0, s_out)
            far.append(offset + c_lo - L_MIN - _dmax(v, t_out, 15.0))
            near.append(c_hi - _dmin(v, t_in))
        d_w = rollout_danger(ego, None, ctx, w, sig_w, np.full_like(sig_w, v), L_MIN)[acc]
        k_far = sig_w[np.argmax(d_w)]
        assert d_w[np.argmax(d_w):].all()
        assert far[1] - v * ctx.manoeuvres.dt - 1.0 <= k_far <= far[0] + 0.05, (v, far, k_far)
        d_j = rollout_danger(ego, None, ctx, j5, sig_j, np.full_like(sig_j, v), L_MIN)[acc]
        k_near = sig_j[len(d_j) - np.argmax(d_j[::-1]) - 1]
        assert d_j[:len(d_j) - np.argmax(d_j[::-1])].all()
        assert near[0] - 0.05 <= k_near <= near[1] + 1.0, (v, near, k_near)


@pytest.mark.parametrize("v0", [5.0, 10.0, 15.0])
def test_junction_brake_window_stops_before_the_conflict_area(v0):
    """The max-brake rollout stops at s + v^2/16; while that keeps the footprint before the
    junction it is feasible and no pursuer crossing on W2J_0/:J_5_0 can reach it, so the
    danger zone on that path is empty; beyond it, braking is infeasible."""
    ctx = context("junction")
    w = ctx.graph.index("W2J_0")
    sig = np.arange(0.0, 189.5, 0.5)
    edge = 92.5 - 2.25 - v0 * v0 / 16
    for s0, feasible in ((edge - 1.0, True), (edge + 0.1, False)):
        ego = EgoState(s0, 0.0, v0)
        ro = roll_out(ego, None, ctx)
        brake = [m for m, man in enumerate(ro.manoeuvres) if man.longitudinal is Longitudinal.MAX_BRAKE][0]
        assert bool(ro.status[brake] == RolloutStatus.FEASIBLE) is feasible
        if feasible:
            assert ro.s[brake, ro.n_steps[brake] - 1] == pytest.approx(s0 + v0 * v0 / 16)
            for v in (0.0, 8.0, 15.0):
                assert not danger_zone(ego, None, ctx, w, sig, np.full_like(sig, v), L_MIN).any()


# ------------------------------------------------------------------ overtaking

def _truck(ctx, s):
    return Observed.on_lanes(ctx.graph, ["truck"], [ctx.graph.index("E0_0")], [s], [12.0], [12.0], [2.5])


def test_overtake_behind_truck_no_oncoming_danger():
    """Behind the truck in its own lane the ego is in Ω and never enters the oncoming lane:
    no oncoming car is in the danger zone."""
    ctx = context("overtake")
    k = ctx.graph.index("-E0_0")
    ego = EgoState(300.0, 0.0, 12.0)
    sig = np.arange(0.0, 2000.0, 1.0)
    for v in (0.0, 10.0, 20.0):
        assert not danger_zone(ego, _truck(ctx, 318.25), ctx, k, sig, np.full_like(sig, v), L_MIN).any()


@pytest.mark.parametrize("ego_s,ego_v", [(300.0, 12.0), (318.0, 14.0)])
def test_overtake_oncoming_car_alongside_and_ahead(ego_s, ego_v):
    """On the oncoming lane (alongside the truck, or ahead of it), a car on -E0_0 is
    dangerous iff its front can reach the ego's front before the ego's footprint has left the
    oncoming lane on the best rollout: sigma_p >= 2000 - s(t_x) - 2.25 - l_min - dmax(v, t_x),
    with t_x the exit time of that rollout (exact; the kernel's inflation makes it later)."""
    ctx = context("overtake")
    k = ctx.graph.index("-E0_0")
    ego = EgoState(ego_s, 3.5, ego_v)
    truck = _truck(ctx, 300.0)
    ro = roll_out(ego, truck, ctx)
    feas = np.nonzero(ro.feasible)[0]
    assert len(feas) >= 1
    r_tab = float(ctx.tables.r_cell.max())
    sig = np.arange(1000.0, 2000.0 - ego_s + 2.25, 0.05)
    for v in (0.0, 10.0, 20.0):
        bounds = []
        for inflate in (0.0, r_tab + ctx.grid.dl / 2):
            best = -np.inf
            for m in feas:
                man = ro.manoeuvres[m]
                t = np.arange(0.0, man.t_omega + 1e-9, 0.001)
                s, l, vv, vl = man.states(ego, t)
                psi = np.arctan2(vl, np.maximum(vv, 1e-9))
                # in the oncoming lane while the footprint's upper edge is above the centre line
                inside = l + 0.9 * np.cos(psi) + 2.25 * np.abs(np.sin(psi)) > 1.75 - inflate
                kx = np.nonzero(~inside)[0][0]
                t_x, s_x = t[kx], s[kx]
                best = max(best, 2000.0 - s_x - 2.25 - L_MIN - _dmax(v, t_x, 20.0))
            bounds.append(best)
        d = danger_zone(ego, truck, ctx, k, sig, np.full_like(sig, v), L_MIN)
        k_far = sig[np.argmax(d)]
        assert d[np.argmax(d):].all()
        assert bounds[1] - (v + 20.0) * ctx.manoeuvres.dt - 1.0 <= k_far <= bounds[0] + 0.05, (v, bounds, k_far)


def _follower_gap(man, ego, v_p, t_trigger, t_end=12.0):
    """Smallest initial gap (ego rear - follower front) for which a follower at v_p, free at full
    acceleration until t_trigger and braking at d_max after it, never reaches the ego's rear."""
    t = np.arange(0.0, t_end, 0.001)
    s, l, v, vl = man.states(ego, t)
    psi = np.arctan2(vl, np.maximum(v, 1e-9))
    # how far the ego's rearmost corner has moved on since t = 0
    rear = (s - 2.25 * np.cos(psi) - 0.9 * np.abs(np.sin(psi))) - (ego.s - 2.25)
    tt = np.minimum(t, t_trigger)
    free = np.array([_dmax(v_p, x, 20.0) for x in tt])
    u = np.minimum(20.0, v_p + 4.0 * tt)
    front = free + np.array([_dmin(ui, x) for ui, x in zip(u, np.maximum(t - t_trigger, 0.0))])
    return max(0.0, float(np.max(front - rear)))


@pytest.mark.parametrize("v_p", [12.0, 20.0])
def test_overtake_cut_in_follower_rule(v_p):
    """Merging back into E0_0 in front of a hidden vehicle of that lane (hand computation of
    the follower rule): it is free until the ego is in its lane ahead of it, then brakes at
    d_max; it is dangerous iff even so it reaches the ego's rear. The kernel's gap lies between
    the one for the exact trigger (ego centre within half the lane plus half the ego width)
    and the one for the latest trigger its presence test allows (inflation, one step)."""
    ctx = context("overtake")
    k = ctx.graph.index("E0_0")
    ego = EgoState(300.0, 3.5, 12.0)
    ro = roll_out(ego, None, ctx)
    g = np.arange(0.0, 60.0, 0.05)
    rear = 300.0 - 2.25 - g - L_MIN
    d = rollout_danger(ego, None, ctx, k, rear, np.full_like(g, v_p), L_MIN)
    r_t = float(ctx.tables.r_cell.max())
    n_checked = 0
    for m in np.nonzero(ro.feasible)[0]:
        man = ro.manoeuvres[m]
        t = np.arange(0.0, man.t_omega, 0.001)
        _, l, _, _ = man.states(ego, t)
        t_exact = t[np.nonzero(l <= 1.75 + 0.9)[0][0]]
        t_late = t[np.nonzero(l <= 1.75 + 0.9 - r_t - 0.1 - ctx.grid.dl)[0][0]] + 2 * ctx.manoeuvres.dt
        lo, hi = _follower_gap(man, ego, v_p, t_exact), _follower_gap(man, ego, v_p, t_late)
        thr = _threshold(d[m], g)
        # upper slack: table inflation and one step of both vehicles' motion
        slack = r_t + ctx.grid.ds + (v_p + ctx.v_cap) * ctx.manoeuvres.dt
        assert lo - 0.05 <= thr <= hi + slack, (man.longitudinal, lo, hi, thr)
        # a safe merge exists; without the rule none would, as the ego ends stopped in that lane
        assert thr < g[-1] - 10.0
        n_checked += 1
    assert n_checked >= 2
