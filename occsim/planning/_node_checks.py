"""numba: the planners' node checks for the compiled search (``_astar_kernel``).

``check_node(D, F, I, parent, child)`` decides whether node row ``child`` of the node store
(``_node_store``), reached from row ``parent``, passes the planner's checks; which checks is
chosen by the type of ``D`` when the search compiles:

- ``EdgeCheck``: the edge stays on the road and clear of the observed vehicles' predicted
  boxes, and the ego can still stop before a red light (``clearance.EdgeChecker.clear``, the
  naive planner's whole check);
- ``HybridCheck``: that, then the hybrid planner's Theorem 1 check with the node's own hidden
  set (``hybrid.HybridPlanner.play_open_loop``'s ``accept``, its plain twin): the parent's
  set observes the field of view predicted at the parent's pose and steps to the child's time,
  the child's follower flags are set along the edge, and PlanSafe must hold at the child
  against that set and the adversaries' reach. Each checked node keeps its set in the check
  data (``priors``), the set its children start from once computed (``children``);
- ``BaselineCheck``: that edge check, then the FRS baseline's (``baseline.BaselinePlanner``'s
  ``accept``): the edge's ticks clear of the forward-reachable occupancy, and from the child
  a full stop clear of it too; at the horizon, that stop in the own lane, centred, ending in Ω.
"""

from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.experimental import structref
from numba.extending import overload

import math

from occsim.game.kernels.binding import bound_row_kernel
from occsim.game.kernels.context import KernelObserved, KernelShadows
from occsim.game.kernels.omega import omega_ok
from occsim.game.kernels.plan_safe import plan_safe_kernel
from occsim.hidden.kernels.layout import BOUND, BOUND_YES, HI, LANE, LO, OPEN, VHI
from occsim.hidden.kernels.step import observe_step_kernel, step_kernel
from occsim.perception.kernels.layout import OccluderArrays
from occsim.perception.kernels.cleared import cleared_runs
from occsim.planning._clearance_kernels import edge_clear
from occsim.planning._frs_kernels import poses_clear
from occsim.planning._node_store import F_ALAT, F_ALON, F_L, F_S, F_T, F_V, F_VL, I_K

EDGE_CHECK_FIELDS = (
    "scene",         # clearance kernels' EdgeScene of the search
    "stop_s",        # route arc length the ego's front must be able to stop at [m] (inf: none)
    "half_length",   # ego half length [m]
    "a_min",         # ego's hardest braking, negative [m/s^2]
    "obs_t",         # the observation's time [s]
    "tick",          # spacing of the obstacle predictions [s]
)


@structref.register
class EdgeCheckType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class EdgeCheck(structref.StructRefProxy):
    """The naive planner's check data (fields: ``EDGE_CHECK_FIELDS``)."""


structref.define_proxy(EdgeCheck, EdgeCheckType, list(EDGE_CHECK_FIELDS))


HYBRID_FIXED_FIELDS = (
    "C", "W",        # the game's kernel context and workspace (PlanSafe, follower flags)
    "model", "cap",  # the hidden set's model (ModelArrays) and lane top speeds [m/s]
    "a_max", "d_max", "delay", "ego_brake",   # follower duty: ODD [m/s^2], reaction [s], ego [m/s^2]
    "n_between", "tick",   # an edge's intermediate poses: how many, spacing [s]
    "dt",            # planning step [s]
    # the predicted field of view: the planning context's lane samples, terrain and sensor
    # (``PlanningContext.clearing``'s ClearingArrays)
    "clearing",
    # the route path: vertex arc lengths (N,), per segment x, y, unit tangent (N-1, 4), vertex
    # elevations (N,); the sensor's offset forward of the footprint centre [m]
    "pss", "prow", "pz", "sensor_offset",
    # per node row: its hidden set (state array) and that set's time [s]; the set its children
    # start from and whether it is computed yet (typed lists, cleared by every search)
    "priors", "set_t", "children", "has_children",
)
HYBRID_CHECK_FIELDS = (
    "fixed",         # what stays the same over an episode (HybridFixed)
    "edge",          # the EdgeCheck of the search
    "t0",            # the observation's time [s]
    # per planning depth j (rows j = 0 .. horizon; row 0 is never read): the observed
    # bodies' lane intervals at j dt (intervals packed per lane, rows ``bodies_base[j]`` on of
    # ``bodies_lo``/``_hi``), the adversaries' reach (shadows ``adv_base[j]`` on), the
    # observed vehicles as a node check at depth j takes them (``KernelObserved`` columns),
    # the occluders predicted for its time (``OccluderArrays`` columns)
    "bodies_off", "bodies_base", "bodies_lo", "bodies_hi",
    "adv_base", "adv_lane", "adv_lo", "adv_hi", "adv_vhi", "adv_open", "adv_bound",
    "ko_lane", "ko_s", "ko_v", "ko_len", "ko_wid", "ko_x", "ko_y", "ko_yaw", "ko_dt",
    "occ_xy", "occ_off", "occ_veh", "occ_convex", "occ_box",
)


