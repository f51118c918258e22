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


def test_junction_stopping_before_not_inside():
    """Ω before the T junction iff braking at 8 m/s^2 stops the footprint before the junction
    area (S2J_0 ends at s = 92.5 where the junction begins); never inside the junction."""
    ctx = context("junction")
    end_of_approach = 92.5
    margin = ctx.safe.margin + float(ctx.tables.r_cell[:, :, 0].max()) + ctx.grid.ds
    for v in (0.0, 5.0, 10.0, 15.0):
        stop = v * v / 16.0
        s_ok = end_of_approach - 2.25 - stop - margin - 0.05
        s_bad = end_of_approach - 2.25 - stop + 0.05
        assert inv_safe_state(EgoState(s_ok, 0.0, v), None, ctx), v
        assert not inv_safe_state(EgoState(s_bad, 0.0, v), None, ctx), v
    for s in np.arange(93.0, 107.0, 1.0):            # the turn through the junction
        assert not inv_safe_state(EgoState(s, 0.0, 0.0), None, ctx)
    assert inv_safe_state(EgoState(140.0, 0.0, 10.0), None, ctx)   # out on J2W_0


@pytest.mark.parametrize("v_ego,v_lead", [(12.0, 12.0), (20.0, 12.0), (12.0, 20.0), (20.0, 0.0)])
def test_leader_gap_is_both_braking_distance(v_ego, v_lead):
    """Behind an observed leader, Ω iff the bumper gap exceeds the distance needed when both
    brake at 8 m/s^2 (plus the leader margin)."""
    ctx = context("overtake")
    k = ctx.graph.index("E0_0")
    need = max(0.0, (v_ego ** 2 - v_lead ** 2) / 16.0)
    assert safe_follow_gap(v_ego, v_lead, 8.0, 8.0) == pytest.approx(need)
    s_ego = 300.0
    for extra, expect in ((-0.05, False), (0.05, True)):
        gap = need + ctx.manoeuvres.lead_margin + extra
        truck = Observed.on_lanes(ctx.graph, ["truck"], [k], [s_ego + 2.25 + gap + 6.0], [v_lead], [12.0], [2.5])
        assert inv_safe_state(EgoState(s_ego, 0.0, v_ego), truck, ctx) is expect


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
                    obs = Observed.on_lanes(ctx.graph, ["x"], [k], [lead], [rng.uniform(0, ctx.v_cap)], [4.5], [1.8])
            fast = inv_safe_state(ego, obs, ctx)
            ref = inv_safe_state_reference(ego, obs, ctx)
            if fast:
                assert ref, (scene, ego)
                n_true += 1
            agree += fast == ref
        assert n_true > 10
    assert agree > 0.85 * 450
