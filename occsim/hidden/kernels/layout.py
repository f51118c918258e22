"""Layout of a hidden set on the kernels' side, and the lane graph as one kernel argument.

A hidden set is a float array ``S`` of shape ``(NCOL, N)``: one column per shadow, rows as
named below, columns sorted by (lane, lo), shadows of one lane disjoint. Anchor ``m`` of a
shadow is ``(S[T0 + m], S[A0 + m])``: every vehicle whose front is now in the shadow had its
rear beyond lane position ``a`` (this lane's coordinates, negative on a predecessor) at time
``t``. Anchors are kept sorted by time, at most ``MAXA`` of them.
"""

from __future__ import annotations

from numba import types
from numba.experimental import structref

# rows of a shadow column
LANE = 0  # lane index into the LaneGraph
LO = 1  # [m] rear end of the shadow in lane arc length
HI = 2  # [m] front end
VHI = 3  # [m/s] upper speed bound of the vehicles whose front is in the shadow
OPEN = 4  # 1.0 while vehicles may still enter from outside the graph at the lane's start
NANC = 5  # number of anchors in use
MAXA = 4  # anchor capacity of a shadow
T0 = 6  # first anchor time row [s]
A0 = T0 + MAXA  # first anchor position row [m]
BOUND = A0 + MAXA  # the follower duty binds every vehicle in the shadow (docs/DESIGN.md §1.2): BOUND_*
NCOL = BOUND + 1

# values of the BOUND row. A piece that propagation has just made of entrants (vehicles that
# entered its lane from a predecessor or from outside the graph during the step) is neutral
# in a fusion: whether entrants are bound is the tracker's entrant test (``follower_duty``),
# which resolves every ENTRANT piece to BOUND_YES or BOUND_NO.
BOUND_NO = 0.0
BOUND_ENTRANT = 0.5
BOUND_YES = 1.0

EPS = 1e-9  # [m] tolerance for "this piece touches the lane end"
SLACK = 8  # spare columns allocated beyond the expected count (growth is by doubling)
STACK_CAP = 4096  # depth of the successor search of one propagated shadow

# The lane graph and the ODD, built once per pair, travel as one StructRef: a call then unboxes
# one pointer instead of type-checking a dozen arrays (a tuple of them is slower still).
MODEL_FIELDS = (
    "length",  # (K,) lane lengths [m]
    "cap",  # (K,) top speed with the front on the lane [m/s]
    "capd",  # (K,) top speed on the lane or anywhere downstream [m/s]
    "src",  # (K,) the lane's start touches the outside of the graph
    "sink",  # (K,) the lane's end touches the outside of the graph
    "succ_off", "succ",  # successors in CSR form
    "pred_off", "pred",  # predecessors in CSR form
    "stride",  # [m] more than any lane length: lane * stride + lo sorts by (lane, lo)
    "a_max",  # [m/s^2] the ODD's top acceleration
    "l_min",  # [m] the ODD's shortest vehicle
)


@structref.register
class ModelArraysType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class ModelArrays(structref.StructRefProxy):
    """The hidden-set model's arrays as one kernel argument (fields: ``MODEL_FIELDS``)."""


structref.define_proxy(ModelArrays, ModelArraysType, list(MODEL_FIELDS))
