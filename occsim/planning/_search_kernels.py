"""numba kernel: one search expansion's children (lattice kinematics, feasibility, progress
cost, heuristic and duplicate keys) in one call. Reference: ``lattice.expand``,
``progress.max_progress_many`` and ``lattice.node_key``, with the same arithmetic in the same order
(the agreement test asserts equality)."""

from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.experimental import structref

# columns of a child state (X) and of its duplicate key (keys)
S, L, V_LON, V_LAT = 0, 1, 2, 3
STATE_COLS = 4
# columns of an action row
A_LON, A_LAT = 0, 1

# What stays fixed over one search, as one StructRef argument (built once per search).
SEARCH_FIELDS = (
    "actions",  # (m, 2) edge actions: longitudinal, lateral acceleration [m/s^2]
    "dt",  # [s] edge duration
    "v_lat_max",  # [m/s] lateral speed bound
    "cap_root",  # [m/s] the speed cap at the root (the heuristic's)
    "a_max",  # [m/s^2] the heuristic's top acceleration
    "res_s", "res_l", "res_v",  # duplicate-key resolutions [m], [m], [m/s]
)


@structref.register
class SearchStepType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class SearchStep(structref.StructRefProxy):
    """One search's fixed expansion data as one kernel argument (fields: ``SEARCH_FIELDS``)."""


structref.define_proxy(SearchStep, SearchStepType, list(SEARCH_FIELDS))


@njit(cache=True)
def expand_children(s, l, v, vl, cap, remaining, step):
    """The children of state (s, l, v, vl) that stay under ``cap`` and ``step.v_lat_max``
    (``step``: ``SearchStep``): (idx into actions, X (n, 4) s/l/v_lon/v_lat, cost (n,)
    progress forgone below the cap, h (n,) heuristic over ``remaining`` seconds, keys (n, 4)
    rounded s/l/v_lon/v_lat)."""
    actions, dt, v_lat_max, cap_root, a_max = step.actions, step.dt, step.v_lat_max, step.cap_root, step.a_max
    res_s, res_l, res_v = step.res_s, step.res_l, step.res_v
    m = actions.shape[0]
    idx = np.empty(m, dtype=np.int64)
    X = np.empty((m, STATE_COLS))
    cost = np.empty(m)
    h = np.empty(m)
    keys = np.empty((m, STATE_COLS), dtype=np.int64)
    n = 0
    for i in range(m):
        a = actions[i, A_LON]
        al = actions[i, A_LAT]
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
        X[n, S] = s1
        X[n, L] = l1
        X[n, V_LON] = v1
        X[n, V_LAT] = vl1
        cost[n] = max(cap * dt - (s1 - s), 0.0)
        if v1 >= cap_root:
            reach = cap_root * remaining
        else:
            t_acc = min(max(cap_root - v1, 0.0) / a_max, remaining)
            reach = v1 * t_acc + 0.5 * a_max * (t_acc * t_acc) + cap_root * (remaining - t_acc)
        h[n] = cap_root * remaining - reach
        keys[n, S] = np.int64(np.rint(s1 / res_s))
        keys[n, L] = np.int64(np.rint(l1 / res_l))
        keys[n, V_LON] = np.int64(np.rint(v1 / res_v))
        keys[n, V_LAT] = np.int64(np.rint(vl1 / res_v))
        n += 1
    return idx[:n], X[:n], cost[:n], h[:n], keys[:n]
