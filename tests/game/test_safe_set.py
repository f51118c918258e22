"""The invariant safe set Ω (InvSafeState)."""

import numpy as np
import pytest

from _game_fixtures import context
from occsim.game.kernels.omega import safe_follow_gap
from occsim.game.ego import EgoState
from occsim.game.observed import Observed
from occsim.game.safe_set import inv_safe_state, inv_safe_state_reference


def test_own_lane_in_omega_opposite_lane_not():
    ctx = context("summit")
    for v in (0.0, 10.0, 30.0):
        assert inv_safe_state(EgoState(200.0, 0.0, v), None, ctx)
        assert not inv_safe_state(EgoState(200.0, 3.5, v), None, ctx)       # oncoming lane
        assert not inv_safe_state(EgoState(200.0, 1.75, v), None, ctx)      # straddling
    assert not inv_safe_state(EgoState(200.0, 0.0, 10.0, 0.5), None, ctx)  # still moving sideways
    # the stopping path must stay on the road: 30 m/s needs 56.25 m before the route's end
    end = ctx.route.length
    assert inv_safe_state(EgoState(end - 2.25 - 56.25 - 1.0, 0.0, 30.0), None, ctx)
    assert not inv_safe_state(EgoState(end - 2.25 - 56.25 + 1.0, 0.0, 30.0), None, ctx)


#: The T junction's lanes on which a vehicle can drive into an ego turning left from the stem
#: (S2J_0 -> :J_3_0 -> J2W_0), listed by hand from the network: the main road both ways and
#: every movement off it (straight, right into the stem, left into the stem in its two
#: pieces), and the stem's outgoing lane. Not listed: the ego's own lanes and the stem's right
#: turn :J_2_0, which only the ego's followers can take.
T_JUNCTION_FOES = ("W2J_0", "E2J_0", "J2E_0", "J2S_0", ":J_0_0", ":J_1_0", ":J_4_0", ":J_5_0", ":J_6_0")


def _t_junction_creep_line(ctx, l: float = 0.0, grow: float = 0.0) -> float:
    """The ego centre's route arc length [m] where its footprint (going straight up the stem at
    offset ``l``, grown by ``grow``) first touches the area of a hand-listed foe lane
    (``T_JUNCTION_FOES``)."""
    from occsim.game.conflicts import foe_area
    from occsim.game.occupancy import footprint_polygon

    areas = [foe_area(ctx.net.lane(lid)) for lid in T_JUNCTION_FOES]
    for s in np.arange(80.0, 110.0, 0.01):
        foot = footprint_polygon(ctx.route, float(s), l, 0.0, ctx.limits).buffer(grow, join_style="mitre")
        if any(a.intersects(foot) for a in areas):
            return float(s)
    raise AssertionError("no foe lane along the route")


def test_junction_stopping_before_the_creep_line_not_past_it():
    """Ω before the T junction iff braking at 8 m/s^2 stops the footprint before the creep
    line, where it would first touch a foe lane's area. The table's line lies between the
    exact one (centre on l = 0) and the one of the table's worst case (a pose anywhere in a
    cell, grown by the cell inflation and margin): here the foe boundary (W2J's right turn into
    the stem, with its body bulge) runs almost along the ego's left side, so that lateral
    slack costs about 2 m. The turn through the junction is never in Ω."""
    ctx = context("junction")
    exact = _t_junction_creep_line(ctx)
    slack = ctx.safe.margin + float(ctx.tables.r_cell[:, :, 0].max())
    worst = min(_t_junction_creep_line(ctx, l, slack) for l in (-0.5 * ctx.grid.dl, 0.5 * ctx.grid.dl))
    assert 90.0 < worst < exact < 93.0, (worst, exact)
    for v in (0.0, 5.0, 10.0, 15.0):
        stop = v * v / 16.0
        s_ok = worst - stop - ctx.grid.ds - 0.05
        s_bad = exact - stop + 0.05
        assert inv_safe_state(EgoState(s_ok, 0.0, v), None, ctx), v
        assert not inv_safe_state(EgoState(s_bad, 0.0, v), None, ctx), v
    for s in np.arange(93.0, 107.0, 1.0):            # the turn through the junction
        assert not inv_safe_state(EgoState(s, 0.0, 0.0), None, ctx)
    assert inv_safe_state(EgoState(140.0, 0.0, 10.0), None, ctx)   # out on J2W_0


