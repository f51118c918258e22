"""The soundness check of the hidden set (docs/DESIGN.md §7.2): an admissible hidden vehicle
that was never seen is never outside the tracked set.

``check_world`` drives a ``Fleet`` of admissible vehicles through one occlusion history and
checks them against a tracker at every tick. A vehicle is *hidden* while no visible point has
ever been inside its body (the detection rule); every hidden vehicle must have each body part
on a graph lane inside a shadow of that lane, and its speed at most the ``v_hi`` of the shadow
holding its front. Otherwise it *escapes*. The tracker is any ``Tracker``: the production
``HiddenSet`` (``kernel_tracker``), or a twin with a deliberately wrong bound that the same
check must catch.

Besides the verdict the check measures how close the fleet came to the set's boundary: the
smallest gap between a hidden vehicle's front (rear) and the front (rear) end of the shadow
holding it, over shadow ends strictly inside a lane (an end at a lane joint continues on the
next lane, so it is no boundary there), and the smallest speed margin ``v_hi - v`` where the
history-based bound is below the lane's cap. Near-zero gaps show that the check probes the
boundary itself, where a slightly wrong bound would let a vehicle out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Callable, NamedTuple, Sequence

import numpy as np

from occsim.hidden import kernels as K
from occsim.hidden.fleet import Fleet
from occsim.hidden.hidden_set import HiddenModel, HiddenSet, VisibleIntervals

#: Tolerance of the containment test [m] and [m/s] (floating-point slack of the kernels).
TOL = 1e-7
#: A check counts as *near* the front boundary within this gap [m].
NEAR_M = 0.1


class Tracker(NamedTuple):
    """A hidden-set tracker as two functions on the kernel layout ``(NCOL, N)``:
    ``init(visible, t) -> state`` and ``step(state, now, dt, visible) -> state`` (``now`` and
    ``dt`` in seconds)."""

    init: Callable[[VisibleIntervals, float], np.ndarray]
    step: Callable[[np.ndarray, float, float, VisibleIntervals], np.ndarray]


def kernel_tracker(model: HiddenModel) -> Tracker:
    """The production ``HiddenSet`` on ``model``."""
    def init(vis: VisibleIntervals, t: float) -> np.ndarray:
        return HiddenSet.initial(model.graph, vis, t, model.odd).state

    def step(S: np.ndarray, now: float, dt: float, vis: VisibleIntervals) -> np.ndarray:
        return HiddenSet(model, now - dt, S).step(dt, vis).state
    return Tracker(init, step)


@dataclass(frozen=True)
class SoundnessTally:
    """What one or more soundness checks found; tallies add up with ``+``.

    Attributes:
        trajectories: admissible vehicles driven through the histories.
        hidden: of them, vehicles checked at least once while hidden.
        never_seen: of them, vehicles hidden through the whole history.
        checks: body-part containment checks made (one per hidden part per tick).
        escapes: hidden vehicles found outside the set at least once (must be 0).
        speed_escapes: of them, vehicles faster than their shadow's ``v_hi`` at least once.
        closest_front_m: smallest gap from a hidden front to the front end of its shadow [m]
            (over shadow ends strictly inside a lane; inf if there was none).
        closest_rear_m: the same from a hidden rear back to the shadow's rear end [m].
        closest_speed_mps: smallest ``v_hi - v`` of a hidden front where ``v_hi`` is below
            the lane's cap [m/s] (inf if there was none).
        near_front: checks within ``NEAR_M`` of a shadow's front end inside a lane.
        worlds: histories (worlds) checked.
    """

    trajectories: int = 0
    hidden: int = 0
    never_seen: int = 0
    checks: int = 0
    escapes: int = 0
    speed_escapes: int = 0
    closest_front_m: float = math.inf
    closest_rear_m: float = math.inf
    closest_speed_mps: float = math.inf
    near_front: int = 0
    worlds: int = 0

    def __add__(self, other: "SoundnessTally") -> "SoundnessTally":
        return SoundnessTally(**{f.name: (min if f.name.startswith("closest") else _plus)(
            getattr(self, f.name), getattr(other, f.name)) for f in fields(self)})

    @staticmethod
    def total(tallies: Sequence["SoundnessTally"]) -> "SoundnessTally":
        out = SoundnessTally()
        for t in tallies:
            out = out + t
        return out

    def as_dict(self) -> dict:
        """Plain numbers for JSON (an infinite closest approach as None)."""
        return {f.name: (None if isinstance(v, float) and math.isinf(v) else v)
                for f in fields(self) for v in [getattr(self, f.name)]}


def _plus(a, b):
    return a + b


def _min_or_inf(a: np.ndarray) -> float:
    return float(a.min()) if len(a) else math.inf


def check_world(model: HiddenModel, history: Sequence[VisibleIntervals], dt: float, n: int,
                seed: int | np.random.SeedSequence, tracker: Tracker, tol: float = TOL) -> SoundnessTally:
    """Drive ``n`` admissible vehicles (seeded by ``seed``) through ``history``, one visible
    set per tick of ``dt`` [s], against ``tracker`` and tally what it finds."""
    rng = np.random.default_rng(seed)
    graph = model.graph
    S = tracker.init(history[0], 0.0)
    fleet = Fleet(rng, model, S, n, dt * (len(history) - 1))
    G = np.concatenate([[0.0], np.cumsum(graph.length + 10.0)])  # lanes laid end to end, 10 m apart
    length = graph.length
    seen = np.zeros(n, bool)
    bad = np.zeros(n, bool)
    fast_any = np.zeros(n, bool)
    checked = np.zeros(n, bool)
    n_checks = near = 0
    c_front = c_rear = c_speed = math.inf
    for k, vis in enumerate(history):
        if k:
            fleet.advance(dt)
            S = tracker.step(S, k * dt, dt, vis)
        r, lane, u, w, front, rear = fleet.parts()
        owner = np.repeat(np.arange(len(graph)), np.diff(vis.off))
        on_lane = (vis.hi >= 0) & (vis.lo <= length[owner])  # only lane points count
        owner = owner[on_lane]
        if len(owner):
            vlo = np.maximum(vis.lo[on_lane], 0.0) + G[owner]
            vhi = np.minimum(vis.hi[on_lane], length[owner]) + G[owner]
            i = np.searchsorted(vhi, u + G[lane], side="left")
            hit = (i < len(vlo)) & (vlo[np.minimum(i, len(vlo) - 1)] <= w + G[lane])
            seen[r[hit]] = True
        live = ~seen[r] & (w > u)
        r, lane, u, w, front, rear = r[live], lane[live], u[live], w[live], front[live], rear[live]
        s_lane = S[K.LANE].astype(int)
        slo, shi = S[K.LO] + G[s_lane], S[K.HI] + G[s_lane]
        if len(shi):
            j = np.minimum(np.searchsorted(shi, w + G[lane] - tol, side="left"), len(shi) - 1)
            inside = (s_lane[j] == lane) & (slo[j] <= u + G[lane] + tol) & (shi[j] >= w + G[lane] - tol)
            fast = front & (fleet.v[r] > S[K.VHI, j] + tol)
            # closeness to the boundary, over the parts found inside
            ok = inside & ~fast
            jj = j[ok]
            interior_hi = S[K.HI, jj] < length[lane[ok]] - K.EPS
            gap_front = (S[K.HI, jj] - w[ok])[front[ok] & interior_hi]
            gap_rear = (u[ok] - S[K.LO, jj])[rear[ok] & (S[K.LO, jj] > K.EPS)]
            anchored = front[ok] & (S[K.VHI, jj] < model.cap[lane[ok]] - tol)
            gap_speed = (S[K.VHI, jj] - fleet.v[r[ok]])[anchored]
            c_front = min(c_front, _min_or_inf(gap_front))
            c_rear = min(c_rear, _min_or_inf(gap_rear))
            c_speed = min(c_speed, _min_or_inf(gap_speed))
            near += int(np.count_nonzero(gap_front < NEAR_M))
        else:
            inside, fast = np.zeros(len(r), bool), np.zeros(len(r), bool)
        bad[r[~inside | fast]] = True
        fast_any[r[fast]] = True
        checked[r] = True
        n_checks += len(r)
    return SoundnessTally(trajectories=n, hidden=int(checked.sum()), never_seen=int((checked & ~seen).sum()),
                          checks=n_checks, escapes=int(bad.sum()), speed_escapes=int((fast_any & bad).sum()),
                          closest_front_m=c_front, closest_rear_m=c_rear, closest_speed_mps=c_speed,
                          near_front=near, worlds=1)
