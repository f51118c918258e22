"""numba kernel: the A* node loop of ``astar._Search`` (pop, lazy check, duplicate pruning,
expansion, branch and bound on complete plans, push), for a planner whose node check is a
kernel too (``_node_checks.check_node``).

Reference: ``astar._Search.run`` and ``expand``, with the same arithmetic in the same order
and the same tie-breaking (a push counter), so both return the same plan, bit for bit
(``tests/planning/test_astar_kernel.py``).

A node is a slot of the node store (``_node_store``). A pushed child takes a slot at once
(its values are all it has until it is popped and checked). The seeds come first, as in the
Python search; their plans' kinematics and costs are still computed in Python.
"""

from __future__ import annotations

import heapq

import numpy as np
from numba import njit, types
from numba.experimental import structref
from numba.typed import Dict

from occsim.planning import _search_kernels as SK
from occsim.planning._clearance_kernels import lane_penalties_kernel
from occsim.planning._node_checks import check_node
from occsim.planning._node_store import (F_ALAT, F_ALON, F_G, F_L, F_S, F_T, F_V, F_VL, I_CHECKED, I_K, I_KL, I_KS,
                                         I_KV, I_KVL, I_PARENT, N_F, N_I)

# what the kernel returns as the plan (``status``)
RES_POPPED = 0       # a complete node was popped (horizon 0)
RES_INCUMBENT = 1    # the best complete plan found (a seed's or the loop's)
RES_PARTIAL = 2      # no complete plan: the deepest cheapest checked node
RES_NONE = 3         # not even one checked node past the root

# What stays fixed over one search besides ``SearchStep``: the speed limit, the lane
# penalties, the tail's credit (``astar._Search.tail_cost``) and the budgets.
ENV_FIELDS = (
    "n_steps", "max_expansions", "max_checks",
    "limit_starts", "limit_values",      # speed limit steps along the route [m], [m/s]
    "lane_start_s", "lane_width", "half_width",   # lane penalties (``clearance.lane_penalties``)
    "tail_s", "brake",                   # [s] tail; hardest lattice braking, positive [m/s^2]
    "has_leaders", "ld",                 # leaders' route poses at the horizon's end (m, 7)
    "half_length", "clearance",          # ego half length and leader clearance [m]
    "has_line", "line", "g_s0", "g_ds", "g_ns",   # stop line per route grid cell [m]
    "arrival_cost",                      # [m per s] (``astar.ARRIVAL_COST``)
)
# columns of ``ld``: route s, l, ok at the horizon's end, s one second later, its ok, length,
# width (``clearance.leader_poses``)
LD_S, LD_L, LD_OK, LD_S1, LD_OK1, LD_LEN, LD_WID = range(7)


@structref.register
class SearchEnvType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class SearchEnv(structref.StructRefProxy):
    """One search's fixed data besides ``SearchStep`` (fields: ``ENV_FIELDS``)."""


structref.define_proxy(SearchEnv, SearchEnvType, list(ENV_FIELDS))

_KEY = types.UniTuple(types.int64, 5)
_SEEN = types.Tuple((types.int64, types.float64, types.float64))


@njit(cache=True)
def _max_progress(v0, v_cap, a_max, t):
    # progress.max_progress
    if v0 >= v_cap:
        return v_cap * t
    t_acc = min((v_cap - v0) / a_max, t)
    return v0 * t_acc + 0.5 * a_max * t_acc ** 2 + v_cap * (t - t_acc)


@njit(cache=True)
def _time_to_stop_at(d, v0, v_cap, a, b):
    # progress.time_to_stop_at
    v0 = min(v0, v_cap)
    if d <= 0.0 or v0 * v0 / (2.0 * b) >= d:
        return v0 / b
    vp = ((2.0 * a * b * d + b * v0 * v0) / (a + b)) ** 0.5
    if vp <= v_cap:
        return (vp - v0) / a + vp / b
    d_acc = (v_cap * v_cap - v0 * v0) / (2.0 * a)
    d_brk = v_cap * v_cap / (2.0 * b)
    return (v_cap - v0) / a + (d - d_acc - d_brk) / v_cap + v_cap / b


@njit(cache=True)
def _leader_room(E, s, l):
    # clearance.leader_room for a state at the horizon's end
    ld = E.ld
    best = np.inf
    for q in range(ld.shape[0]):
        if not (ld[q, LD_OK] > 0.5 and ld[q, LD_OK1] > 0.5) or abs(ld[q, LD_L] - l) >= E.half_width + ld[q, LD_WID] / 2:
            continue
        gap = ld[q, LD_S] - ld[q, LD_LEN] / 2 - (s + E.half_length) - E.clearance
        if gap < 0:
            continue
        best = min(best, max(gap + (ld[q, LD_S1] - ld[q, LD_S]) * E.tail_s, 0.0))
    return best


