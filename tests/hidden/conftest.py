"""Test machinery of the hidden-set tests, handed out as fixtures:

* ``reference``: a plain-Python hidden-set tracker (shadows as objects, chains enumerated path
  by path), the slow, obviously-correct twin of the numba ``step_kernel``. It looks the speed
  bound up in ``occsim.hidden.speed_bound`` at call time, so a test can mutate it.
* ``random_world``: random lane graphs (short junction-like lanes, merges, splits, lanes whose
  neighbours lie outside the graph) with random occlusion histories
  (``occsim.hidden.random_worlds``).
* ``soundness``: the soundness check (``occsim.hidden.soundness.check_world``: a vectorised
  fleet of admissible hidden vehicles driven through a history, checked against a tracker at
  every tick), with the production tracker and the reference as trackers.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np
import pytest

from occsim.hidden import kernels as K
from occsim.hidden import speed_bound as sb
from occsim.hidden.hidden_set import HiddenModel, VisibleIntervals
from occsim.hidden.random_worlds import gap_world, random_graph, random_history, ring_graph, spec_graph
from occsim.hidden.soundness import Tracker, check_world, kernel_tracker
from occsim.odd import ODD

# ----------------------------------------------------------------------------- reference


@dataclass
class RefShadow:
    lane: int
    lo: float
    hi: float
    v: float
    open: bool
    anchors: list = field(default_factory=list)  # [(t [s], a [m])]


class ReferenceTracker:
    """Same semantics as ``step_kernel``, written for clarity instead of speed."""

    def __init__(self, model: HiddenModel):
        g = model.graph
        self.length, self.cap, self.capd = g.length, model.cap, model.cap_down
        self.src, self.sink = g.is_source, model.sink
        self.succ, self.pred = g.successors, g.predecessors
        self.a, self.l_min = model.odd.a_max, model.odd.l_min

    def bound(self, D, T):
        return float(sb.speed_bound(D, T, self.a))

    def reduce(self, anchors, hi, now):
        uniq = set(anchors)
        front = sorted(x for x in uniq if not any(y != x and y[0] <= x[0] and y[1] >= x[1] for y in uniq))
        while len(front) > K.MAXA:
            b = [self.bound(hi - a - self.l_min, now - t) for t, a in front[1:-1]]
            del front[1 + b.index(max(b))]
        return front

    def initial(self, vis: VisibleIntervals, t: float) -> list:
        full = [RefShadow(j, 0.0, float(self.length[j]), float(self.cap[j]), bool(self.src[j]))
                for j in range(len(self.length))]
        return self.step(full, t, 0.0, vis)

    def step(self, shadows, now, dt, vis):
        if dt > 0:
            shadows = self.merge(self.propagate(shadows, dt), now)
        if vis is not None:
            shadows = self.subtract(shadows, vis, now)
        for sh in shadows:
            if not sh.open:
                for t, a in sh.anchors:
                    sh.v = min(sh.v, self.bound(sh.hi - a - self.l_min, now - t))
        return self.drop(shadows)

    def propagate(self, shadows, dt):
        out = []
        entering = [RefShadow(j, 0.0, 0.0, float(self.cap[j]), True) for j in range(len(self.length)) if self.src[j]]
        for sh in list(shadows) + entering:
            nh = sh.hi + float(sb.max_displacement(sh.v, dt, self.a, self.capd[sh.lane]))
            v1 = sh.v + self.a * dt
            out.append(RefShadow(sh.lane, sh.lo, min(nh, self.length[sh.lane]), min(v1, self.cap[sh.lane]),
                                 sh.open, list(sh.anchors)))

            def visit(j, off):
                out.append(RefShadow(j, 0.0, min(nh - off, self.length[j]), min(v1, self.cap[j]), False,
                                     [(t, a - off) for t, a in sh.anchors]))
                if nh - off > self.length[j]:
                    for k in self.succ[j]:
                        visit(k, off + self.length[j])
            if nh > self.length[sh.lane]:
                for k in self.succ[sh.lane]:
                    visit(k, self.length[sh.lane])
        return out

    def merge(self, shadows, now):
        shadows = sorted(shadows, key=lambda s: (s.lane, s.lo))
        out, i = [], 0
        while i < len(shadows):
            group, hi = [shadows[i]], shadows[i].hi
            i += 1
            while i < len(shadows) and shadows[i].lane == group[0].lane and shadows[i].lo <= hi:
                group.append(shadows[i])
                hi = max(hi, shadows[i].hi)
                i += 1
            if len(group) == 1:
                out.append(group[0])
                continue
            # where was every vehicle of the union at each anchor time? behind all members' marks
            def mark(member, tau):
                return max([a for t, a in member.anchors if t <= tau], default=-np.inf)
            times = {t for m in group for t, _ in m.anchors}
            joint = [(tau, min(mark(m, tau) for m in group)) for tau in times]
            joint = [(tau, a) for tau, a in joint if a > -np.inf]
            out.append(RefShadow(group[0].lane, min(s.lo for s in group), hi, max(s.v for s in group),
                                 any(s.open for s in group), self.reduce(joint, hi, now)))
        return out

    def subtract(self, shadows, vis, now):
        out = []
        for sh in shadows:
            ivs = [(a, b) for a, b in vis.of_lane(sh.lane) if b >= sh.lo and a <= sh.hi]
            # a piece is "cut" when a visible interval lies right behind it
            pieces, cur, cut = [], sh.lo, False
            for a, b in ivs:
                if a > cur:
                    pieces.append((cur, a, cut))
                cur, cut = max(cur, b), True
            if not ivs:
                pieces = [(sh.lo, sh.hi, False)]
            elif cur < sh.hi:
                pieces.append((cur, sh.hi, True))
            for lo, hi, c in pieces:
                anchors = self.reduce(sh.anchors + [(now, lo)], hi, now) if c else list(sh.anchors)
                out.append(RefShadow(sh.lane, lo, hi, sh.v, sh.open and not c, anchors))
        return out

    def drop(self, shadows):
        by_lane: dict[int, list] = {}
        for sh in sorted(shadows, key=lambda s: (s.lane, s.lo)):
            by_lane.setdefault(sh.lane, []).append(sh)
        starts = lambda j: [s for s in by_lane.get(j, [])[:1] if s.lo <= K.EPS]
        ends = lambda j: [s for s in by_lane.get(j, [])[-1:] if s.hi >= self.length[j] - K.EPS]

        def chain(sh, seen, backwards):
            own = sh.hi - sh.lo
            touches = sh.lo <= K.EPS if backwards else sh.hi >= self.length[sh.lane] - K.EPS
            if not touches:
                return own
            if (self.src if backwards else self.sink)[sh.lane]:
                return np.inf
            nxt = [q for j in (self.pred if backwards else self.succ)[sh.lane]
                   for q in (ends(j) if backwards else starts(j)) if id(q) not in seen]
            return own + max([chain(q, seen | {id(q)}, backwards) for q in nxt], default=0.0)

        return [sh for lane in sorted(by_lane) for sh in by_lane[lane]
                if chain(sh, {id(sh)}, True) + chain(sh, {id(sh)}, False) - (sh.hi - sh.lo) > self.l_min]

    @staticmethod
    def to_state(shadows) -> np.ndarray:
        S = np.zeros((K.NCOL, len(shadows)))
        for i, sh in enumerate(shadows):
            S[:K.NANC, i] = sh.lane, sh.lo, sh.hi, sh.v, float(sh.open)
            S[K.NANC, i] = len(sh.anchors)
            for m, (t, a) in enumerate(sh.anchors):
                S[K.T0 + m, i], S[K.A0 + m, i] = t, a
        return S


@pytest.fixture
def reference():
    return ReferenceTracker


# ----------------------------------------------------------------------------- random worlds and the check


@pytest.fixture
def random_world():
    return SimpleNamespace(graph=random_graph, ring=ring_graph, gap=gap_world, spec=spec_graph,
                           history=random_history)


def reference_tracker(model: HiddenModel) -> Tracker:
    """(init, step) of the plain-Python ``ReferenceTracker`` on a model."""
    ref = ReferenceTracker(model)
    box = {}

    def init(vis, t):
        box["s"] = ref.initial(vis, t)
        return ref.to_state(box["s"])

    def step(S, now, dt, vis):
        box["s"] = ref.step(box["s"], now, dt, vis)
        return ref.to_state(box["s"])
    return Tracker(init, step)


@pytest.fixture
def soundness():
    return SimpleNamespace(check=check_world, kernel=kernel_tracker, reference=reference_tracker,
                           odd=ODD(), model=HiddenModel.of)
