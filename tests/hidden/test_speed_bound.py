"""The kinematic bounds behind the hidden set: soundness against simulated admissible
trajectories, tightness against the extremal ones, and the numba twins."""

import numpy as np

from occsim.hidden import kernels as K
from occsim.hidden.speed_bound import max_displacement, min_displacement, speed_bound

A_MAX, D_MAX = 4.0, 8.0


def simulate(rng, n, T, v0, cap, pieces=12):
    """Exact integration of piecewise-constant accelerations in [-D_MAX, A_MAX] (a third of
    the pieces at the extremes), speed clipped to [0, cap]. Returns (distance, final speed)."""
    x, v = np.zeros(n), v0.copy()
    cuts = np.sort(rng.random((n, pieces - 1)), axis=1) * T[:, None]
    edges = np.column_stack([np.zeros(n), cuts, T])
    for k in range(pieces):
        h = edges[:, k + 1] - edges[:, k]
        a = rng.uniform(-D_MAX, A_MAX, n)
        ext = rng.random(n)
        a = np.where(ext < 0.2, A_MAX, np.where(ext < 0.3, -D_MAX, np.where(ext < 0.4, 0.0, a)))
        with np.errstate(divide="ignore", invalid="ignore"):
            tc = np.where(a > 0, (cap - v) / a, np.where(a < 0, v / -a, np.inf))
        tc = np.clip(tc, 0.0, h)
        v_end = np.where(tc < h, np.where(a > 0, cap, 0.0), v + a * h)
        x += v * tc + 0.5 * a * tc * tc + v_end * (h - tc)
        v = np.clip(v_end, 0.0, cap)
    return x, v


def test_bound_holds_for_200k_random_admissible_trajectories():
    rng = np.random.default_rng(0)
    n = 200_000
    T = rng.uniform(0.05, 12.0, n)
    v0 = np.where(rng.random(n) < 0.4, 0.0, rng.uniform(0, 30, n))
    D, v = simulate(rng, n, T, v0, np.full(n, np.inf))
    bound = speed_bound(D, T, A_MAX)
    assert np.all(v <= bound * (1 + 1e-12) + 1e-9)
    # the bound is not vacuous: many trajectories come within 5 % of it
    assert np.mean(v >= 0.95 * bound) > 0.02


def test_bound_is_attained_by_the_extremal_trajectories():
    D, T = np.meshgrid(np.linspace(0.05, 120.0, 80), np.linspace(0.02, 12.0, 80))
    v = speed_bound(D, T, A_MAX)
    # simulate the extremal history in 4000 exact steps: full throttle for as long as the
    # final speed allows, at rest before
    steps = 4000
    h = T / steps
    t_run = np.minimum(v / A_MAX, T)
    x = np.zeros_like(D)
    for k in range(steps):
        t_mid_start = k * h
        start = np.maximum(t_mid_start, T - t_run)  # the run occupies the last t_run seconds
        dur = np.clip(t_mid_start + h - start, 0.0, h)
        v_start = np.maximum(v - A_MAX * (T - start), 0.0)
        x += v_start * dur + 0.5 * A_MAX * dur ** 2
    np.testing.assert_allclose(x, D, rtol=1e-6)
    # one percent faster would have needed more room than D
    assert np.all(min_displacement(1.01 * v, T, A_MAX) > D)
    np.testing.assert_allclose(min_displacement(v, T, A_MAX), D, rtol=1e-12)


def test_bound_branches_limits_and_monotonicity():
    a = A_MAX
    np.testing.assert_allclose(speed_bound(50.0, 2.0, a), 50 / 2 + a * 2 / 2)        # D >= a T^2/2
    np.testing.assert_allclose(speed_bound(10.0, 5.0, a), np.sqrt(2 * a * 10.0))      # D <  a T^2/2
    np.testing.assert_allclose(speed_bound(8.0, 2.0, a), 8.0, rtol=1e-12)           # the seam: both 8
    assert speed_bound(5.0, 0.0, a, 13.0) == 13.0   # no history: only the cap
    assert speed_bound(-1.0, 3.0, a, 13.0) == 0.0   # no room to move: standing still
    assert speed_bound(1e6, 1.0, a, 13.0) == 13.0
    D, T = np.meshgrid(np.linspace(0, 100, 201), np.linspace(0.01, 10, 201), indexing="ij")
    v = speed_bound(D, T, a)
    assert np.all(np.diff(v, axis=0) >= -1e-12)  # nondecreasing in D
    assert np.all(np.diff(v, axis=1) <= 1e-12)   # nonincreasing in T


def test_bound_is_tighter_than_the_design_note_bound():
    D, T = np.meshgrid(np.linspace(0.1, 100, 100), np.linspace(0.05, 10, 100))
    ours = speed_bound(D, T, A_MAX)
    design = np.sqrt((D / T) ** 2 + 2 * A_MAX * D)
    assert np.all(ours <= design + 1e-12)
    assert np.mean(ours < 0.9 * design) > 0.25
    # behind a 25 m occlusion (22 m of room for a 3 m car) seen 2 s ago: 15 m/s, not 17.2
    np.testing.assert_allclose([speed_bound(22.0, 2.0, A_MAX), np.sqrt(11.0 ** 2 + 8 * 22)], [15.0, 17.2337], rtol=1e-5)


def test_max_displacement_is_sound_and_attained():
    rng = np.random.default_rng(1)
    n = 100_000
    T = rng.uniform(0.01, 6.0, n)
    cap = rng.choice([8.0, 15.0, 30.0], n)
    v0 = rng.random(n) * cap
    x, _ = simulate(rng, n, T, v0, cap)
    reach = max_displacement(v0, T, A_MAX, cap)
    assert np.all(x <= reach + 1e-9)
    # full throttle until the cap, then hold it, covers exactly the reach
    t1 = np.minimum((cap - v0) / A_MAX, T)
    np.testing.assert_allclose(reach, v0 * t1 + 0.5 * A_MAX * t1 ** 2 + cap * (T - t1))
    np.testing.assert_allclose(max_displacement(10.0, 1.0, A_MAX, 30.0), 12.0)
    np.testing.assert_allclose(max_displacement(14.0, 1.0, A_MAX, 15.0), 14 * 0.25 + 2 * 0.0625 + 15 * 0.75)
    assert max_displacement(5.0, -1.0, A_MAX, 15.0) == 0.0


def test_numba_twins_agree_with_numpy():
    D, T = np.meshgrid(np.concatenate([[-1.0, 0.0], np.linspace(1e-3, 150, 97)]),
                       np.concatenate([[-1.0, 0.0], np.linspace(1e-3, 12, 97)]))
    ref = speed_bound(D, T, A_MAX)
    twin = np.vectorize(lambda d, t: K.speed_bound1(d, t, A_MAX))(D, T)
    np.testing.assert_allclose(twin, ref, rtol=1e-13, atol=0)
    v0, cap = np.meshgrid(np.linspace(0, 35, 36), np.array([8.0, 15.0, 30.0]))
    for tau in (0.0, 0.1, 0.5, 3.0):
        ref = max_displacement(v0, tau, A_MAX, cap)
        twin = np.vectorize(lambda v, c: K.max_disp1(v, tau, A_MAX, c))(v0, cap)
        np.testing.assert_allclose(twin, ref, rtol=1e-13, atol=1e-13)