@njit(cache=True)
def tail_cost(E, step, s, l, v):
    """``astar._Search.tail_cost`` of a complete plan ending at (s, l, v)."""
    reach = _max_progress(v, step.cap_root, step.a_max, E.tail_s)
    if E.has_leaders:
        reach = min(reach, _leader_room(E, s, l))
    arrival = 0.0
    if E.has_line:
        line = np.inf
        i = int(np.floor((s - E.g_s0) / E.g_ds))
        if 0 <= i < E.g_ns:
            line = max(E.line[i] - s, 0.0)
        if line < np.inf:
            reach = min(reach, line)
            arrival = E.arrival_cost * min(_time_to_stop_at(line, v, step.cap_root, step.a_max, E.brake), E.tail_s)
    return step.cap_root * E.tail_s - reach + arrival


@njit(cache=True)
def speed_limit(E, s):
    """``PlanningContext.speed_limit``."""
    starts, values = E.limit_starts, E.limit_values
    k = np.searchsorted(starts, s, side="right") - 1
    return values[min(max(k, 0), values.shape[0] - 1)]


@njit(cache=True)
def _grow(F, I, n):
    if n < F.shape[0]:
        return F, I
    F2 = np.empty((2 * F.shape[0], N_F))
    I2 = np.empty((2 * I.shape[0], N_I), dtype=np.int64)
    F2[:F.shape[0]] = F
    I2[:I.shape[0]] = I
    return F2, I2


