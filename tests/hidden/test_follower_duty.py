"""The follower duty's predicate (docs/DESIGN.md §1.2, duty history) by simulation: a follower
in a compliant state that brakes at d_max after the reaction delay never touches the ego, for
random ego speed profiles and the ego's hardest braking; followers that obey the rule at ticks
(any acceleration, braking at d_max when it would otherwise stop beyond the ego's stopping
point) stay compliant at every tick; the ego's stopping point never moves back.

Continuous time is sampled every 5 ms with exact constant-acceleration kinematics (stops and
the speed cap taken where they happen within a sample)."""

import numpy as np
import pytest

from occsim.hidden.follower_duty import duty_compliant, ego_stopping_point, follower_stopping_point
from occsim.odd import ODD

ODD0 = ODD()
EGO_BRAKE = 8.0     # |a_lon_min| of the ego (docs/DESIGN.md §1.13)
V = 30.0            # the lanes' top speed [m/s]
TICK = 0.1
DELAY = 0.1         # DangerParams.follower_delay
H = 0.005           # sampling step [s]
SUB = round(TICK / H)


def _advance(x, v, a, h, v_cap):
    """Exact motion over h at acceleration a, stopping at 0 and holding at v_cap."""
    x, v, a = np.broadcast_arrays(np.asarray(x, float), np.asarray(v, float), np.asarray(a, float))
    x, v = x.copy(), v.copy()
    up = a > 0
    dn = a < 0
    # accelerating: up to the cap, then at the cap
    t_up = np.where(up, np.clip((v_cap - v) / np.where(up, a, 1.0), 0.0, h), 0.0)
    # braking: down to a stop
    t_dn = np.where(dn, np.clip(v / np.where(dn, -a, 1.0), 0.0, h), 0.0)
    t_acc = np.where(up, t_up, np.where(dn, t_dn, h))
    x_new = x + v * t_acc + 0.5 * a * t_acc * t_acc
    v_new = v + a * t_acc
    x_new = x_new + np.where(up, v_new * (h - t_acc), np.where(dn, 0.0, 0.0))
    v_new = np.where(dn, np.maximum(v_new, 0.0), np.minimum(v_new, v_cap))
    return x_new, v_new