@structref.register
class HybridFixedType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class HybridFixed(structref.StructRefProxy):
    """The part of the hybrid planner's check data that an episode keeps (fields:
    ``HYBRID_FIXED_FIELDS``): built once per planner, since a StructRef of many fields costs
    milliseconds to make."""


structref.define_proxy(HybridFixed, HybridFixedType, list(HYBRID_FIXED_FIELDS))


@structref.register
class HybridCheckType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class HybridCheck(structref.StructRefProxy):
    """The hybrid planner's check data (fields: ``HYBRID_CHECK_FIELDS``)."""


structref.define_proxy(HybridCheck, HybridCheckType, list(HYBRID_CHECK_FIELDS))


BASELINE_CHECK_FIELDS = (
    "edge",          # the EdgeCheck of the search
    "frs",           # the forward-reachable occupancy per tick (FrsScene)
    "psi_max",       # heading half-range of the occupancy grid [rad]
    "n_ticks",       # last tick of the occupancy
    "per_edge", "n_steps", "dt", "tick",   # ticks per planning edge, edges, their lengths [s]
    "a_min",         # ego's hardest braking, negative [m/s^2]
    "lane_start_s", "lane_width", "ego_width",   # route lanes: starts [m], widths [m]; ego [m]
    "C",             # the game's kernel context (Ω)
    "no_vehicles", "no_vehicles_t",   # KernelObserved of no vehicle, and its time [s]
)


@structref.register
class BaselineCheckType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class BaselineCheck(structref.StructRefProxy):
    """The FRS baseline's check data (fields: ``BASELINE_CHECK_FIELDS``)."""


structref.define_proxy(BaselineCheck, BaselineCheckType, list(BASELINE_CHECK_FIELDS))


def check_node(D, F, I, parent, child):
    """Typed by ``D`` inside compiled code (the overload below); not callable from Python."""
    raise NotImplementedError("check_node runs inside compiled code only")


@njit(cache=True)
def _edge_ok(D, F, parent, child):
    # clearance.stops_before, then the edge kernel from the parent's state
    v = F[child, F_V]
    if D.stop_s != np.inf and not F[child, F_S] + D.half_length + v * v / (-2.0 * D.a_min) <= D.stop_s:
        return False
    base = int(np.rint((F[parent, F_T] - D.obs_t) / D.tick))
    return edge_clear(F[parent, F_S], F[parent, F_L], F[parent, F_V], F[parent, F_VL], F[child, F_ALON],
                      F[child, F_ALAT], base, D.scene)


@njit(cache=True)
def _sensor(D, s, l):
    """The sensor's (x, y) and the road's elevation under it at route pose (s, l)
    (``PlanningContext.sensor_pose``: ``Polyline.point``, ``heading_at`` and ``elevation_at``,
    term for term)."""
    pss, prow, pz = D.fixed.pss, D.fixed.prow, D.fixed.pz
    k = np.searchsorted(pss, s, side="right") - 1
    k = min(max(k, 0), prow.shape[0] - 1)
    x0, y0, tx, ty = prow[k, 0], prow[k, 1], prow[k, 2], prow[k, 3]
    d = s - pss[k]
    x = x0 + tx * d + -ty * l
    y = y0 + ty * d + tx * l
    if D.fixed.sensor_offset:
        h = math.atan2(ty, tx)
        x, y = x + D.fixed.sensor_offset * math.cos(h), y + D.fixed.sensor_offset * math.sin(h)
    n = pss.shape[0]
    if s <= pss[0]:
        z = pz[0]
    elif s >= pss[n - 1]:
        z = pz[n - 1]
    else:
        j = np.searchsorted(pss, s, side="right") - 1
        z = pz[j] if pss[j] == s else (pz[j + 1] - pz[j]) / (pss[j + 1] - pss[j]) * (s - pss[j]) + pz[j]
    return x, y, z


@njit(cache=True)
def _predicted_cleared(D, s, l, k):
    """The lane intervals seen (or occupied) from route pose (s, l) with the occluders
    predicted for depth k (``PlanningContext.predicted_cleared``)."""
    x, y, z = _sensor(D, s, l)
    occ = OccluderArrays(D.occ_xy[k], D.occ_off[k], D.occ_veh[k], D.occ_convex[k], D.occ_box[k])
    return cleared_runs(x, y, z, D.fixed.clearing, occ)


