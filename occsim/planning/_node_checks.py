"""numba: the planners' node checks for the compiled search (``_astar_kernel``).

``check_node(D, F, I, parent, child)`` decides whether node row ``child`` of the node store
(``_node_store``), reached from row ``parent``, passes the planner's checks; which checks is
chosen by the type of ``D`` when the search compiles:

- ``EdgeCheck``: the edge stays on the road and clear of the observed vehicles' predicted
  boxes, and the ego can still stop before a red light (``clearance.EdgeChecker.clear``, the
  naive planner's whole check).
"""

from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.experimental import structref
from numba.extending import overload

from occsim.planning._clearance_kernels import edge_clear
from occsim.planning._node_store import F_ALAT, F_ALON, F_L, F_S, F_T, F_V, F_VL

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


@overload(check_node, jit_options={"cache": True})
def _check_node(D, F, I, parent, child):
    if isinstance(D, EdgeCheckType):
        def impl(D, F, I, parent, child):
            return _edge_ok(D, F, parent, child)
        return impl
    return None
