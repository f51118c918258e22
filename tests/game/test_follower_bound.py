"""The follower duty with a history (docs/DESIGN.md §1.2, duty history; issue 19's
``summit_obstacle`` after the car is seen): what the danger test does today with a follower
box behind a stopped ego on the blind summit, what it must keep doing for a box the ego has
just cut in ahead of, and what it does for a box bound since an earlier tick."""

import numpy as np
import pytest

from _game_fixtures import context, shadows
from occsim.game.closed_loop import plan_safe
from occsim.game.ego import EgoState
from occsim.hidden.follower_duty import duty_compliant, follower_stopping_point
from occsim.hidden.shadows import ShadowArrays

S_EGO = 300.0           # footprint centre on E0_0 (lane arc length = route arc length there)
REAR = S_EGO - 2.25     # the ego is 4.5 m long
V_CAP = 30.0
DELAY = 0.1
STOPPED = EgoState(S_EGO, 0.0, 0.0, 0.0)


def _box_behind(ctx, gap, v_hi):
    """One shadow on the ego's lane whose fronts end ``gap`` behind the ego's rear."""
    return shadows(ctx, [("E0_0", REAR - gap - 100.0, REAR - gap, v_hi, False)])


def _largest_accepted_speed(ctx, gap):
    lo, hi = 0.0, V_CAP          # plan_safe is monotone in the box's speed bound
    assert plan_safe(STOPPED, _box_behind(ctx, gap, lo), None, ctx)
    assert not plan_safe(STOPPED, _box_behind(ctx, gap, hi), None, ctx)
    while hi - lo > 0.05:
        mid = 0.5 * (lo + hi)
        if plan_safe(STOPPED, _box_behind(ctx, gap, mid), None, ctx):
            lo = mid
        else:
            hi = mid
    return lo


@pytest.mark.parametrize("gap", [5.0, 20.0, 40.0])
def test_stopped_ego_accepts_only_boxes_that_stop_short_of_it_today(gap):
    """Today the rule binds a box at the check time, from its foremost, fastest state: a box
    ``gap`` behind the stopped ego is accepted up to the speed whose delayed stopping distance
    is the gap less the occupancy tables' inflation (at most 0.5 m + a grid cell, §1.7), and
    not above it. Even a box that the duty predicate calls compliant is rejected inside that
    band, so pruning the hidden set to compliant states alone could not accept the stopped
    ego of ``summit_obstacle``: its pruned set still holds followers that may come to rest
    right behind the ego."""
    ctx = context("summit")
    v_test = _largest_accepted_speed(ctx, gap)
    stop_test = follower_stopping_point(-gap, v_test, ctx.odd, DELAY, V_CAP)
    # the fastest accepted box stops short of the rear (at 0) by a positive band within the
    # inflation (0.2 m: what the 0.05 m/s search step moves a stopping point at 30 m/s)
    band = -stop_test
    assert 0.0 < band <= 0.5 + ctx.grid.ds + 0.2
    # the predicate's own threshold is the exact stopping distance, above the test's
    v_pred = max(v for v in np.arange(0.0, V_CAP, 0.01)
                 if duty_compliant(-gap, v, 0.0, 0.0, ctx.odd, DELAY, V_CAP, 8.0))
    assert v_pred > v_test


def test_box_the_ego_just_cut_in_ahead_of_is_rejected():
    """The ego has just come to rest 5 m ahead of a follower box at 10 m/s: the box is not
    compliant (it needs 1.02 m of reaction run and 6.76 m of braking), so no duty history can
    bind it, and the danger test must go on rejecting the stop."""
    ctx = context("summit")
    assert not duty_compliant(-5.0, 10.0, 0.0, 0.0, ctx.odd, DELAY, V_CAP, 8.0)
    assert not plan_safe(STOPPED, _box_behind(ctx, 5.0, 10.0), None, ctx)
    # at 5 m/s the same box can stop (2.34 m) and is accepted: the rejection is the speed's
    assert plan_safe(STOPPED, _box_behind(ctx, 5.0, 5.0), None, ctx)


def test_stopped_ego_accepts_a_box_bound_since_an_earlier_tick():
    """``summit_obstacle`` after the car is seen: the ego stands 20 m ahead of the hidden part
    behind the crest, whose speed bound is still the lane's 30 m/s. Every vehicle in it has
    been the ego's follower since a tick at which it could still stop behind the ego's
    stopping point (entrants at the lane start included), so, obeying the rule, none of them
    touches the ego while the ego stays in the lane: the stop must be accepted. The same box
    without the flag is rejected (above), so this test cannot pass by accident."""
    ctx = context("summit")
    plain = _box_behind(ctx, 20.0, V_CAP)
    assert not plan_safe(STOPPED, plain, None, ctx)
    bound = ShadowArrays(lane=plain.lane, lo=plain.lo, hi=plain.hi, v_hi=plain.v_hi,
                         open_rear=np.array([True]), bound=np.array([True]))
    assert plan_safe(STOPPED, bound, None, ctx)


