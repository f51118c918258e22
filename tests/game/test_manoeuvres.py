"""The manoeuvre family: kernel rollouts against the closed-form profiles, dynamic limits,
reaching Ω, and rejection on observed vehicles."""

import dataclasses

import numpy as np
import pytest

from _game_fixtures import context, corners, ego_poses, rects_overlap
from occsim.game.ego import EgoState
from occsim.game.manoeuvres import LONGITUDINALS, Longitudinal, RolloutStatus, roll_out
from occsim.game.observed import Observed
from occsim.game.safe_set import inv_safe_state


def _truck(ctx, s, v=12.0):
    return Observed.on_lanes(ctx.graph, ["truck"], [ctx.graph.index("E0_0")], [s], [v], [12.0], [2.5])


def _random_cases(rng, n):
    for _ in range(n):
        scene = str(rng.choice(["summit", "junction", "overtake"]))
        ctx = context(scene)
        if scene == "overtake":
            l = float(rng.choice([0.0, 3.5, rng.uniform(0, 3.5)]))
            vl = float(rng.uniform(-1.5, 1.5)) if 0.3 < l < 3.2 else 0.0
            ego = EgoState(float(rng.uniform(50, 1800)), l, float(rng.uniform(2, 20)), vl)
            obs = _truck(ctx, ego.s + float(rng.uniform(-20, 25))) if rng.random() < 0.7 else None
        else:
            ego = EgoState(float(rng.uniform(10, ctx.route.length - 80)), 0.0, float(rng.uniform(0, ctx.v_cap)))
            obs = None
        yield ctx, ego, obs


def test_kernel_rollouts_match_closed_form():
    """Agreement: every kernel rollout equals the manoeuvre's closed-form profile."""
    rng = np.random.default_rng(11)
    n_cmp = 0
    for ctx, ego, obs in _random_cases(rng, 120):
        ro = roll_out(ego, obs, ctx)
        for m, man in enumerate(ro.manoeuvres):
            n = int(ro.n_steps[m])
            if n == 0:
                continue
            t = np.arange(n) * ro.dt
            s, l, v, vl = man.states(ego, t)
            if ro.status[m] in (RolloutStatus.FEASIBLE, RolloutStatus.DUPLICATE):
                np.testing.assert_allclose(ro.s[m, :n], s, atol=1e-9)
                np.testing.assert_allclose(ro.l[m, :n], l, atol=1e-9)
                np.testing.assert_allclose(ro.v_lon[m, :n], v, atol=1e-9)
                np.testing.assert_allclose(ro.v_lat[m, :n], vl, atol=1e-9)
                n_cmp += 1
    assert n_cmp > 150


def test_feasible_rollouts_respect_limits_and_end_in_omega():
    rng = np.random.default_rng(12)
    n_feas = 0
    for ctx, ego, obs in _random_cases(rng, 100):
        ro = roll_out(ego, obs, ctx)
        lim = ctx.limits
        for m in np.nonzero(ro.feasible)[0]:
            man = ro.manoeuvres[m]
            n_feas += 1
            t = np.arange(0, ro.n_steps[m] * ro.dt, 0.01)
            s, l, v, vl = man.states(ego, t)
            a_lon = np.diff(v) / 0.01
            a_lat = np.diff(vl) / 0.01
            assert np.all(a_lon >= lim.a_lon_min - 1e-6) and np.all(a_lon <= lim.a_lon_max + 1e-6)
            assert np.all(np.hypot(a_lon, a_lat) <= lim.a_total + 0.05)
            assert np.all(np.abs(a_lat) <= ctx.manoeuvres.a_lat + 0.05)
            assert np.all(v >= 0) and np.all(v <= max(ctx.v_cap, ego.v_lon) + 1e-9)
            assert np.all(np.abs(np.arctan2(vl, np.maximum(v, 1e-9))[v > 0.5]) <= ctx.manoeuvres.psi_max + 1e-6)
            k = int(ro.omega_step[m])
            at_omega = EgoState(float(ro.s[m, k]), float(ro.l[m, k]), float(ro.v_lon[m, k]), float(ro.v_lat[m, k]),
                                t=ego.t + k * ro.dt)
            assert inv_safe_state(at_omega, obs, ctx)
            for j in range(k):   # the first state in Ω
                before = EgoState(float(ro.s[m, j]), float(ro.l[m, j]), float(ro.v_lon[m, j]),
                                  float(ro.v_lat[m, j]), t=ego.t + j * ro.dt)
                assert not inv_safe_state(before, obs, ctx)
            last = int(ro.n_steps[m]) - 1
            assert ro.v_lon[m, last] == 0.0 and ro.v_lat[m, last] == 0.0
            if k > 0:
                assert ro.l[m, last] == pytest.approx(man.l_target, abs=1e-9)
    assert n_feas > 80