@njit(cache=True)
def search_loop(root, step, E, D, seed_x, seed_a, seed_c):
    """The search from ``root`` = (s, l, v_lon, v_lat, t) with ``step`` (``SearchStep``),
    ``E`` (``SearchEnv``) and the planner's check data ``D`` (``_node_checks``): the seeds
    first (``astar._Search.seed_incumbent``), then the A* loop.

    Seeds (``astar._Search.seed_rows``): states (m, n, 4) after each edge, actions (m, n, 2),
    edge costs (m, n) without the tail, which is added here (``seed_plans``), and are checked
    cheapest first, ties in the given order.

    Returns (status ``RES_*``, path (k + 1, N_F) float columns from the root, expanded,
    generated)."""
    n_steps = E.n_steps
    dt = step.dt
    cap_root = step.cap_root
    F = np.empty((1024, N_F))
    I = np.empty((1024, N_I), dtype=np.int64)
    F[0, F_S], F[0, F_L], F[0, F_V], F[0, F_VL], F[0, F_T] = root[0], root[1], root[2], root[3], root[4]
    F[0, F_G] = 0.0
    F[0, F_ALON] = 0.0
    F[0, F_ALAT] = 0.0
    I[0, I_K], I[0, I_PARENT], I[0, I_CHECKED] = 0, -1, 1
    I[0, I_KS] = np.int64(np.rint(root[0] / step.res_s))
    I[0, I_KL] = np.int64(np.rint(root[1] / step.res_l))
    I[0, I_KV] = np.int64(np.rint(root[2] / step.res_v))
    I[0, I_KVL] = np.int64(np.rint(root[3] / step.res_v))
    n = 1
    # the seeds: the first that passes every check is the incumbent; shared prefixes are
    # checked once (a (parent row, action) pair maps to its child row, or -1 if rejected)
    bound = np.inf
    generated = 0
    incumbent = -1
    seen = Dict.empty(key_type=_SEEN, value_type=types.int64)
    m = seed_c.shape[0]
    seed_g = np.empty(m)
    for q in range(m):
        seed_c[q, n_steps - 1] += tail_cost(E, step, seed_x[q, n_steps - 1, 0], seed_x[q, n_steps - 1, 1],
                                           seed_x[q, n_steps - 1, 2])
        g = 0.0
        for k in range(n_steps):
            g += seed_c[q, k]
        seed_g[q] = g
    order = np.argsort(seed_g, kind="mergesort")   # stable: ties keep the given order
    for q in order:
        if (incumbent >= 0 and seed_g[q] >= F[incumbent, F_G]) or generated >= E.max_checks:
            break
        node = 0
        for k in range(n_steps):
            key = (node, seed_a[q, k, 0], seed_a[q, k, 1])
            if key not in seen:
                if generated >= E.max_checks:
                    node = -1
                    break
                generated += 1
                F, I = _grow(F, I, n)
                F[n, F_S], F[n, F_L] = seed_x[q, k, 0], seed_x[q, k, 1]
                F[n, F_V], F[n, F_VL] = seed_x[q, k, 2], seed_x[q, k, 3]
                F[n, F_T] = F[node, F_T] + dt
                F[n, F_G] = F[node, F_G] + seed_c[q, k]
                F[n, F_ALON], F[n, F_ALAT] = seed_a[q, k, 0], seed_a[q, k, 1]
                I[n, I_K], I[n, I_PARENT], I[n, I_CHECKED] = k + 1, node, 1
                if check_node(D, F, I, node, n):
                    seen[key] = n
                    n += 1
                else:
                    seen[key] = -1
            node = seen[key]
            if node < 0:
                break
        if node >= 0:
            incumbent = node
    if incumbent >= 0:
        bound = F[incumbent, F_G]
    remaining0 = n_steps * dt
    h0 = cap_root * remaining0 - _max_progress(root[2], cap_root, step.a_max, remaining0)
    heap = [(h0, np.int64(0), np.int64(0))]
    counter = 1
    closed = Dict.empty(key_type=_KEY, value_type=types.boolean)
    best = 0
    expanded = 0
    status = -1
    done = -1
    while len(heap) > 0:
        f, _, node = heapq.heappop(heap)
        if f >= bound - 1e-9:
            break
        k = I[node, I_K]
        if node != 0 and I[node, I_CHECKED] == 0:
            key = (k, I[node, I_KS], I[node, I_KL], I[node, I_KV], I[node, I_KVL])
            if key in closed:
                continue
        if k == n_steps:
            status, done = RES_POPPED, node
            break
        key = (k, I[node, I_KS], I[node, I_KL], I[node, I_KV], I[node, I_KVL])
        if key in closed:
            continue
        if I[node, I_CHECKED] == 0:
            if generated >= E.max_checks:
                break
            generated += 1
            if not check_node(D, F, I, I[node, I_PARENT], node):
                continue
            I[node, I_CHECKED] = 1
        closed[key] = True
        if k > I[best, I_K] or (k == I[best, I_K] and -F[node, F_G] > -F[best, F_G]):
            best = node
        if expanded >= E.max_expansions or generated >= E.max_checks:
            break
        expanded += 1
        # expansion (astar._Search.expand)
        s, l, v, vl, t, g = F[node, F_S], F[node, F_L], F[node, F_V], F[node, F_VL], F[node, F_T], F[node, F_G]
        cap = speed_limit(E, s)
        k1 = k + 1
        live, C, base, h_all, keys = SK.expand_children(s, l, v, vl, cap, (n_steps - k1) * dt, step)
        m = live.shape[0]
        A = step.actions
        a_lon = np.empty(m)
        a_lat = np.empty(m)
        for i in range(m):
            a_lon[i] = A[live[i], SK.A_LON]
            a_lat[i] = A[live[i], SK.A_LAT]
        pen = lane_penalties_kernel(np.ascontiguousarray(C[:, SK.S]), np.ascontiguousarray(C[:, SK.L]), a_lon, a_lat,
                                    E.lane_start_s, E.lane_width, E.half_width)
        for i in range(m):
            ckey = (k1, keys[i, 0], keys[i, 1], keys[i, 2], keys[i, 3])
            if ckey in closed:
                continue
            gi = (g + base[i]) + pen[i]
            hh = h_all[i]
            F, I = _grow(F, I, n)
            F[n, F_S], F[n, F_L], F[n, F_V], F[n, F_VL] = C[i, SK.S], C[i, SK.L], C[i, SK.V_LON], C[i, SK.V_LAT]
            F[n, F_T] = t + dt
            F[n, F_ALON], F[n, F_ALAT] = a_lon[i], a_lat[i]
            I[n, I_K], I[n, I_PARENT], I[n, I_CHECKED] = k1, node, 0
            I[n, I_KS], I[n, I_KL], I[n, I_KV], I[n, I_KVL] = keys[i, 0], keys[i, 1], keys[i, 2], keys[i, 3]
            if k1 == n_steps:
                # a complete plan is checked at once and, if it passes, is the new incumbent
                gi += tail_cost(E, step, C[i, SK.S], C[i, SK.L], C[i, SK.V_LON])
                if gi + hh >= bound or generated >= E.max_checks:
                    continue
                generated += 1
                F[n, F_G] = gi
                if check_node(D, F, I, node, n):
                    I[n, I_CHECKED] = 1
                    incumbent = n
                    bound = gi
                    n += 1
                continue
            if gi + hh >= bound:
                continue
            F[n, F_G] = gi
            heapq.heappush(heap, (gi + hh, np.int64(counter), np.int64(n)))
            counter += 1
            n += 1
    if status < 0:
        if incumbent >= 0:
            status, done = RES_INCUMBENT, incumbent
        elif I[best, I_K] > 0:
            status, done = RES_PARTIAL, best
        else:
            status, done = RES_NONE, -1
    if done < 0:
        return status, np.empty((0, N_F)), expanded, generated
    depth = I[done, I_K]
    path = np.empty((depth + 1, N_F))
    j = done
    for q in range(depth, -1, -1):
        path[q] = F[j]
        j = I[j, I_PARENT]
    return status, path, expanded, generated
