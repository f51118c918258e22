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
  data (``priors``), the set its children start from once computed (``children``).
"""

from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.experimental import structref
from numba.extending import overload

import math

from occsim.game.kernels.binding import bound_row_kernel
from occsim.game.kernels.context import KernelShadows
from occsim.game.kernels.plan_safe import plan_safe_kernel
from occsim.hidden.kernels.intervals import intervals_from_mask
from occsim.hidden.kernels.layout import BOUND, BOUND_YES, HI, LANE, LO, OPEN, VHI
from occsim.hidden.kernels.step import observe_step_kernel, step_kernel
from occsim.perception.kernels.pose import one_pose
from occsim.planning._clearance_kernels import edge_clear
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


HYBRID_CHECK_FIELDS = (
    "edge",          # the EdgeCheck of the search
    "C", "W",        # the game's kernel context and workspace (PlanSafe, follower flags)
    "model", "cap",  # the hidden set's model (ModelArrays) and lane top speeds [m/s]
    "a_max", "d_max", "delay", "ego_brake",   # follower duty: ODD [m/s^2], reaction [s], ego [m/s^2]
    "n_between", "tick",   # an edge's intermediate poses: how many, spacing [s]
    "dt", "t0",      # planning step [s]; the observation's time [s]
    # per planning depth j (index j = 0 .. horizon): observed bodies' lane intervals at j dt
    # (off, lo, hi), the adversaries' reach (KernelShadows), the observed vehicles as a node
    # check at depth j takes them (KernelObserved), the predicted occluders (OccluderArrays)
    "bodies", "adv", "ko", "occ",
    # the predicted field of view: lane samples (SampleArrays), terrain (TerrainArrays),
    # sensor height and range [m], h_min [m], angular bins, the samples' lane and arc length,
    # the number of lanes
    "smp", "ter", "height", "range", "h_min", "nbins", "sample_lane", "sample_s", "n_lanes",
    # the route path: vertex arc lengths (N,), per segment x, y, unit tangent (N-1, 4), vertex
    # elevations (N,); the sensor's offset forward of the footprint centre [m]
    "pss", "prow", "pz", "sensor_offset",
    # per node row: its hidden set (state array) and that set's time [s]; the set its children
    # start from and whether it is computed yet
    "priors", "set_t", "children", "has_children",
)


@structref.register
class HybridCheckType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class HybridCheck(structref.StructRefProxy):
    """The hybrid planner's check data (fields: ``HYBRID_CHECK_FIELDS``)."""


structref.define_proxy(HybridCheck, HybridCheckType, list(HYBRID_CHECK_FIELDS))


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
    """The sensor's (x, y, z) at route pose (s, l) (``PlanningContext.predicted_cleared``:
    ``Polyline.point``, ``heading`` and ``elevation``, term for term)."""
    pss, prow = D.pss, D.prow
    k = np.searchsorted(pss, s, side="right") - 1
    k = min(max(k, 0), prow.shape[0] - 1)
    x0, y0, tx, ty = prow[k, 0], prow[k, 1], prow[k, 2], prow[k, 3]
    d = s - pss[k]
    x = x0 + tx * d + -ty * l
    y = y0 + ty * d + tx * l
    if D.sensor_offset:
        h = math.atan2(ty, tx)
        x, y = x + D.sensor_offset * math.cos(h), y + D.sensor_offset * math.sin(h)
    return x, y, np.interp(s, pss, D.pz)


@njit(cache=True)
def _predicted_cleared(D, s, l, k):
    """The lane intervals seen (or occupied) from route pose (s, l) with the occluders
    predicted for depth k (``PlanningContext.predicted_cleared``)."""
    x, y, z = _sensor(D, s, l)
    n = D.smp.pts.shape[0]
    visible = np.zeros(n, dtype=np.bool_)
    occupied = np.zeros(n, dtype=np.bool_)
    active = np.zeros(D.smp.blocks.shape[0], dtype=np.bool_)
    one_pose(x, y, z + D.height, D.range, D.h_min, D.smp, D.occ[k], D.ter, D.nbins, visible, occupied, active)
    return intervals_from_mask(D.sample_lane, D.sample_s, visible | occupied, D.n_lanes)


@njit(cache=True)
def _shadows(S, adv):
    """The set's shadows followed by the adversaries' (``merge_shadows`` then
    ``PlanSafeQueries.prepare``)."""
    n, m = S.shape[1], adv.lane.shape[0]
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
        lane[n + i], lo[n + i], hi[n + i], v_hi[n + i] = adv.lane[i], adv.lo[i], adv.hi[i], adv.v_hi[i]
        open_rear[n + i], bound[n + i] = adv.open_rear[i], adv.bound[i]
    return KernelShadows(lane, lo, hi, v_hi, open_rear, bound)


@njit(cache=True)
def _hybrid_ok(D, F, I, parent, child):
    if not _edge_ok(D.edge, F, parent, child):
        return False
    while len(D.priors) <= child:
        D.priors.append(D.priors[0])
        D.set_t.append(0.0)
        D.children.append(D.priors[0])
        D.has_children.append(False)
    kp = I[parent, I_K]
    dt = D.dt
    if not D.has_children[parent]:
        # the FOV up to the parent's waypoint only (Theorem 1); the children's prior also knows
        # the observed vehicles' predicted bodies free
        S = D.priors[parent]
        b_off, b_lo, b_hi = D.bodies[kp + 1]
        if kp == 0:
            Sc = step_kernel(S, D.set_t[parent] + dt, dt, True, b_off, b_lo, b_hi, D.model)
        else:
            a_off, a_lo, a_hi = _predicted_cleared(D, F[parent, F_S], F[parent, F_L], kp)
            Sc = observe_step_kernel(S, D.set_t[parent], dt, a_off, a_lo, a_hi, b_off, b_lo, b_hi, D.model)
        D.children[parent] = np.ascontiguousarray(Sc)
        D.has_children[parent] = True
    Sc = D.children[parent]
    prior = Sc
    if Sc.shape[1] > 0:
        row = bound_row_kernel(D.C, Sc, D.cap, (F[child, F_S], F[child, F_L], F[child, F_V], F[child, F_VL]),
                               (F[parent, F_S], F[parent, F_L], F[parent, F_V], F[parent, F_VL], F[child, F_ALON],
                                F[child, F_ALAT]), D.n_between, D.tick, D.a_max, D.d_max, D.delay, D.ego_brake)
        if not np.array_equal(row, Sc[BOUND]):
            prior = Sc.copy()
            prior[BOUND] = row
    ok = plan_safe_kernel(D.C, D.ko[kp + 1], _shadows(prior, D.adv[kp + 1]),
                          (F[child, F_S], F[child, F_L], F[child, F_V], F[child, F_VL]), D.W, False)
    if not ok:
        return False
    D.priors[child] = prior
    D.set_t[child] = D.set_t[parent] + dt
    return True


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
    return None