def _closest_gap_when_both_brake(gap, v_ego, v_lead, d_ego, d_lead, dt=1e-3):
    """Smallest bumper gap while the ego brakes at d_ego and its leader at d_lead, by steps."""
    xe, xl, ve, vl, low = 0.0, gap, v_ego, v_lead, gap
    while ve > 0 or (vl > 0 and d_lead > 0):
        ve1, vl1 = max(ve - d_ego * dt, 0.0), max(vl - d_lead * dt, 0.0)
        xe, xl = xe + 0.5 * (ve + ve1) * dt, xl + 0.5 * (vl + vl1) * dt
        ve, vl = ve1, vl1
        low = min(low, xl - xe)
    return low


@pytest.mark.parametrize("v_ego,v_lead", [(12.0, 12.0), (20.0, 12.0), (12.0, 20.0), (20.0, 0.0), (8.0, 12.0)])
def test_leader_gap_is_both_braking_distance(v_ego, v_lead):
    """Behind an observed leader, Ω iff the bumper gap exceeds the distance needed when the ego
    brakes at 8 m/s^2 and the leader at the ODD's d_obs (4 by default: an observed vehicle
    brakes no harder), plus the leader margin; the gap is checked by stepping both stops."""
    ctx = context("overtake")
    assert ctx.odd.d_obs == 4.0
    k = ctx.graph.index("E0_0")
    need = safe_follow_gap(v_ego, v_lead, 8.0, ctx.odd.d_obs)
    assert _closest_gap_when_both_brake(need + 1e-3, v_ego, v_lead, 8.0, 4.0) >= 0.0
    assert need == 0.0 or _closest_gap_when_both_brake(need - 0.05, v_ego, v_lead, 8.0, 4.0) < 0.0
    assert safe_follow_gap(v_ego, v_lead, 8.0, 8.0) == pytest.approx(max(0.0, (v_ego ** 2 - v_lead ** 2) / 16.0))
    s_ego = 300.0
    for extra, expect in ((-0.05, False), (0.05, True)):
        gap = need + ctx.manoeuvres.lead_margin + extra
        truck = Observed.on_lanes(ctx.graph, ["truck"], [k], [s_ego + 2.25 + gap + 6.0], [v_lead], [12.0], [2.5])
        assert inv_safe_state(EgoState(s_ego, 0.0, v_ego), truck, ctx) is expect


@pytest.mark.parametrize("v_ego,age", [(20.0, 2.0), (12.0, 1.0), (15.0, 4.0)])
def test_a_leader_seen_earlier_is_taken_where_braking_since_may_have_put_it(v_ego, age):
    """A 12 m/s leader observed ``age`` seconds ago may have braked at d_obs (4) since: Ω takes
    it at the nearest position and lowest speed that allows (then it stops soonest), not at
    its constant-speed prediction; the boundary is exact to 5 cm."""
    ctx = context("overtake")
    d, v_lead, s_ego = ctx.odd.d_obs, 12.0, 300.0
    k = ctx.graph.index("E0_0")
    t_b = min(age, v_lead / d)
    run_near = v_lead * t_b - 0.5 * d * t_b * t_b
    v_near = v_lead - d * t_b
    need = safe_follow_gap(v_ego, v_near, 8.0, d) + ctx.manoeuvres.lead_margin
    for extra, expect in ((-0.05, False), (0.05, True)):
        # the leader's centre now, were it to have braked since: bumper gap need + extra
        s_now = s_ego + 2.25 + need + extra + 6.0
        truck = Observed.on_lanes(ctx.graph, ["truck"], [k], [s_now - run_near], [v_lead], [12.0], [2.5], t=0.0)
        ego = EgoState(s_ego, 0.0, v_ego, t=age)
        assert inv_safe_state(ego, truck, ctx) is expect, (extra, expect)
        assert inv_safe_state_reference(ego, truck, ctx) is expect, (extra, expect)


