"""The hidden set's duty history (docs/DESIGN.md §1.2): the follower flag ``bound`` of a
shadow, how the tracker's rule sets it, which operations keep and which clear it, and, by
simulation, that the followers of a shadow the rule binds never touch an ego that stays in its
lane: the worst of them (accelerating for the reaction delay, then braking at d_max), rule
obeyers as the harness drives them (``sim/pursuers.py: next_speed``) and later entrants at the
lane start. A rule 10 % optimistic about the corner's braking fails the simulation (tried in
a scratch copy: ``tools/mutate_bounds.py duty_corner_1.1``)."""

import numpy as np
import pytest

from occsim.hidden import kernels as K
from occsim.hidden.follower_duty import EgoOnLanes, bound_flags, ego_stopping_point, follower_stopping_point
from occsim.hidden.hidden_set import HiddenModel, HiddenSet, VisibleIntervals
from occsim.hidden.shadows import ShadowArrays
from occsim.odd import ODD
from occsim.scenarios.model import Behaviour, PursuerSpec
from occsim.sim.pursuers import FollowerView, next_speed
from test_follower_duty import SUB, H, _advance, _ego_profiles

ODD0 = ODD()
BRAKE = 8.0        # |a_lon_min| of the ego
DELAY = 0.1        # DangerParams.follower_delay
TICK = 0.1
CAP = 12.0         # the spec graphs' lane limit (v_tol = 0)


def _set(graph, t, rows):
    """A hidden set from rows (lane id, lo, hi, v_hi, open, bound flag value)."""
    S = np.zeros((K.NCOL, len(rows)))
    for i, (lid, lo, hi, v, op, flag) in enumerate(rows):
        S[:K.NANC, i] = graph.index(lid), lo, hi, v, float(op)
        S[K.BOUND, i] = flag
    return HiddenSet(HiddenModel.of(graph, ODD0), t, S)


def _ego(graph, lane, rear, speed):
    return EgoOnLanes(lane=np.array([graph.index(lane)]), rear=np.array([rear]),
                      stop=np.array([ego_stopping_point(rear, speed, BRAKE)]), ego_brake=BRAKE)


def _flags(h):
    return [(h.model.graph.lane_ids[k], round(float(lo), 6), bool(b))
            for k, lo, b in zip(h.as_arrays().lane, h.as_arrays().lo, h.as_arrays().bound)]


def test_rule_binds_compliant_corners_keeps_bound_shadows_and_nothing_else(random_world):
    """Ego stopped with its rear at 250 on A (lane cap 12 m/s: a follower needs 1.2 m of
    reaction run and 9 m of braking). A shadow whose corner can stop behind it is bound; one
    too close is bound only if it was already; one ahead of the ego, on another lane, or on a
    lane whose entrants could not stop behind the ego, never; and none with d_max above the
    ego's braking."""
    g = random_world.spec({"P": (50.0, ["A"], []), "A": (300.0, [], ["P"])})
    assert follower_stopping_point(0.0, CAP, ODD0, DELAY, CAP) == pytest.approx(10.2)
    h = _set(g, 0.0, [("P", 10, 40, CAP, False, K.BOUND_YES), ("A", 100, 239.5, CAP, False, K.BOUND_NO),
                      ("A", 241, 245, CAP, False, K.BOUND_YES), ("A", 246, 248, CAP, False, K.BOUND_NO),
                      ("A", 255, 280, CAP, False, K.BOUND_YES)])
    b = h.bind_followers(_ego(g, "A", 250.0, 0.0), DELAY)
    assert _flags(b) == [("P", 10, False), ("A", 100, True), ("A", 241, True), ("A", 246, False), ("A", 255, False)]
    # 0.4 m less room and the first corner is 0.1 m too close
    assert not h.bind_followers(_ego(g, "A", 249.6, 0.0), DELAY).as_arrays().bound[1]
    # the ego moving at 12 m/s stops 9 m farther on: the 246 shadow now fits (248 + 10.2 <= 259)
    assert _flags(h.bind_followers(_ego(g, "A", 250.0, 12.0), DELAY))[3] == ("A", 246, True)
    # entrants at A's start must stop behind the ego too: with the rear at 10 they cannot
    near = _set(g, 0.0, [("A", 0, 5, 0.0, False, K.BOUND_YES)])
    assert not near.bind_followers(_ego(g, "A", 10.0, 0.0), DELAY).as_arrays().bound[0]
    assert near.bind_followers(_ego(g, "A", 10.3, 0.0), DELAY).as_arrays().bound[0]
    # nowhere certainly present: nothing is bound
    assert not h.bind_followers(EgoOnLanes.nowhere(BRAKE), DELAY).as_arrays().bound.any()
    # a follower braking harder than the ego is never bound
    strong = HiddenSet(HiddenModel.of(g, ODD(d_max=9.0)), 0.0, h.state.copy())
    assert not strong.bind_followers(_ego(g, "A", 250.0, 0.0), DELAY).as_arrays().bound.any()
    # ``held``: a flag on a lane the ego has not stayed in is dropped before the update
    assert _flags(h.bind_followers(_ego(g, "A", 250.0, 0.0), DELAY, held=np.array([g.index("P")])))[2] == \
        ("A", 241, False)


