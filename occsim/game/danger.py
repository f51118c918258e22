"""Trajectory-specific danger zones D̄_i and the danger zone D = ∩_i D̄_i (paper appendix).

A pursuer is a vehicle on a lane of interest: rear at lane arc length p, body [p, p + length]
(the lane's cross-sections over that span), speed v in [0, v_max], acceleration in
[-d_max, a_max], never reversing, speed at most the largest limit (+ v_tol) on its way, and free
to take any successor at a lane's end. Over a time step its front lies in
[p + len + dmin(v, t_n), p + len + dmax(v, t_n+1)] (full braking / full acceleration), so a
rollout's occupancy interval of a lane is touched exactly when the two intervals overlap.
A box of states (p in [p_lo, p_hi], v in [v_lo, v_hi]) uses the extreme corners, which makes
"the box is dangerous" mean "some state of it is".

Follower rule (docs/DESIGN.md §1.2). While the ego is certainly present in one of its own-direction lanes
(centre within the lane's half width + half the ego's width, less the cell inflation; see
occupancy.py) and every pursuer of the box on that path is behind the ego's rear there, a
pursuer whose front is in that lane brakes so as not to run into the ego: it collides only if
braking at d_max cannot avoid it. Bound used: the foremost, fastest state of the box when the
episode starts, and, for pursuers entering the lane later, the lane start at the fastest speed
they can have there (no earlier than the box's foremost state can get there); either may go
on accelerating for a reaction delay (``DangerParams.follower_delay``, one simulation tick:
the rule is applied at ticks) before braking. The rule ends when the ego leaves the lane; the
trigger is the pursuer's front being in the lane (as SUMO reports lanes). A longer vehicle is
the union of l_min-long ones moving together, so boxes use l_min.

Shield. A pursuer state whose rear is ahead of an observed vehicle in the same lane stays
ahead of that vehicle's front, which brakes at most the ODD's d_obs (from its lowest state at
the check time), until the vehicle reaches the lane's end, by which time the pursuer has left
the lane: an admissible pursuer never forces the vehicle behind it harder, and the vehicle
never drives into it (docs/DESIGN.md §1.1, §1.7, with the proof). The vehicle's constant-speed
prediction alone is not relied on: a truck may well brake for a slow car it hides (a campaign
caught an earlier version that trusted the prediction). This bounds the front from below
beside full braking: a hidden car just ahead of an occluding truck cannot stand where the
truck's braking distance puts the truck, nor emerge behind it. States the vehicle would run
into are treated as pushed along at its speed (the upper bounds of position and speed include
the vehicle's), which over-approximates the states it leaves possible and keeps the test
monotone in the box. The kernels take the vehicle from the observed ones (``shield_of``), after
cutting from each box the rears whose body would overlap an observed one (``trim_box``).

After the rollout the ego stands still in Ω for ever: any pursuer not yet past its final
occupancy can still drive into it and counts, except a follower braking behind it.

Duty history (docs/DESIGN.md §1.2). A box of a bound shadow (``ShadowArrays.bound``: its
vehicles have obeyed the follower rule since a tick at which they could still honour it, and
so will its lane's later entrants) cannot catch a rollout that keeps the ego certainly present
in the box's lane at every step and in its final pose; any other rollout is tested as above.

``danger_reference.box_danger_reference`` re-implements the test step by step in plain Python for
the agreement test with the kernel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.ego import EgoState
from occsim.game.kernels.box_danger import box_danger as box_danger_kernel
from occsim.game.kernels.occupancy import mark_needed_lanes, rollout_occupancy_kernel
from occsim.game.kernels.plan_safe import point_danger_kernel
from occsim.game.kernels.reach import NO_SHIELD
from occsim.game.manoeuvres import RolloutStatus


@dataclass(frozen=True)
class DangerParams:
    """How PlanSafe splits shadows into boxes of pursuer states.

    Attributes:
        split_p: position scale when choosing the axis to bisect [m].
        split_v: speed scale when choosing the axis to bisect [m/s].
        min_dp: boxes narrower than this in position are not split further [m].
        min_dv: boxes narrower than this in speed are not split further [m/s].
        max_boxes: boxes examined per PlanSafe call before giving up (answer: unsafe).
        max_depth: bisection depth limit.
        follower_delay: how long after the ego is in its lane ahead of it a follower may still
            accelerate before braking [s]: the rule is applied at simulation ticks (0.1 s),
            so a follower may notice one tick late.
    """

    split_p: float = 2.0
    split_v: float = 2.0
    min_dp: float = 0.25
    min_dv: float = 0.25
    max_boxes: int = 400
    max_depth: int = 14
    follower_delay: float = 0.1


@dataclass(frozen=True)
class Pursuer:
    """A detected pursuer.

    Attributes:
        lane: index into the LaneGraph.
        lane_s: arc length of its centre along the lane [m].
        length: body length [m].
        speed: speed along the lane [m/s].
        id: its id among the observed vehicles (excluded from them when given), or None.
    """

    lane: int
    lane_s: float
    length: float
    speed: float
    id: str | None = None

    @property
    def rear(self) -> float:
        return self.lane_s - self.length / 2


@dataclass(frozen=True)
class Shield:
    """An observed vehicle behind a box of pursuer states in the same lane (the kernels find
    it with ``shield_of``): no pursuer of the box can be overlapped by it, so their rears stay
    ahead of its front, braking at most d_obs, until the vehicle reaches the lane's end.

    Attributes:
        front: the vehicle's front at the rollout's start, lane arc length [m].
        speed: its speed [m/s].
        lane_end: the lane's length [m].
    """

    front: float
    speed: float
    lane_end: float


@dataclass(frozen=True, eq=False)
class RolloutOccupancy:
    """Occupancy of the lanes of interest by each rollout, per step (last index: final pose).

    Attributes:
        lo: (M, K, N) lowest lane arc length the ego may touch [m] (+inf: none).
        hi: (M, K, N) highest [m] (-inf: none).
        present: (M, K, N) ego certainly in the lane during the step.
        cert_lo: (M, K, N) lowest arc length the ego certainly covers at the step's start [m].
        n_steps: (M,) valid steps per rollout.
    """

    lo: np.ndarray
    hi: np.ndarray
    present: np.ndarray
    cert_lo: np.ndarray
    n_steps: np.ndarray


def _needed(ctx, lanes) -> None:
    mark_needed_lanes(ctx.kernel, ctx.work, np.asarray(lanes, dtype=np.int64))


def rollout_occupancy(ego: EgoState, observed, ctx, lanes=None) -> tuple:
    """(Rollouts, RolloutOccupancy) of the family from ``ego``, for ``lanes`` (default: all)."""
    from occsim.game.manoeuvres import roll_out

    r = roll_out(ego, observed, ctx)
    lanes = range(len(ctx.graph)) if lanes is None else lanes
    _needed(ctx, list(lanes))
    rollout_occupancy_kernel(ctx.kernel, ctx.work, len(r))
    w = ctx.work_arrays
    m = len(r)
    occ = RolloutOccupancy(lo=w.OCC_LO[:m].copy(), hi=w.OCC_HI[:m].copy(),
                           present=w.OCC_PRES[:m].astype(bool), cert_lo=w.OCC_CERT[:m].copy(),
                           n_steps=r.n_steps.copy())
    return r, occ


def rollout_danger(ego: EgoState, observed, ctx, lane: int, rear, speed, length: float) -> np.ndarray:
    """(M, P) True where rollout m can be caught by the point pursuer state p (rear [m],
    speed [m/s] on ``lane``); rows of rejected rollouts are all True."""
    rear = np.ascontiguousarray(rear, dtype=np.float64)
    speed = np.ascontiguousarray(speed, dtype=np.float64)
    from occsim.game.manoeuvres import roll_out

    r = roll_out(ego, observed, ctx)
    _needed(ctx, [lane])
    rollout_occupancy_kernel(ctx.kernel, ctx.work, len(r))
    out = np.zeros((len(r), len(rear)), dtype=np.uint8)
    point_danger_kernel(ctx.kernel, ctx.kernel_observed(observed, ego.t), ctx.work, len(r), int(lane), rear,
                        speed, float(length), out)
    out = out.astype(bool)
    # a duplicate is the same trajectory as the first 'brake now' rollout
    first = [m for m in range(len(r)) if r.status[m] == RolloutStatus.FEASIBLE and r.omega_step[m] == 0]
    for m in range(len(r)):
        if r.status[m] == RolloutStatus.DUPLICATE and first:
            out[m] = out[first[0]]
    return out


def danger_zone(ego: EgoState, observed, ctx, lane: int, rear, speed, length: float) -> np.ndarray:
    """(P,) membership of point pursuer states in D = ∩ over feasible rollouts of D̄_i
    (everything is dangerous when no rollout is feasible)."""
    from occsim.game.manoeuvres import roll_out

    d = rollout_danger(ego, observed, ctx, lane, rear, speed, length)
    feas = roll_out(ego, observed, ctx).feasible
    if not feas.any():
        return np.ones(d.shape[1], dtype=bool)
    return d[feas].all(axis=0)


def box_danger(ctx, r: int, lane: int, p_lo: float, p_hi: float, v_lo: float, v_hi: float,
               length: float, shield: Shield | None = None, bound: bool = False) -> bool:
    """The kernel's box test for rollout r of the family last computed by ``rollout_occupancy``
    (the workspace of ``ctx`` holds it): can some pursuer of the box catch the rollout?
    ``bound``: the box's vehicles are bound followers (docs/DESIGN.md §1.2, duty history)."""
    sh = NO_SHIELD if shield is None else (float(shield.front), float(shield.speed), float(shield.lane_end))
    box = (float(p_lo), float(p_hi), float(v_lo), float(v_hi), float(length))
    return bool(box_danger_kernel(ctx.kernel, ctx.work, int(r), int(lane), box, sh, bool(bound)))