def _truck_reach(x0, v, d_obs, t):
    """Centre and length of the box the truck (12 m, heading +x) may occupy at times t: from
    braking at d_obs since t = 0 to keeping its speed [m]."""
    far = v * t
    near = np.where(t < v / d_obs, v * t - 0.5 * d_obs * t * t, v * v / (2 * d_obs))
    return x0 + 0.5 * (near + far), 12.0 + far - near


def test_rejected_exactly_when_touching_observed_vehicles():
    """Feasible rollouts never overlap any position the truck's prediction allows before Ω
    (anywhere from braking at d_obs to keeping its speed; nor after Ω, unless the truck is a
    follower behind the ego in its lane); rollouts rejected for collision do overlap it (exact
    rectangles, 0.01 s sampling)."""
    ctx = context("overtake")
    d_obs = ctx.odd.d_obs
    rng = np.random.default_rng(13)
    n_coll = n_free = 0
    for _ in range(60):
        ego = EgoState(float(rng.uniform(100, 1500)), float(rng.choice([0.0, 3.5, 2.0])), float(rng.uniform(6, 18)),
                       float(rng.choice([0.0, -1.0])))
        truck = _truck(ctx, ego.s + float(rng.uniform(-18, 22)))
        ro = roll_out(ego, truck, ctx)
        for m, man in enumerate(ro.manoeuvres):
            if ro.status[m] not in (RolloutStatus.FEASIBLE, RolloutStatus.COLLISION):
                continue
            t_end = ro.omega_step[m] * ro.dt
            t = np.arange(0, t_end + 1e-9, 0.01)
            s, l, v, vl = man.states(ego, t)
            x, y, h = ego_poses(ctx, s, l, v, vl)
            pred = truck.predict(0.0)
            ego_box = corners(x, y, h, 4.5, 1.8)
            tx, tlen = _truck_reach(pred.x[0], pred.speed[0], d_obs, t)
            overlap = rects_overlap(ego_box, corners(tx, pred.y[0] + 0 * t, 0 * t, tlen, 2.5)).any()
            if ro.status[m] == RolloutStatus.FEASIBLE:
                assert not overlap
                n_free += 1
            elif overlap:
                n_coll += 1
    assert n_free > 40 and n_coll > 10, (n_free, n_coll)


def test_merge_ahead_waits_until_clear_of_the_truck():
    ctx = context("overtake")
    alongside = EgoState(300.0, 3.5, 12.0)
    ro = roll_out(alongside, _truck(ctx, 300.0), ctx)
    acc = [m for m, man in enumerate(ro.manoeuvres) if man.longitudinal is Longitudinal.MAX_ACCEL and man.l_target == 0.0][0]
    assert ro.status[acc] == RolloutStatus.FEASIBLE
    man = ro.manoeuvres[acc]
    assert man.lat_delay >= 1.0

    def hits(m):
        t = np.arange(0, m.t_omega, 0.01)
        s, l, v, vl = m.states(alongside, t)
        x, y, h = ego_poses(ctx, s, l, v, vl)
        return rects_overlap(corners(x, y, h, 4.5, 1.8), corners(300.0 + 12.0 * t, -1.75 + 0 * t, 0 * t, 12.0, 2.5)).any()

    assert not hits(man)
    # turning in at once would cut into the truck; the wait is at most 0.75 s longer than the
    # exact earliest clear start (the Frenet timing keeps 0.3 m / 0.5 m clearances, plus the
    # step's travel by which the rollout's own swept-box check grows the boxes)
    assert hits(dataclasses.replace(man, lat_delay=0.0))
    exact = min(d for d in np.arange(0.0, man.lat_delay + 1e-9, 0.1)
                if not hits(dataclasses.replace(man, lat_delay=d)))
    assert exact <= man.lat_delay <= exact + 0.75
    free = roll_out(alongside, None, ctx)
    assert free.manoeuvres[acc].lat_delay == 0.0
    # staying in the oncoming lane can never reach Ω
    stay = [m for m, man in enumerate(ro.manoeuvres) if man.l_target == 3.5]
    assert stay and all(ro.status[m] == RolloutStatus.NO_OMEGA for m in stay)


def test_lane_keeping_in_omega_collapses_to_braking():
    """In Ω already, every lane-keeping profile is the Ω policy: brake to a stop now."""
    ctx = context("summit")
    ro = roll_out(EgoState(100.0, 0.0, 30.0), None, ctx)
    assert list(ro.status) == [RolloutStatus.FEASIBLE] + [RolloutStatus.DUPLICATE] * (len(LONGITUDINALS) - 1)
    assert ro.s[0, ro.n_steps[0] - 1] == pytest.approx(100.0 + 30.0 ** 2 / 16.0)
