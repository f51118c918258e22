"""The tracker's entry points: one step, and observe-then-step for planner nodes."""

from __future__ import annotations

from numba import njit

from occsim.hidden.kernels.columns import head
from occsim.hidden.kernels.drop import drop
from occsim.hidden.kernels.merge import merge
from occsim.hidden.kernels.observe import subtract, tighten
from occsim.hidden.kernels.propagate import propagate


@njit(cache=True)
def step_kernel(S, now, dt, observe, vis_off, vis_lo, vis_hi, g):
    """Propagate by ``dt`` (if > 0) to time ``now``, then (if ``observe``) subtract the
    visible intervals, tighten speed bounds and drop pieces that cannot hold a vehicle.
    ``g``: the model (``ModelArrays``)."""
    if dt > 0.0:
        W = merge(propagate(S, dt, g), now, g)
    else:
        W = head(S, S.shape[1], S.shape[1])  # the caller's array is read-only
    if observe:
        W = subtract(W, now, vis_off, vis_lo, vis_hi, g.a_max, g.l_min)
    tighten(W, now, g.a_max, g.l_min)
    return drop(W, g)


@njit(cache=True)
def observe_step_kernel(S, t, dt, a_off, a_lo, a_hi, b_off, b_lo, b_hi, g):
    """``step_kernel`` twice: observe intervals a at time t, then propagate by dt and observe
    intervals b (one call where a planner node needs both)."""
    W = step_kernel(S, t, 0.0, True, a_off, a_lo, a_hi, g)
    return step_kernel(W, t + dt, dt, True, b_off, b_lo, b_hi, g)