def test_cuts_speed_bounds_and_propagation_keep_the_flag_fusions_with_unbound_and_insert_clear_it(random_world):
    g = random_world.spec({"P": (5.0, ["A"], []), "A": (300.0, [], ["P"])})
    h = _set(g, 0.0, [("A", 0, 100, CAP, False, K.BOUND_YES), ("A", 150, 160, CAP, False, K.BOUND_YES),
                      ("A", 200, 210, CAP, False, K.BOUND_NO)])
    # a visible cut splits the first shadow: both pieces keep the flag (and the cut tightens
    # the front piece's speed bound, which keeps it too)
    cut = h.observe(VisibleIntervals.from_mapping(g, {"A": np.array([[40.0, 60.0]])}))
    assert _flags(cut) == [("A", 0, True), ("A", 60, True), ("A", 150, True), ("A", 200, False)]
    # propagation: P's outside entrants flow into A's first shadow, neutral in the fusion
    p = cut.propagate(1.0)
    assert [(lane, lo) for lane, lo, _ in _flags(p)][:2] == [("P", 0), ("A", 0)]
    assert p.state[K.BOUND, 0] == K.BOUND_ENTRANT and p.as_arrays().bound[0] == False  # noqa: E712 (numpy bool)
    assert _flags(p)[1][2] and _flags(p)[2][2]
    # propagated far enough, the bound 150 shadow runs into the unbound one: the union is unbound
    far = cut.propagate(4.0)
    lanes = _flags(far)
    assert ("A", 150, False) in lanes and not any(lo == 150 and b for _, lo, b in lanes)
    # vehicles that went out of sight are inserted unbound, and so is what they fuse with
    ins = cut.insert(ShadowArrays(lane=np.array([g.index("A")]), lo=np.array([155.0]), hi=np.array([170.0]),
                                  v_hi=np.array([5.0]), open_rear=np.array([False])))
    assert ("A", 150, False) in _flags(ins) and ("A", 0, True) in _flags(ins)
    # ShadowArrays: default unbound, flags checked and carried by concat
    a = ShadowArrays(lane=np.array([0, 1]), lo=np.zeros(2), hi=np.ones(2), v_hi=np.ones(2),
                     open_rear=np.zeros(2, bool))
    assert a.bound.tolist() == [False, False]
    assert a.concat(h.as_arrays()).bound.tolist() == [False, False, True, True, False]
    with pytest.raises(ValueError, match="one flag per shadow"):
        ShadowArrays(lane=np.array([0]), lo=np.zeros(1), hi=np.ones(1), v_hi=np.ones(1),
                     open_rear=np.zeros(1, bool), bound=np.zeros(2, bool))


V = 30.0   # the simulated lane's top speed [m/s]


def _obey(speed, front, ego_rear, ego_speed):
    """One tick of a follower driven as the harness drives a scripted pursuer that wants to go
    as fast as it can (``next_speed``): its constant acceleration over the tick."""
    spec = PursuerSpec(route=("E",), lane="E_0", pos_m=0.0, speed_mps=0.0, behaviour=Behaviour.MAX_SPEED)
    out = np.empty_like(speed)
    for i in range(speed.shape[0]):
        v_new = next_speed(spec, 0.0, float(speed[i]), V, ODD0, TICK,
                           FollowerView(gap=float(ego_rear[i] - front[i]), ego_speed=float(ego_speed[i])))
        out[i] = (v_new - speed[i]) / TICK
    return out