@pytest.mark.parametrize("v_ego,v_lead", [(20.0, 12.0), (12.0, 12.0), (12.0, 0.0)])
def test_the_leader_gap_of_a_leader_that_never_brakes(v_ego, v_lead):
    """d_obs = 0: the leader keeps its speed, and the gap is what the ego needs to slow to it."""
    need = safe_follow_gap(v_ego, v_lead, 8.0, 0.0)
    assert need == pytest.approx(max(0.0, (v_ego - v_lead) ** 2 / 16.0))
    assert _closest_gap_when_both_brake(need + 1e-3, v_ego, v_lead, 8.0, 0.0) >= 0.0


def test_kernel_omega_implies_exact_omega():
    """Soundness against the shapely reference (exact footprints along the stopping path)."""
    rng = np.random.default_rng(5)
    agree = 0
    for scene in ("summit", "junction", "overtake"):
        ctx = context(scene)
        k = ctx.graph.index(ctx.route.lane_ids[0])
        n_true = 0
        for _ in range(150):
            ego = EgoState(float(rng.uniform(0, ctx.route.length)), float(rng.choice([0.0, 0.3, -0.4, 1.2, 3.5])),
                           float(rng.uniform(0, ctx.v_cap)))
            obs = Observed.empty()
            if rng.random() < 0.5:
                lead = ego.s + rng.uniform(5, 60)
                if lead < ctx.graph.length[k]:
                    # seen up to 2 s before the ego's state: its prediction is an interval
                    obs = Observed.on_lanes(ctx.graph, ["x"], [k], [lead], [rng.uniform(0, ctx.v_cap)], [4.5], [1.8],
                                            t=-float(rng.choice([0.0, rng.uniform(0, 2)])))
            fast = inv_safe_state(ego, obs, ctx)
            ref = inv_safe_state_reference(ego, obs, ctx)
            if fast:
                assert ref, (scene, ego)
                n_true += 1
            agree += fast == ref
        assert n_true > 10
    assert agree > 0.85 * 450




def test_omega_at_the_t_junction_reaches_into_it_and_keeps_clear_of_every_foe_lane():
    """Ω by conflict areas: a still ego may stand past the old stop (the junction area begins
    at s = 92.5 - 2.25 for the ego's centre), never touching the area (``foe_area``: lane width
    and body bulge) of a listed foe lane. Leaving a foe lane out of Ω's table (checked: the left
    turn's second piece :J_6_0) puts Ω cells on it and fails here."""
    from occsim.game.conflicts import foe_area
    from occsim.game.occupancy import footprint_polygon

    ctx = context("junction")
    lanes = {lid: foe_area(ctx.net.lane(lid)) for lid in T_JUNCTION_FOES}
    inside, furthest = 0, -np.inf
    for s in np.arange(80.0, 130.0, 0.125):
        for l in (-0.5, -0.25, 0.0, 0.25, 0.5):
            ego = EgoState(float(s), l, 0.0)
            if not inv_safe_state(ego, None, ctx):
                continue
            foot = footprint_polygon(ctx.route, float(s), l, 0.0, ctx.limits)
            touched = [lid for lid, poly in lanes.items() if poly.intersects(foot)]
            assert not touched, (s, l, touched)
            inside += 1
            if s < 110.0:
                furthest = max(furthest, s)
    assert inside > 100
    assert furthest > 92.5 - 2.25, furthest   # past where the junction area begins
