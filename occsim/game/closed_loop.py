"""The closed-loop game's entry points: PlanSafe (Theorem 1) and PlayClosedLoop (paper Alg. 1).

``context.GameContext.build`` precomputes everything that depends only on the scenario (route,
lane graph, occupancy tables, Ω table, lane paths); ``plan_safe`` and ``play_closed_loop`` are
then one numba call each (rollouts, occupancy lookups, interval-arithmetic danger test).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.context import GameContext
from occsim.game.danger import Pursuer
from occsim.game.ego import EgoState
from occsim.game.kernels import context as KC
from occsim.game.kernels.plan_safe import closed_loop_kernel, plan_safe_kernel
from occsim.game.manoeuvres import Manoeuvre, Rollouts, rollouts_from_work
from occsim.game.observed import Observed
from occsim.hidden.shadows import ShadowArrays

_NO_SHADOWS = KC.KernelShadows(lane=np.zeros(0, dtype=np.int64), lo=np.zeros(0), hi=np.zeros(0), v_hi=np.zeros(0),
                               open_rear=np.zeros(0, dtype=np.bool_), bound=np.zeros(0, dtype=np.bool_))


def _shadow_arrays(shadows: ShadowArrays | None) -> KC.KernelShadows:
    if shadows is None or len(shadows) == 0:
        return _NO_SHADOWS
    return KC.KernelShadows(lane=np.ascontiguousarray(shadows.lane, dtype=np.int64),
                            lo=np.ascontiguousarray(shadows.lo, dtype=np.float64),
                            hi=np.ascontiguousarray(shadows.hi, dtype=np.float64),
                            v_hi=np.ascontiguousarray(shadows.v_hi, dtype=np.float64),
                            open_rear=np.ascontiguousarray(shadows.open_rear, dtype=np.bool_),
                            bound=np.ascontiguousarray(shadows.bound, dtype=np.bool_))


def plan_safe(ego: EgoState, shadows: ShadowArrays | None, observed: Observed | None, ctx: GameContext) -> bool:
    """Theorem 1 at a waypoint: True only if for every pursuer state of every shadow (each on
    its own; ``shadows.lane`` indexes ``ctx.graph``) some feasible manoeuvre reaches Ω uncaught.
    Sound, not exact: shadows are split into boxes of states and a box counts as escaped only
    when one rollout escapes all of it (``DangerParams`` bound the splitting; running out of
    budget answers False). False when no manoeuvre is feasible (the ego could not even keep
    clear of the observed vehicles)."""
    return _plan_safe_call(ctx, ctx.kernel_observed(observed, ego.t), _shadow_arrays(shadows), ego)


def _plan_safe_call(ctx: GameContext, ko: KC.KernelObserved, prepared: KC.KernelShadows, ego: EgoState,
                    reference: bool = False) -> bool:
    """``reference``: the kernel's plain algorithm, which the default answers exactly like
    while doing less work (``kernels.plan_safe.plan_safe_kernel``)."""
    return bool(ctx.call(plan_safe_kernel, ctx.kernel, ko, prepared,
                         (float(ego.s), float(ego.l), float(ego.v_lon), float(ego.v_lat)), ctx.work, bool(reference)))


class PlanSafeQueries:
    """``plan_safe`` for many ego states against the same observed vehicles (a planner's
    search): the kernel's arguments are converted once per shadow set (``prepare``) and per
    time rather than on every call, which is most of a call's Python cost. A node's check
    takes the observed vehicles where their prediction puts them at its time
    (``GameContext.kernel_observed(as_seen_then=True)``)."""

    __slots__ = ("_ctx", "_observed", "_at")

    def __init__(self, observed: Observed | None, ctx: GameContext):
        self._ctx = ctx
        self._observed = observed
        self._at: dict[float, KC.KernelObserved] = {}

    @staticmethod
    def prepare(shadows: ShadowArrays | None) -> KC.KernelShadows:
        """The shadows as the kernel takes them."""
        return _shadow_arrays(shadows)

    def __call__(self, ego: EgoState, prepared: KC.KernelShadows) -> bool:
        """``plan_safe(ego, shadows, observed, ctx)`` for ``prepared = prepare(shadows)``."""
        ko = self._at.get(ego.t)
        if ko is None:
            ko = self._at[ego.t] = self._ctx.kernel_observed(self._observed, ego.t, as_seen_then=True)
        return _plan_safe_call(self._ctx, ko, prepared, ego)


@dataclass(frozen=True, eq=False)
class ClosedLoopVerdicts:
    """Per-manoeuvre verdicts of PlayClosedLoop.

    Attributes:
        rollouts: the rolled-out family.
        escapes_pursuer: (M,) True where the detected pursuer cannot catch the rollout.
        shadows_escaped: (M,) number of shadow pursuer boxes the rollout escapes on its own.
        n_boxes: number of shadow pursuer boxes.
        choice: index of the chosen manoeuvre.
    """

    rollouts: Rollouts
    escapes_pursuer: np.ndarray
    shadows_escaped: np.ndarray
    n_boxes: int
    choice: int

    @property
    def manoeuvre(self) -> Manoeuvre:
        return self.rollouts.manoeuvres[self.choice]

    @property
    def safe(self) -> bool:
        """The chosen manoeuvre escapes the pursuer and every shadow."""
        c = self.choice
        return bool(self.rollouts.feasible[c] and self.escapes_pursuer[c] and self.shadows_escaped[c] == self.n_boxes)


def closed_loop_verdicts(ego: EgoState, pursuer: Pursuer | None, shadows: ShadowArrays | None,
                         observed: Observed | None, ctx: GameContext) -> ClosedLoopVerdicts:
    """Evaluate every manoeuvre against the detected pursuer and the remaining shadows and
    choose: escape the pursuer first, then as many shadows as possible, then the most progress
    (where the rollout finally stops). With no feasible manoeuvre: full braking in lane."""
    obs = observed if observed is not None else Observed.empty(ego.t)
    if pursuer is not None:
        obs = obs.without(pursuer.id)
    sh = _shadow_arrays(shadows)
    n_m = ctx.work_arrays.mi.shape[0]
    esc = np.zeros(n_m, dtype=np.int64)
    cov = np.zeros(n_m, dtype=np.int64)
    pk = -1 if pursuer is None else int(pursuer.lane)
    prear = 0.0 if pursuer is None else pursuer.rear
    plen = 0.0 if pursuer is None else pursuer.length
    pv = 0.0 if pursuer is None else pursuer.speed
    n = ctx.call(closed_loop_kernel, ctx.kernel, ctx.kernel_observed(obs, ego.t), sh,
                 (float(ego.s), float(ego.l), float(ego.v_lon), float(ego.v_lat)),
                 (pk, float(prear), float(plen), float(pv)), ctx.work, esc, cov)
    r = rollouts_from_work(ego, ctx.work_arrays, n, ctx.limits, ctx.v_cap, ctx.manoeuvres.dt,
                           ctx.manoeuvres.v_lat_eps)
    n_boxes = 0
    for i in range(len(sh.lane)):
        n_boxes += int(sh.hi[i] - sh.lo[i] >= ctx.odd.l_min) + int(sh.open_rear[i])
    prog = r.progress()
    feas = r.feasible
    keys = [(bool(feas[m]), bool(esc[m]), int(cov[m]), float(prog[m]) if feas[m] else -np.inf, -m)
            for m in range(n)]
    choice = max(range(n), key=lambda m: keys[m]) if any(feas) else 0
    return ClosedLoopVerdicts(rollouts=r, escapes_pursuer=esc[:n].astype(bool), shadows_escaped=cov[:n].copy(),
                              n_boxes=n_boxes, choice=int(choice))


def play_closed_loop(ego: EgoState, pursuer: Pursuer | None, shadows: ShadowArrays | None,
                     observed: Observed | None, ctx: GameContext) -> Manoeuvre:
    """PlayClosedLoop: the manoeuvre to execute now (re-evaluate every tick)."""
    return closed_loop_verdicts(ego, pursuer, shadows, observed, ctx).manoeuvre