@njit(cache=True)
def _shadows(D, S, j):
    """The set's shadows followed by the adversaries' at depth j (``merge_shadows`` then
    ``PlanSafeQueries.prepare``)."""
    a0, a1 = D.adv_base[j], D.adv_base[j + 1]
    n, m = S.shape[1], a1 - a0
    lane = np.empty(n + m, dtype=np.int64)
    lo = np.empty(n + m)
    hi = np.empty(n + m)
    v_hi = np.empty(n + m)
    open_rear = np.empty(n + m, dtype=np.bool_)
    bound = np.empty(n + m, dtype=np.bool_)
    for i in range(n):
        lane[i] = np.int64(S[LANE, i])
        lo[i], hi[i], v_hi[i] = S[LO, i], S[HI, i], S[VHI, i]
        open_rear[i] = S[OPEN, i] > 0.5
        bound[i] = S[BOUND, i] == BOUND_YES
    for i in range(m):
        lane[n + i], lo[n + i] = D.adv_lane[a0 + i], D.adv_lo[a0 + i]
        hi[n + i], v_hi[n + i] = D.adv_hi[a0 + i], D.adv_vhi[a0 + i]
        open_rear[n + i], bound[n + i] = D.adv_open[a0 + i], D.adv_bound[a0 + i]
    return KernelShadows(lane, lo, hi, v_hi, open_rear, bound)


@njit(cache=True)
def reset_payloads(D, root, t):
    """Start a search: the root's hidden set (state array) at time ``t`` [s] is the only
    node payload (the lists are the planner's, reused from search to search)."""
    D.fixed.priors.clear()
    D.fixed.set_t.clear()
    D.fixed.children.clear()
    D.fixed.has_children.clear()
    D.fixed.priors.append(root)
    D.fixed.set_t.append(t)
    D.fixed.children.append(root)
    D.fixed.has_children.append(False)


@njit(cache=True)
def _hybrid_ok(D, F, I, parent, child):
    if not _edge_ok(D.edge, F, parent, child):
        return False
    while len(D.fixed.priors) <= child:
        D.fixed.priors.append(D.fixed.priors[0])
        D.fixed.set_t.append(0.0)
        D.fixed.children.append(D.fixed.priors[0])
        D.fixed.has_children.append(False)
    kp = I[parent, I_K]
    dt = D.fixed.dt
    if not D.fixed.has_children[parent]:
        # the FOV up to the parent's waypoint only (Theorem 1); the children's prior also knows
        # the observed vehicles' predicted bodies free
        S = D.fixed.priors[parent]
        b0, b1 = D.bodies_base[kp + 1], D.bodies_base[kp + 2]
        b_off, b_lo, b_hi = D.bodies_off[kp + 1], D.bodies_lo[b0:b1], D.bodies_hi[b0:b1]
        if kp == 0:
            Sc = step_kernel(S, D.fixed.set_t[parent] + dt, dt, True, b_off, b_lo, b_hi, D.fixed.model)
        else:
            a_off, a_lo, a_hi = _predicted_cleared(D, F[parent, F_S], F[parent, F_L], kp)
            Sc = observe_step_kernel(S, D.fixed.set_t[parent], dt, a_off, a_lo, a_hi, b_off, b_lo, b_hi, D.fixed.model)
        D.fixed.children[parent] = np.ascontiguousarray(Sc)
        D.fixed.has_children[parent] = True
    Sc = D.fixed.children[parent]
    prior = Sc
    if Sc.shape[1] > 0:
        X = D.fixed
        row = bound_row_kernel(X.C, Sc, X.cap, (F[child, F_S], F[child, F_L], F[child, F_V], F[child, F_VL]),
                               (F[parent, F_S], F[parent, F_L], F[parent, F_V], F[parent, F_VL], F[child, F_ALON],
                                F[child, F_ALAT]), X.n_between, X.tick, X.a_max, X.d_max, X.delay, X.ego_brake)
        if not np.array_equal(row, Sc[BOUND]):
            prior = Sc.copy()
            prior[BOUND] = row
    j = kp + 1
    ko = KernelObserved(D.ko_lane[j], D.ko_s[j], D.ko_v[j], D.ko_len[j], D.ko_wid[j], D.ko_x[j], D.ko_y[j],
                        D.ko_yaw[j], D.ko_dt[j])
    ok = plan_safe_kernel(D.fixed.C, ko, _shadows(D, prior, j),
                          (F[child, F_S], F[child, F_L], F[child, F_V], F[child, F_VL]), D.fixed.W, False)
    if not ok:
        return False
    D.fixed.priors[child] = prior
    D.fixed.set_t[child] = D.fixed.set_t[parent] + dt
    return True