def _ego_profiles(rng, n, n_ticks):
    """Random per-tick ego accelerations in [-8, 4]; a quarter brake at -8 throughout (the
    worst case for a follower) and a quarter hold a random number of ticks before braking."""
    acc = rng.uniform(-EGO_BRAKE, 4.0, size=(n, n_ticks))
    q = n // 4
    acc[:q] = -EGO_BRAKE
    starts = rng.integers(0, n_ticks // 2, size=q)
    acc[q:2 * q] = np.where(np.arange(n_ticks)[None, :] < starts[:, None], 0.0, -EGO_BRAKE)
    return acc


def _compliant(front, speed, rear, ego_speed, delay=DELAY):
    return np.array([duty_compliant(f, u, r, w, ODD0, delay, V, EGO_BRAKE)
                     for f, u, r, w in zip(front, speed, rear, ego_speed)])


def _boundary_followers(rng, n, rear, ego_speed, slack_max=0.3, delay=DELAY):
    """Followers placed at most slack_max behind the farthest compliant front at their speed."""
    u = rng.uniform(0.0, V, size=n)
    reach = np.array([follower_stopping_point(0.0, ui, ODD0, delay, V) for ui in u])
    limit = np.minimum(rear, ego_stopping_point(rear, ego_speed, EGO_BRAKE) - reach)
    return limit - rng.uniform(0.0, slack_max, size=n), u


@pytest.mark.parametrize("delay", [DELAY, 0.0])
def test_compliant_follower_braking_never_touches_the_ego(delay):
    """The lemma of §1.2: from a compliant state, accelerating at a_max for the delay and then
    braking at d_max keeps the follower's front behind the ego's rear for ever, whatever the
    ego does. The followers start within 0.3 m of the compliance boundary, so a predicate 10 %
    optimistic about the follower's braking fails this (tried in a scratch copy)."""
    rng = np.random.default_rng(19)
    n, n_ticks = 3000, 140
    ego_v = rng.uniform(0.0, V, size=n)
    ego_x = np.zeros(n)
    front, u = _boundary_followers(rng, n, ego_x, ego_v, delay=delay)
    assert _compliant(front, u, ego_x, ego_v, delay).all()
    acc = _ego_profiles(rng, n, n_ticks)
    min_gap = ego_x - front
    for k in range(n_ticks):
        for _ in range(SUB):
            ego_x, ego_v = _advance(ego_x, ego_v, acc[:, k], H, V)
            t = k * TICK
            a_f = np.full(n, ODD0.a_max if t < delay - 1e-12 else -ODD0.d_max)
            front, u = _advance(front, u, a_f, H, V)
            min_gap = np.minimum(min_gap, ego_x - front)
    assert (u == 0.0).all(), "every follower has stopped within the simulated time"
    assert min_gap.min() >= -1e-9
    # the boundary is reached: some followers end up within a few centimetres of the ego
    assert min_gap.min() < 0.05


def test_rule_obeying_followers_stay_compliant_at_every_tick():
    """Adversarial followers that obey the rule at ticks (a random acceleration, replaced by
    braking at d_max whenever the state after the tick would stop beyond the ego's current
    stopping point, as ``sim/pursuers.py: next_speed`` does: no reaction delay, no credit for
    the ego's motion) stay compliant without delay at every tick and never touch the ego
    between ticks. (Compliance *with* the delay is not kept so: near the speed cap braking
    for a tick lengthens the delayed stopping distance, by 1.41 m from 30 m/s; the delayed form
    is the binding condition only, §1.2.)"""
    rng = np.random.default_rng(1919)
    n, n_ticks = 1500, 100
    ego_v = rng.uniform(0.0, V, size=n)
    ego_x = np.zeros(n)
    front, u = _boundary_followers(rng, n, ego_x, ego_v, slack_max=20.0, delay=0.0)
    acc = _ego_profiles(rng, n, n_ticks)
    min_gap = ego_x - front
    braked = 0
    for k in range(n_ticks):
        assert _compliant(front, u, ego_x, ego_v, 0.0).all(), f"a rule-obeying follower is not compliant at tick {k}"
        a_f = rng.uniform(-ODD0.d_max, ODD0.a_max, size=n)
        f_try, u_try = _advance(front, u, a_f, TICK, V)
        bad = ~_compliant(f_try, u_try, ego_x, ego_v, 0.0)
        a_f = np.where(bad, -ODD0.d_max, a_f)
        braked += int(bad.sum())
        for _ in range(SUB):
            ego_x, ego_v = _advance(ego_x, ego_v, acc[:, k], H, V)
            front, u = _advance(front, u, a_f, H, V)
            min_gap = np.minimum(min_gap, ego_x - front)
    assert braked > n, "the rule must bind often for this test to mean anything"
    assert min_gap.min() >= -1e-9


def test_ego_stopping_point_never_moves_back():
    rng = np.random.default_rng(7)
    n, n_ticks = 2000, 80
    x, v = np.zeros(n), rng.uniform(0.0, V, size=n)
    acc = _ego_profiles(rng, n, n_ticks)
    s_prev = ego_stopping_point(x, v, EGO_BRAKE)
    for k in range(n_ticks):
        for _ in range(SUB):
            x, v = _advance(x, v, acc[:, k], H, V)
            s_now = ego_stopping_point(x, v, EGO_BRAKE)
            assert (s_now >= s_prev - 1e-9).all()
            s_prev = s_now


def test_cut_in_is_not_bound():
    """The ego cutting in 2 m ahead of a follower at 20 m/s, both at 20 m/s, then stopping:
    the follower is not compliant (it needs 2 m of reaction run plus the same braking), and a
    stopped ego 20 m ahead of a 30 m/s follower is not either; 80 m ahead it is."""
    assert not duty_compliant(-2.0, 20.0, 0.0, 20.0, ODD0, DELAY, V, EGO_BRAKE)
    assert duty_compliant(-2.0, 20.0, 0.0, 20.0, ODD0, 0.0, V, EGO_BRAKE)   # without the delay it is
    assert not duty_compliant(-20.0, 30.0, 0.0, 0.0, ODD0, DELAY, V, EGO_BRAKE)
    assert duty_compliant(-60.0, 30.0, 0.0, 0.0, ODD0, DELAY, V, EGO_BRAKE)  # 3 + 56.25 m needed
    assert not duty_compliant(-59.0, 30.0, 0.0, 0.0, ODD0, DELAY, V, EGO_BRAKE)
    assert not duty_compliant(0.1, 0.0, 0.0, 30.0, ODD0, DELAY, V, EGO_BRAKE)  # ahead of the rear


def test_harder_braking_follower_is_never_bound():
    """With d_max above the ego's braking, stopping points alone do not keep the follower off
    the ego: ego 10 m/s braking at 8, follower 20 m/s braking at 32 m/s^2 (no delay), 0.5 m
    behind, stops 0.5 m short of the ego's stopping point yet meets the ego after 0.42 s."""
    odd = ODD(d_max=32.0)
    assert follower_stopping_point(-0.5, 20.0, odd, 0.0, V) <= ego_stopping_point(0.0, 10.0, EGO_BRAKE)
    t = np.linspace(0.0, 0.6, 601)
    gap = (10 * t - 4 * t * t) - (-0.5 + 20 * t - 16 * t * t)
    assert gap.min() < -1.5
    assert not duty_compliant(-0.5, 20.0, 0.0, 10.0, odd, 0.0, V, EGO_BRAKE)


def test_bad_state_is_refused():
    with pytest.raises(ValueError, match="speed >= 0"):
        duty_compliant(-1.0, -2.0, 0.0, 0.0, ODD0, DELAY, V, EGO_BRAKE)