def test_flag_is_set_from_the_ego_pose_and_clears_when_the_ego_leaves_its_lane():
    """The game's side of the duty history (``game/follower_binding.py``) on the summit: the
    ego stopped at 300 on E0_0 is certainly present there, with a rear bound at most 0.5 m +
    a grid cell behind its true rear and never ahead of it. A 30 m/s shadow ending 80 m
    behind it is bound (3 + 56.25 m needed); one ending 20 m behind only if it was bound
    already. With the ego on the opposite lane (at l = 3.2 m, a pose it passes through when
    it leaves the lane) the flag clears, for the set at that pose and for a planning edge
    through it, and back in its lane the close shadow is not bound again."""
    from occsim.game.follower_binding import bind_followers, ego_on_lanes
    from occsim.hidden import kernels as K
    from occsim.hidden.hidden_set import HiddenModel, HiddenSet

    ctx = context("summit")
    k = ctx.graph.index("E0_0")
    on = ego_on_lanes(STOPPED, [k, ctx.graph.index("-E0_0")], ctx)
    assert on.lane.tolist() == [k]
    assert REAR - 0.5 - ctx.grid.ds <= on.rear[0] <= REAR and on.stop[0] == on.rear[0]
    S = np.zeros((K.NCOL, 2))
    S[K.LANE], S[K.LO], S[K.HI], S[K.VHI] = k, [0.0, REAR - 120.0], [REAR - 130.0, REAR - 20.0], V_CAP
    model = HiddenModel.of(ctx.graph, ctx.odd)
    fresh = HiddenSet(model, 0.0, S)
    assert bind_followers(fresh, STOPPED, ctx).as_arrays().bound.tolist() == [True, False]
    S2 = S.copy()
    S2[K.BOUND] = K.BOUND_YES
    held = HiddenSet(model, 0.0, S2)
    assert bind_followers(held, STOPPED, ctx).as_arrays().bound.tolist() == [True, True]
    away = EgoState(S_EGO, 3.2, 0.0, 0.0)
    assert ego_on_lanes(away, [k], ctx).lane.tolist() == []
    left = bind_followers(held, away, ctx)
    assert left.as_arrays().bound.tolist() == [False, False]
    assert bind_followers(left, STOPPED, ctx).as_arrays().bound.tolist() == [True, False]
    # a planning edge that passes through the opposite lane drops the flags it held
    # (an edge from ``away`` at rest: its one intermediate pose is ``away``)
    assert bind_followers(held, STOPPED, ctx, (away, 0.0, 0.0, 1, 0.1)).as_arrays().bound.tolist() == [True, False]
    assert bind_followers(held, STOPPED, ctx, (STOPPED, 0.0, 0.0, 1, 0.1)).as_arrays().bound.tolist() == [True, True]


def test_present_lanes_reads_the_occupancy_tables_exactly():
    """``present_lanes`` (the flag's presence and rear, in plain floats) answers what the
    tables' own lookups answer, on 3000 random poses on and around the summit's route."""
    import math

    from occsim.game.follower_binding import present_lanes

    ctx = context("summit")
    lanes = list(range(len(ctx.graph)))
    rng = np.random.default_rng(4)
    n_present = 0
    for _ in range(3000):
        s, l = rng.uniform(-10.0, 650.0), rng.uniform(-5.0, 5.0)
        v, vl = rng.uniform(0.0, 30.0), rng.choice([0.0, rng.uniform(-2.0, 2.0)])
        psi = math.atan2(vl, v) if v > 0 or vl != 0 else 0.0
        try:
            ctx.grid.cell(s, l, psi)
        except ValueError:
            assert present_lanes(ctx, s, l, v, vl, lanes) == []
            continue
        want = [(k, ctx.tables.interval(k, s, l, psi)[0]) for k in lanes
                if ctx.lane_slot[k] >= 0 and ctx.tables.present(k, s, l, psi)
                and ctx.tables.interval(k, s, l, psi) is not None]
        assert present_lanes(ctx, s, l, v, vl, lanes) == want
        n_present += bool(want)
    assert n_present > 500
