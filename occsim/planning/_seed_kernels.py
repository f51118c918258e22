"""numba kernels: the search's seed families as whole (m, n, 2) action arrays (rows: seeds,
columns: steps, last axis: a_lon, a_lat [m/s^2]), and the seeds' kinematics.

Reference: ``seeds_reference`` (plain Python lists of tuples) and
``seeds_reference.seed_plans_reference``, with the same arithmetic in the same order and the
same tie-breaks (``max`` and ``min`` keep the first of equals), so the arrays are equal bit
for bit (tests/planning/test_seeds_agreement.py).

Every family writes its seeds into ``out`` from row ``row`` on and returns the next free row;
the speed cap along the route is the piecewise-constant ``PlanningContext.speed_limit`` given
as its ``starts`` [m] and ``values`` [m/s] (``limit_starts``, ``limit_values``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

A_LON, A_LAT = 0, 1   # last axis of an action array
TOL = 1e-9            # the references' slack on speed bounds and lattice membership


@njit(cache=True, inline="always")
def _cap_at(starts, values, s):
    """``PlanningContext.speed_limit``: bisect_right on ``starts``, clamped to the lanes."""
    lo, hi = 0, starts.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if s < starts[mid]:
            hi = mid
        else:
            lo = mid + 1
    return values[min(max(lo - 1, 0), values.shape[0] - 1)]


@njit(cache=True, inline="always")
def _lon_step(s, v, a, dt):
    """``lattice.lon_step``."""
    v1 = v + a * dt
    ds = v * dt + 0.5 * a * dt * dt
    if v1 < 0:
        ds = v * v / (-2 * a) if a < 0 else 0.0
        v1 = 0.0
    return s + ds, v1


@njit(cache=True)
def _a_lon_towards(a_lon, dt, v, want, cap):
    """The largest lattice acceleration not above ``want`` that keeps the speed in [0, cap];
    else the one that ends nearest rest (the first of equals)."""
    best, found = 0.0, False
    for a in a_lon:
        v1 = v + a * dt
        if a <= want + TOL and v1 <= cap + TOL and v1 >= -TOL:
            if not found or a > best:
                best, found = a, True
    if found:
        return best
    best, best_key = a_lon[0], abs(v + a_lon[0] * dt)
    for a in a_lon[1:]:
        key = abs(v + a * dt)
        if key < best_key:
            best, best_key = a, key
    return best


@njit(cache=True)
def _lon_profile(s, v, want, n, a_lon, dt, starts, values, acc, s_at, v_at):
    """n accelerations towards ``want`` under the cap into ``acc``, and the (s, v_lon) after
    each into ``s_at``, ``v_at``."""
    for k in range(n):
        a = _a_lon_towards(a_lon, dt, v, want, _cap_at(starts, values, s))
        acc[k] = a
        s, v = _lon_step(s, v, a, dt)
        s_at[k] = s
        v_at[k] = v


@njit(cache=True)
def _lateral_step(l, v, target, a_lat, dt, v_lat_max, a_stop):
    """The lattice lateral acceleration that heads for ``target`` fastest without overshoot."""
    best, best_err = 0.0, np.inf
    for a in a_lat:
        v1 = v + a * dt
        if abs(v1) > v_lat_max + TOL:
            continue
        l1 = l + v * dt + 0.5 * a * dt * dt
        sign = 1.0 if v1 > 0 else -1.0 if v1 < 0 else 0.0
        stop = l1 + sign * v1 * v1 / (2 * a_stop)
        err = abs(stop - target) + 1e-3 * abs(a)
        if err < best_err - 1e-12:
            best, best_err = a, err
    return best


@njit(cache=True)
def _lat_profile(l, vl, target, n, a_lat, dt, v_lat_max, out):
    """n lateral accelerations towards ``target`` into ``out``."""
    a_stop = 0.0
    for x in a_lat:
        if abs(x) > a_stop:
            a_stop = abs(x)
    if a_stop == 0.0:
        a_stop = 1.0
    for k in range(n):
        a = _lateral_step(l, vl, target, a_lat, dt, v_lat_max, a_stop)
        out[k] = a
        l, vl = l + (vl * dt + 0.5 * a * dt * dt), vl + a * dt


@njit(cache=True)
def slow_then_go_into(out, row, s, v, firsts, go, a_lon, dt, starts, values):
    """``slow_then_go_seeds``: for each of ``firsts`` and every m from 1 to n - 1, m steps
    towards it, then towards ``go``; no lateral motion."""
    n = out.shape[1]
    acc, s_at, v_at = np.empty(n), np.empty(n), np.empty(n)
    rest, rs, rv = np.empty(n), np.empty(n), np.empty(n)
    for first in firsts:
        _lon_profile(s, v, first, n - 1, a_lon, dt, starts, values, acc, s_at, v_at)
        for m in range(1, n):
            _lon_profile(s_at[m - 1], v_at[m - 1], go, n - m, a_lon, dt, starts, values, rest, rs, rv)
            for k in range(m):
                out[row, k, A_LON] = acc[k]
            for k in range(n - m):
                out[row, m + k, A_LON] = rest[k]
            out[row, :, A_LAT] = 0.0
            row += 1
    return row


@njit(cache=True)
def _in(a, values):
    for x in values:
        if a == x:
            return True
    return False


@njit(cache=True)
def creep_into(out, row, v0, room, speeds, brake, up, a_lon, dt):
    """``creep_seeds`` for a finite ``room`` (the caller has checked that ``up`` > 0 and that
    ``brake`` and 2 * ``brake`` are lattice accelerations): per creep speed the last three
    holds that still stop by the line, longest first, each once in the family."""
    n = out.shape[1]
    start = row
    fits = np.empty((n + 1, n))
    for c in speeds:
        n_fit = 0
        for hold in range(n + 1):
            s, v, held = 0.0, v0, 0
            for k in range(n):
                if held < hold and abs(v - c) > TOL:
                    a = up if v < c else 2 * brake
                    if (v < c and v + a * dt > c + TOL) or (v > c and v + a * dt < c - TOL):
                        a = (c - v) / dt
                        if not _in(a, a_lon):
                            a = up if v < c else 2 * brake
                elif held < hold:
                    a, held = 0.0, held + 1
                else:
                    x = -v / dt
                    a = (x if x > brake else brake) + 0.0   # no -0.0 in a plan
                    if not _in(a, a_lon):
                        a = brake
                y = v + a * dt
                v1 = 0.0 if 0.0 > y else y
                s += 0.5 * (v + v1) * dt
                v = v1
                fits[n_fit, k] = a
            if s + v * v / (-2 * brake) <= room + TOL:
                n_fit += 1
            else:
                break
        for j in range(n_fit - 1, max(n_fit - 4, -1), -1):
            dup = False
            for r in range(start, row):
                same = True
                for k in range(n):
                    if out[r, k, A_LON] != fits[j, k]:
                        same = False
                        break
                if same:
                    dup = True
                    break
            if not dup:
                out[row, :, A_LON] = fits[j]
                out[row, :, A_LAT] = 0.0
                row += 1
    return row


@njit(cache=True)
def lateral_into(out, row, s, l, v, vl, targets, wants, a_lon, a_lat, dt, v_lat_max, starts, values):
    """``lateral_seeds``: per target, its lateral profile with each of the longitudinal
    profiles towards ``wants``."""
    n = out.shape[1]
    lons = np.empty((wants.shape[0], n))
    s_at, v_at, lat = np.empty(n), np.empty(n), np.empty(n)
    for w in range(wants.shape[0]):
        _lon_profile(s, v, wants[w], n, a_lon, dt, starts, values, lons[w], s_at, v_at)
    for target in targets:
        _lat_profile(l, vl, target, n, a_lat, dt, v_lat_max, lat)
        for w in range(wants.shape[0]):
            out[row, :, A_LON] = lons[w]
            out[row, :, A_LAT] = lat
            row += 1
    return row


@njit(cache=True)
def edge_out_into(out, row, s, l, v, vl, targets, pairs, holds, commit, small, a_lon, a_lat, dt, v_lat_max,
                  starts, values):
    """``edge_out_seeds`` (the caller has checked ``small`` > 0, the root at rest laterally
    and kept the ``pairs`` that fit the horizon): per target, hold and pair count, the creep
    prefix then each ``commit`` acceleration with the move to the target."""
    n = out.shape[1]
    longest = 0
    for p in pairs:
        longest = max(longest, 2 * p)
    acc = np.empty((holds.shape[0], longest))
    c_s = np.empty((holds.shape[0], longest))
    c_v = np.empty((holds.shape[0], longest))
    for h in range(holds.shape[0]):
        _lon_profile(s, v, holds[h], longest, a_lon, dt, starts, values, acc[h], c_s[h], c_v[h])
    lat_c, lat_l, lat_v = np.empty(longest), np.empty(longest + 1), np.empty(longest + 1)
    lat, lon, s_at, v_at = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    for target in targets:
        x = target - l
        d = 1.0 if x > 0 else -1.0 if x < 0 else 0.0 if x == 0 else x   # np.sign
        cl, cvl = l, vl
        lat_l[0], lat_v[0] = cl, cvl
        for k in range(longest):
            al = d * small if k % 2 == 0 else -d * small
            lat_c[k] = al
            cl, cvl = cl + (cvl * dt + 0.5 * al * dt * dt), cvl + al * dt
            lat_l[k + 1], lat_v[k + 1] = cl, cvl
        for h in range(holds.shape[0]):
            for p in pairs:
                m = 2 * p
                _lat_profile(lat_l[m], lat_v[m], target, n - m, a_lat, dt, v_lat_max, lat)
                for want in commit:
                    _lon_profile(c_s[h, m - 1], c_v[h, m - 1], want, n - m, a_lon, dt, starts, values, lon, s_at, v_at)
                    for k in range(m):
                        out[row, k, A_LON] = acc[h, k]
                        out[row, k, A_LAT] = lat_c[k]
                    for k in range(n - m):
                        out[row, m + k, A_LON] = lon[k]
                        out[row, m + k, A_LAT] = lat[k]
                    row += 1
    return row


@njit(cache=True)
def seed_rollouts(s, l, v, vl, acts, dt):
    """The seeds' states after each step, (m, n, 4) s, l, v_lon, v_lat (``lattice.edge_ends``
    step by step), and the arc length at the start of each step, (m, n)."""
    m, n = acts.shape[0], acts.shape[1]
    X = np.empty((m, n, 4))
    s_from = np.empty((m, n))
    for i in range(m):
        cs, cl, cv, cvl = s, l, v, vl
        for k in range(n):
            s_from[i, k] = cs
            a, al = acts[i, k, A_LON], acts[i, k, A_LAT]
            cs, cv = _lon_step(cs, cv, a, dt)
            cl, cvl = cl + (cvl * dt + 0.5 * al * dt * dt), cvl + al * dt
            X[i, k, 0], X[i, k, 1], X[i, k, 2], X[i, k, 3] = cs, cl, cv, cvl
    return X, s_from


@njit(cache=True)
def row_totals(cost):
    """Each row's sum, added left to right from 0.0 (as a Python loop would)."""
    out = np.empty(cost.shape[0])
    for i in range(cost.shape[0]):
        g = 0.0
        for k in range(cost.shape[1]):
            g += cost[i, k]
        out[i] = g
    return out
