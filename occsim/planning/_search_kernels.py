"""numba kernel: one search expansion's children (lattice kinematics, feasibility, progress
cost, heuristic and duplicate keys) in one call. Reference: ``lattice.expand``,
``astar.max_progress_many`` and ``lattice.node_key``, with the same arithmetic in the same order
(the agreement test asserts equality)."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def expand_children(s, l, v, vl, actions, dt, cap, v_lat_max, cap_root, a_max, remaining, res_s, res_l, res_v):
    """The children of state (s, l, v, vl) that stay under ``cap`` and ``v_lat_max``:
    (idx into actions, X (n, 4) s/l/v_lon/v_lat, cost (n,) progress forgone below the cap,
    h (n,) heuristic over ``remaining`` seconds, keys (n, 4) rounded s/l/v_lon/v_lat)."""
    m = actions.shape[0]
    idx = np.empty(m, dtype=np.int64)
    X = np.empty((m, 4))
    cost = np.empty(m)
    h = np.empty(m)
    keys = np.empty((m, 4), dtype=np.int64)
    n = 0
    for i in range(m):
        a = actions[i, 0]
        al = actions[i, 1]
        v1 = v + a * dt
        ds = v * dt + 0.5 * a * dt * dt
        if v1 < 0:
            # braking to a stop inside the step: it stands still for the rest of it
            ds = v * v / (-2 * a) if a < 0 else 0.0
            v1 = 0.0
        vl1 = vl + al * dt
        if not v1 <= cap + 1e-9 or not abs(vl1) <= v_lat_max + 1e-9:
            continue
        s1 = s + ds
        l1 = l + (vl * dt + 0.5 * al * dt * dt)
        idx[n] = i
        X[n, 0] = s1
        X[n, 1] = l1
        X[n, 2] = v1
        X[n, 3] = vl1
        cost[n] = max(cap * dt - (s1 - s), 0.0)
        if v1 >= cap_root:
            reach = cap_root * remaining
        else:
            t_acc = min(max(cap_root - v1, 0.0) / a_max, remaining)
            reach = v1 * t_acc + 0.5 * a_max * (t_acc * t_acc) + cap_root * (remaining - t_acc)
        h[n] = cap_root * remaining - reach
        keys[n, 0] = np.int64(np.rint(s1 / res_s))
        keys[n, 1] = np.int64(np.rint(l1 / res_l))
        keys[n, 2] = np.int64(np.rint(v1 / res_v))
        keys[n, 3] = np.int64(np.rint(vl1 / res_v))
        n += 1
    return idx[:n], X[:n], cost[:n], h[:n], keys[:n]