@njit(cache=True)
def _frs_clear(D, s, l, v, vl, ticks):
    """``baseline.FrsOccupancy.clear`` of the poses (arrays) at their ticks."""
    n = s.shape[0]
    psi = np.zeros(n)
    for q in range(n):
        if v[q] > 1e-3 or abs(vl[q]) > 1e-3:
            psi[q] = min(max(np.arctan2(vl[q], max(v[q], 1e-3)), -D.psi_max), D.psi_max)
        ticks[q] = min(ticks[q], D.n_ticks)
    return poses_clear(s, l, psi, ticks, D.frs)


@njit(cache=True)
def _braking_clear(D, s0, l0, v0, tick):
    """``BaselinePlanner._braking_clear``: full braking straight on from (s0, l0, v0) stays
    clear of the occupancy from ``tick`` on; and where it stops [m]."""
    a = D.a_min
    t_stop = v0 / -a
    n = int(math.ceil(t_stop / D.tick - 1e-9))
    ok = True
    if n:
        s = np.empty(n)
        v = np.empty(n)
        ticks = np.empty(n, dtype=np.int64)
        for q in range(n):
            tt = min(D.tick * (q + 1), t_stop)
            s[q] = s0 + v0 * tt + 0.5 * a * tt * tt
            v[q] = max(v0 + a * tt, 0.0)
            ticks[q] = tick + q + 1
        ok = _frs_clear(D, s, np.full(n, l0), v, np.zeros(n), ticks)
    return ok, s0 + v0 * t_stop / 2


@njit(cache=True)
def _baseline_ok(D, F, I, parent, child):
    if not _edge_ok(D.edge, F, parent, child):
        return False
    kp = I[parent, I_K]
    # the edge's ticks (lattice.rollout_edge)
    n = int(round(D.dt / D.tick))
    s0, l0, v0, vl0 = F[parent, F_S], F[parent, F_L], F[parent, F_V], F[parent, F_VL]
    a_lon, a_lat = F[child, F_ALON], F[child, F_ALAT]
    s = np.empty(n)
    l = np.empty(n)
    v = np.empty(n)
    vl = np.empty(n)
    ticks = np.empty(n, dtype=np.int64)
    base = kp * D.per_edge
    for q in range(n):
        ts = D.tick * (q + 1)
        tt = min(ts, v0 / -a_lon) if a_lon < 0 else ts
        s[q] = s0 + v0 * tt + 0.5 * a_lon * tt * tt
        l[q] = l0 + vl0 * ts + 0.5 * a_lat * ts * ts
        v[q] = max(v0 + a_lon * tt, 0.0)
        vl[q] = vl0 + a_lat * ts
        ticks[q] = base + q + 1
    if not _frs_clear(D, s, l, v, vl, ticks):
        return False
    tick = (kp + 1) * D.per_edge
    cs, cl, cv, cvl = F[child, F_S], F[child, F_L], F[child, F_V], F[child, F_VL]
    if kp + 1 < D.n_steps:
        # every node must keep a braking escape
        return _braking_clear(D, cs, cl, cv, tick)[0]
    # the fail-safe ending: own lane, centred, a full stop clear of the occupancy, in Ω
    starts = D.lane_start_s
    k = np.searchsorted(starts, cs, side="right") - 1
    k = min(max(k, 0), starts.shape[0] - 1)
    if not (abs(cl) <= (D.lane_width[k] - D.ego_width) / 2 and abs(cvl) < 1e-6):
        return False
    ok, s_stop = _braking_clear(D, cs, cl, cv, tick)
    if not ok:
        return False
    e = D.no_vehicles
    o = KernelObserved(e.lane, e.s, e.v, e.length, e.width, e.x, e.y, e.yaw, F[child, F_T] - D.no_vehicles_t)
    return omega_ok(D.C, o, s_stop, cl, 0.0, 0.0, 0.0)[0]


@overload(check_node, jit_options={"cache": True})
def _check_node(D, F, I, parent, child):
    if isinstance(D, EdgeCheckType):
        def impl(D, F, I, parent, child):
            return _edge_ok(D, F, parent, child)
        return impl
    if isinstance(D, HybridCheckType):
        def impl(D, F, I, parent, child):
            return _hybrid_ok(D, F, I, parent, child)
        return impl
    if isinstance(D, BaselineCheckType):
        def impl(D, F, I, parent, child):
            return _baseline_ok(D, F, I, parent, child)
        return impl
    return None