def test_bound_followers_never_touch_an_ego_that_stays_in_its_lane():
    """Random egos (rear at 0, speed up to 30 m/s) and one shadow each behind them whose
    corner lies within 3 m beyond to 0.3 m short of the compliance boundary; the rule binds
    those it binds (both kinds are drawn). Over 10 s of random ego accelerations in [-8, 4]
    (a quarter braking at -8 throughout), with the ego in its lane all along: the corner
    follower accelerating for the reaction delay then braking at d_max, a follower from a
    random state of the shadow and an entrant at the lane start at the top speed (entering at
    a random tick) both obeying the rule at ticks, never get their fronts past the ego's rear;
    and the rule keeps the shadow of their states bound at every tick."""
    rng = np.random.default_rng(1921)
    n, n_ticks = 1600, 100
    ego_x = np.zeros(n)
    ego_v = rng.uniform(0.0, V, size=n)
    stop0 = ego_stopping_point(ego_x, ego_v, BRAKE)
    v_hi = rng.uniform(0.0, V, size=n)
    reach = np.array([follower_stopping_point(0.0, u, ODD0, DELAY, V) for u in v_hi])
    short = np.where(rng.random(n) < 0.5, rng.uniform(0.0, 0.3, size=n), -rng.uniform(0.0, 3.0, size=n))
    hi = np.minimum(ego_x, stop0 - reach) - short
    lo = hi - rng.uniform(3.0, 60.0, size=n)
    start = np.minimum(lo, stop0 - follower_stopping_point(0.0, V, ODD0, DELAY, V)) - rng.uniform(0.0, 40.0, size=n)
    cap = np.full(n, V)
    lanes = np.arange(n)   # one lane per case: the rule runs on all of them at once

    def flags(front_hi, speed_hi, was):
        ego = EgoOnLanes(lane=lanes, rear=ego_x - start, stop=ego_stopping_point(ego_x, ego_v, BRAKE) - start,
                         ego_brake=BRAKE)
        return bound_flags(lanes, front_hi - start, speed_hi, was, ego, cap, ODD0, DELAY)

    bound = flags(hi, v_hi, np.zeros(n, bool))
    assert 400 <= bound.sum() <= n - 400, bound.sum()   # both sides of the boundary are drawn
    keep = np.flatnonzero(bound)
    m = keep.shape[0]
    ego_x, ego_v, start, lanes, cap = ego_x[keep], ego_v[keep], start[keep], lanes[:m], cap[:m]
    # followers: the worst corner, one from inside the shadow, one entrant
    f_w, u_w = hi[keep].copy(), v_hi[keep].copy()
    f_r = rng.uniform(lo[keep], hi[keep])
    u_r = rng.uniform(0.0, v_hi[keep])
    t_in = rng.integers(0, n_ticks // 2, size=m)
    f_e, u_e = start.copy(), np.full(m, V)
    acc = _ego_profiles(rng, m, n_ticks)
    min_gap = np.full(m, np.inf)
    still_bound = np.ones(m, bool)
    for k in range(n_ticks):
        entered = k >= t_in
        a_w = np.full(m, ODD0.a_max if k * TICK < DELAY - 1e-12 else -ODD0.d_max)
        a_r = _obey(u_r, f_r, ego_x, ego_v)
        a_e = np.where(entered, _obey(u_e, f_e, ego_x, ego_v), 0.0)
        for _ in range(SUB):
            ego_x, ego_v = _advance(ego_x, ego_v, acc[:, k], H, V)
            f_w, u_w = _advance(f_w, u_w, a_w, H, V)
            f_r, u_r = _advance(f_r, u_r, a_r, H, V)
            f_e_new, u_e_new = _advance(f_e, u_e, a_e, H, V)
            f_e, u_e = np.where(entered, f_e_new, f_e), np.where(entered, u_e_new, u_e)
            fronts = np.where(entered, np.maximum(np.maximum(f_w, f_r), f_e), np.maximum(f_w, f_r))
            min_gap = np.minimum(min_gap, ego_x - fronts)
        # the shadow of the followers' states (the entrant's once it is in) stays bound
        front_hi = np.where(entered, np.maximum(np.maximum(f_w, f_r), f_e), np.maximum(f_w, f_r))
        speed_hi = np.where(entered, np.maximum(np.maximum(u_w, u_r), u_e), np.maximum(u_w, u_r))
        still_bound &= flags(front_hi, speed_hi, still_bound)
    assert min_gap.min() >= -1e-9, min_gap.min()
    assert min_gap.min() < 0.05   # the boundary is reached: some come within centimetres
    assert still_bound.all()
