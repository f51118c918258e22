"""numba kernels of the hidden-set tracker, on plain arrays, by stage.

- ``layout``: the shadow-column rows of a hidden set, capacities, ``ModelArrays``;
- ``columns``: small array helpers; ``bounds``: scalar speed / displacement bounds;
- ``propagate`` -> ``merge`` (with ``anchors``) -> ``observe`` (subtract, tighten) -> ``drop``;
- ``step``: the entry points chaining the stages; ``intervals``: visible intervals in CSR.

The lane graph comes as ``ModelArrays`` (see ``layout.MODEL_FIELDS``); visible intervals come
in CSR form (``vis_off`` of length K+1, sorted disjoint closed ``[vis_lo, vis_hi]``).

The slow, plain-Python reference of ``step_kernel`` (shadows as Python objects, chains
enumerated path by path) lives with the tests (``tests/hidden/conftest.py``), which check that
the two agree on random histories.
"""

from occsim.hidden.kernels.bounds import max_disp1, speed_bound1
from occsim.hidden.kernels.intervals import intervals_from_mask, pack_intervals
from occsim.hidden.kernels.layout import (A0, BOUND, BOUND_ENTRANT, BOUND_NO, BOUND_YES, EPS, HI, LANE, LO, MAXA,
                                          MODEL_FIELDS, NANC, NCOL, OPEN, T0, VHI, ModelArrays)
from occsim.hidden.kernels.merge import merge
from occsim.hidden.kernels.step import observe_step_kernel, step_kernel

__all__ = ["A0", "BOUND", "BOUND_ENTRANT", "BOUND_NO", "BOUND_YES", "EPS", "HI", "LANE", "LO", "MAXA", "MODEL_FIELDS",
           "NANC", "NCOL", "OPEN", "T0", "VHI", "ModelArrays", "intervals_from_mask", "max_disp1", "merge", "observe_step_kernel", "pack_intervals",
           "speed_bound1", "step_kernel"]
