"""Test machinery of the hidden-set tests, handed out as fixtures:

* ``reference``: a plain-Python hidden-set tracker (shadows as objects, chains enumerated path
  by path), the slow, obviously-correct twin of the numba ``step_kernel``. It looks the speed
  bound up in ``occsim.hidden.speed_bound`` at call time, so a test can mutate it.
* ``random_world``: random lane graphs (short junction-like lanes, merges, splits, lanes whose
  neighbours lie outside the graph) with random occlusion histories.
* ``soundness``: a vectorised fleet of admissible hidden vehicles driven through a history,
  checked against a tracker at every tick.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np
import pytest

from occsim.hidden import kernels as K
from occsim.hidden import speed_bound as sb
from occsim.hidden.hidden_set import HiddenModel, HiddenSet, VisibleIntervals
from occsim.road.lane_graph import LaneGraph
from occsim.odd import ODD
from occsim.road.lanes import Lane, RoadNetwork
from occsim.road.polyline import Polyline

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


# ----------------------------------------------------------------------------- random worlds


def straight_lane(lid, x0, y, length, limit, succ, pred, internal) -> Lane:
    return Lane(id=lid, edge_id=lid, index=0, centre=Polyline.from_points(np.array([[x0, y], [x0 + length, y]])),
                width=3.2, speed_limit=limit, successors=tuple(succ), predecessors=tuple(pred), is_internal=internal)


def random_graph(rng) -> LaneGraph:
    """Layers of lanes, long roads alternating with short junction lanes, each lane feeding a
    random non-empty subset of the next layer; one lane of the first and last layers is left
    out of the graph so that some lanes have neighbours outside it."""
    n_layers = int(rng.integers(3, 6))
    layers = [[f"L{i}_{k}" for k in range(int(rng.integers(1, 4)))] for i in range(n_layers)]
    succ = {lid: [] for layer in layers for lid in layer}
    pred = {lid: [] for lid in succ}
    for a, b in zip(layers, layers[1:]):
        for lid in a:
            for t in rng.choice(b, size=int(rng.integers(1, len(b) + 1)), replace=False):
                succ[lid].append(str(t))
                pred[str(t)].append(lid)
        for t in b:
            if not pred[t]:
                src = str(rng.choice(a))
                succ[src].append(t)
                pred[t].append(src)
    lanes, x = {}, 0.0
    for i, layer in enumerate(layers):
        internal = i % 2 == 1
        for k, lid in enumerate(layer):
            length = float(rng.uniform(1.5, 8.0) if internal else rng.uniform(15.0, 70.0))
            lanes[lid] = straight_lane(lid, x, 5.0 * k, length, float(rng.choice([8.0, 12.0, 15.0])),
                                       succ[lid], pred[lid], internal)
        x += 80.0
    net = RoadNetwork(lanes=lanes, junction_shapes={}, edge_lanes={lid: (lid,) for lid in lanes})
    keep = [lid for lid in lanes]
    for layer in (layers[0], layers[-1]):
        if len(layer) > 1 and rng.random() < 0.7:
            keep.remove(str(rng.choice(layer)))
    return LaneGraph.from_lanes(net, keep)


def spec_graph(spec: dict, keep=None, limit: float = 12.0) -> LaneGraph:
    """A graph of straight lanes from ``{id: (length, successors, predecessors)}``; lanes
    whose id starts with ":" are junction-internal. ``keep``: the lanes of interest (all)."""
    lanes = {lid: straight_lane(lid, 50.0 * k, 0.0, length, limit, succ, pred, lid.startswith(":"))
             for k, (lid, (length, succ, pred)) in enumerate(spec.items())}
    net = RoadNetwork(lanes=lanes, junction_shapes={}, edge_lanes={lid: (lid,) for lid in lanes})
    return LaneGraph.from_lanes(net, list(keep or lanes))


def ring_graph() -> LaneGraph:
    """A loop of three lanes (a roundabout-like cycle) fed by a source lane and left through
    a sink lane: the relaxation over chains and the overflow search must cope with cycles."""
    return spec_graph({"in": (40.0, ["r0"], []), "r0": (20.0, [":r1"], ["in", "r2"]),
                       ":r1": (5.0, ["r2", "out"], ["r0"]), "r2": (30.0, ["r0"], [":r1"]),
                       "out": (40.0, [], [":r1"])})


def gap_world(gap: float = 25.0, n_ticks: int = 60, limit: float = 15.0):
    """One 300 m lane seen everywhere but a ``gap`` [m] after 100 m (a parked truck's shadow),
    every tick: (graph, history)."""
    ln = straight_lane("A", 0.0, 0.0, 300.0, limit, [], [], False)
    net = RoadNetwork(lanes={"A": ln}, junction_shapes={}, edge_lanes={"A": ("A",)})
    g = LaneGraph.from_lanes(net, ["A"])
    vis = VisibleIntervals.from_mapping(g, {"A": np.array([[0.0, 100.0], [100.0 + gap, 300.0]])})
    return g, [vis] * n_ticks


def random_history(rng, graph: LaneGraph, n_ticks: int, kind: str) -> list[VisibleIntervals]:
    """Per tick, visible intervals on every lane. ``chaos``: fresh random intervals each tick;
    ``drift``: intervals (some single points) that wander, grow, shrink and respawn, with
    blind ticks; ``mask``: runs of visible samples every 0.5 m from a moving random field."""
    Kl = len(graph)
    out = []
    if kind == "drift":
        m = 3
        c = rng.uniform(0, 1, (Kl, m)) * graph.length[:, None]
        w = rng.choice([0.0, 1.0, 4.0, 10.0], (Kl, m)) * rng.uniform(0.5, 1.5, (Kl, m))
        bias = rng.normal(0, 2.0, (Kl, m))
    for _ in range(n_ticks):
        if kind == "chaos":
            n = rng.poisson(1.5, Kl)
            lanes = np.repeat(np.arange(Kl), n)
            cc = rng.uniform(-5, graph.length[lanes] + 5)
            ww = rng.choice([0.0, 0.5, 3.0, 12.0], len(lanes)) * rng.random(len(lanes))
            iv = {graph.lane_ids[j]: np.column_stack([cc[lanes == j] - ww[lanes == j], cc[lanes == j] + ww[lanes == j]])
                  for j in range(Kl)}
            out.append(VisibleIntervals.from_mapping(graph, iv))
        elif kind == "drift":
            c += bias * 0.2 + rng.normal(0, 0.7, c.shape)
            w = np.clip(w + rng.normal(0, 0.3, w.shape), 0, 15) * (w > 0)
            re = rng.random(c.shape) < 0.02
            c[re] = (rng.random(c.shape) * graph.length[:, None])[re]
            if rng.random() < 0.15:
                out.append(VisibleIntervals.nothing(graph))
                continue
            iv = {graph.lane_ids[j]: np.column_stack([c[j] - w[j], c[j] + w[j]]) for j in range(Kl)}
            out.append(VisibleIntervals.from_mapping(graph, iv))
        else:
            lane, s = [], []
            for j in range(Kl):
                sj = np.arange(0.0, graph.length[j] + 1e-9, 0.5)
                lane.append(np.full(len(sj), j))
                s.append(sj)
            lane, s = np.concatenate(lane), np.concatenate(s)
            if not out:
                phase = rng.uniform(0, 2 * np.pi, (Kl, 3))
                freq = rng.uniform(0.02, 0.3, (Kl, 3))
                speed = rng.normal(0, 0.4, (Kl, 3))
            phase += speed
            field = np.sum(np.sin(freq[lane] * s[:, None] + phase[lane]), axis=1)
            out.append(VisibleIntervals.from_mask(lane, s, field > 0.8, Kl))
    return out


@pytest.fixture
def random_world():
    return SimpleNamespace(graph=random_graph, ring=ring_graph, gap=gap_world, spec=spec_graph,
                           history=random_history)


# ----------------------------------------------------------------------------- the fleet


class Fleet:
    """N admissible hidden vehicles: each follows a random lane path (successors at lane
    ends, the outside of the graph beyond sources and sinks), length >= l_min, speed in
    [0, the lowest cap on its path], piecewise-constant acceleration in [-d_max, a_max]
    switched four times per tick, integrated exactly (clipped at 0 and the cap)."""

    def __init__(self, rng, model: HiddenModel, S0: np.ndarray, n: int, duration: float):
        g, odd = model.graph, model.odd
        self.rng, self.odd, self.model = rng, odd, model
        n_in = int(0.85 * n)
        self.L = np.where(rng.random(n) < 0.3, odd.l_min, rng.uniform(odd.l_min, odd.l_min + 12.0, n))
        # inside vehicles: fronts in initial shadows (biased to fit, some hugging the rear edge)
        lens = S0[K.HI] - S0[K.LO]
        k = rng.choice(S0.shape[1], n_in, p=(lens + 1.0) / np.sum(lens + 1.0))
        lo, hi, L = S0[K.LO, k], S0[K.HI, k], self.L[:n_in]
        u = rng.random(n_in)
        x_fit = np.where(hi - lo > L, lo + L + u * np.maximum(hi - lo - L, 0), lo + u * (hi - lo))
        x_hug = lo + L + rng.uniform(0, 0.3, n_in)
        x0 = np.where(rng.random(n_in) < 0.2, x_hug, np.where(rng.random(n_in) < 0.8, x_fit, lo + u * (hi - lo)))
        lane0 = S0[K.LANE, k].astype(int)
        # entering vehicles: waiting outside a source lane
        srcs = np.flatnonzero(g.is_source)
        lane1 = rng.choice(srcs, n - n_in)
        x1 = -rng.uniform(0.0, model.cap.max() * duration, n - n_in)
        lane0, x0 = np.concatenate([lane0, lane1]), np.concatenate([x0, x1])
        entering = np.arange(n) >= n_in
        self._build_paths(lane0, entering, duration)
        self.x = x0
        self.cap = np.min(np.where(self.lanes >= 0, model.cap[np.maximum(self.lanes, 0)], np.inf), axis=1)
        r = rng.random(n)
        self.v = np.where(r < 0.3, 0.0, np.where(r < 0.5, self.cap, rng.random(n) * self.cap))
        self.mode = rng.choice(4, n, p=[0.4, 0.2, 0.3, 0.1])  # random, full throttle, stop-go, brake-go
        self.v[self.mode == 2] = 0.0
        self.t_go = rng.uniform(0, duration, n)
        self.acc = np.zeros(n)
        self.t = 0.0

    def _walk(self, start_lane, start_off, need, forward):
        """Slots of lane paths from ``start_lane`` forward (or backward) until ``need``."""
        g, rng = self.model.graph, self.rng
        nbrs = g.successors if forward else g.predecessors
        open_end = self.model.sink if forward else g.is_source
        off, flat = csr(nbrs)
        cnt = np.diff(off)
        cur, edge = start_lane.copy(), start_off.copy()
        active = (edge < need) if forward else (edge > need)
        slots = []
        while active.any():
            c = cnt[cur]
            out = open_end[cur] & ((c == 0) | (rng.random(len(cur)) * (c + 1) < 1))
            pick = flat[np.minimum(off[cur] + (rng.random(len(cur)) * np.maximum(c, 1)).astype(int), len(flat) - 1)] \
                if len(flat) else np.zeros(len(cur), int)
            nxt = np.where(out, -1, pick)
            ln = np.where(nxt >= 0, g.length[np.maximum(nxt, 0)], np.inf)
            a, b = (edge, edge + ln) if forward else (edge - ln, edge)
            slots.append((np.where(active, nxt, -2), a, b))
            edge = np.where(active, b if forward else a, edge)
            active &= (nxt >= 0) & ((edge < need) if forward else (edge > need))
            cur = np.where(active, nxt, cur)
        return slots

    def _build_paths(self, lane0, entering, duration):
        g = self.model.graph
        n = len(lane0)
        length0 = g.length[lane0]
        fwd = self._walk(lane0, length0, length0 + self.model.cap.max() * duration + 1.0, True)
        back = self._walk(lane0, np.zeros(n), np.where(entering, 1.0, -self.L - 20.0), False)
        back = [(np.where(entering, -2, l), a, b) for l, a, b in back]
        back.append((np.where(entering, -1, -2), np.full(n, -np.inf), np.zeros(n)))
        slots = back[::-1] + [(lane0, np.zeros(n), length0)] + fwd
        self.lanes = np.stack([s[0] for s in slots], axis=1)
        self.start = np.stack([s[1] for s in slots], axis=1)
        self.end = np.stack([s[2] for s in slots], axis=1)
        self.start[self.lanes == -2] = np.inf  # unused slots never hold the front
        self.end[self.lanes == -2] = np.inf

    def advance(self, dt: float, substeps: int = 4):
        a_max, d_max, rng = self.odd.a_max, self.odd.d_max, self.rng
        h = dt / substeps
        n = len(self.x)
        throttle, scripted = self.mode == 1, self.mode >= 2
        for _ in range(substeps):
            # a third of the vehicles switch: to full throttle, full brake, coasting or anything between
            u, w = rng.random(n), rng.random(n)
            new = np.where(w < 0.15, a_max, np.where(w < 0.3, -d_max, np.where(w < 0.4, 0.0,
                                                                               -d_max + (w - 0.4) / 0.6 * (a_max + d_max))))
            acc = np.where(u < 0.3, new, self.acc)
            acc = np.where(throttle, a_max, acc)
            acc = np.where(scripted, np.where(self.t >= self.t_go, a_max, -d_max), acc)
            self.acc = acc
            v = self.v
            with np.errstate(divide="ignore", invalid="ignore"):
                tc = np.where(acc > 0, (self.cap - v) / acc, np.where(acc < 0, v / -acc, np.inf))
            tc = np.clip(tc, 0.0, h)
            v_end = np.where(tc < h, np.where(acc > 0, self.cap, 0.0), v + acc * h)
            self.x = self.x + v * tc + 0.5 * acc * tc * tc + v_end * (h - tc)
            self.v = np.clip(v_end, 0.0, self.cap)
            self.t += h

    def parts(self):
        """Body parts on graph lanes: (vehicle, lane, u, w, holds_front) in lane coordinates."""
        x = self.x[:, None]
        f = np.argmax((self.start < x) & (x <= self.end), axis=1)  # slot of the front
        q_max = int(np.max(self.L) / np.min(self.model.graph.length)) + 2
        rows, cols, fr = [], [], []
        for q in range(min(q_max, self.lanes.shape[1])):
            ok = f - q >= 0
            rows.append(np.flatnonzero(ok))
            cols.append((f - q)[ok])
            fr.append(np.full(int(ok.sum()), q == 0))
        r, c, front = np.concatenate(rows), np.concatenate(cols), np.concatenate(fr)
        on = self.lanes[r, c] >= 0
        r, c, front = r[on], c[on], front[on]
        lane, st, en = self.lanes[r, c], self.start[r, c], self.end[r, c]
        lo, hi = np.maximum(self.x[r] - self.L[r], st), np.minimum(self.x[r], en)
        keep = hi >= lo
        return r[keep], lane[keep], (lo - st)[keep], (hi - st)[keep], front[keep]


def csr(lists):
    off = np.zeros(len(lists) + 1, dtype=np.int64)
    off[1:] = np.cumsum([len(x) for x in lists])
    return off, np.array([j for x in lists for j in x], dtype=np.int64)


def run_soundness(model: HiddenModel, history, dt, n, seed, init, step, tol=1e-7) -> dict:
    """Drive ``n`` vehicles through ``history`` against a tracker given as ``init(vis, t) ->
    state`` and ``step(state, now, dt, vis) -> state``. A vehicle is *hidden* while no visible
    point has been inside its body; every hidden vehicle must have each body part inside a
    shadow of its lane and its speed at most the ``v_hi`` of the shadow holding its front."""
    rng = np.random.default_rng(seed)
    S = init(history[0], 0.0)
    fleet = Fleet(rng, model, S, n, dt * (len(history) - 1))
    G = np.concatenate([[0.0], np.cumsum(model.graph.length + 10.0)])
    seen = np.zeros(n, bool)
    bad = np.zeros(n, bool)
    checked = np.zeros(n, bool)
    n_checks = 0
    for k, vis in enumerate(history):
        if k:
            fleet.advance(dt)
            S = step(S, k * dt, dt, vis)
        r, lane, u, w, front = fleet.parts()
        owner = np.repeat(np.arange(len(model.graph)), np.diff(vis.off))
        on_lane = (vis.hi >= 0) & (vis.lo <= model.graph.length[owner])  # only lane points count
        owner = owner[on_lane]
        vlo = np.maximum(vis.lo[on_lane], 0.0) + G[owner]
        vhi = np.minimum(vis.hi[on_lane], model.graph.length[owner]) + G[owner]
        if len(vlo):
            i = np.searchsorted(vhi, u + G[lane], side="left")
            hit = (i < len(vlo)) & (vlo[np.minimum(i, len(vlo) - 1)] <= w + G[lane])
            seen[r[hit]] = True
        live = ~seen[r] & (w > u)
        r, lane, u, w, front = r[live], lane[live], u[live], w[live], front[live]
        slo, shi = S[K.LO] + G[S[K.LANE].astype(int)], S[K.HI] + G[S[K.LANE].astype(int)]
        if len(shi):
            j = np.minimum(np.searchsorted(shi, w + G[lane] - tol, side="left"), len(shi) - 1)
            inside = (S[K.LANE, j] == lane) & (slo[j] <= u + G[lane] + tol) & (shi[j] >= w + G[lane] - tol)
            fast = front & (fleet.v[r] > S[K.VHI, j] + tol)
        else:
            inside, fast = np.zeros(len(r), bool), np.zeros(len(r), bool)
        bad[r[~inside | fast]] = True
        checked[r] = True
        n_checks += len(r)
    return {"vehicles": int(checked.sum()), "escapes": int(bad.sum()), "checks": n_checks,
            "never_seen": int((checked & ~seen).sum())}


def kernel_tracker(model: HiddenModel):
    """(init, step) of the production HiddenSet on a model."""
    def init(vis, t):
        return HiddenSet.initial(model.graph, vis, t, model.odd).state

    def step(S, now, dt, vis):
        return HiddenSet(model, now - dt, S).step(dt, vis).state
    return init, step


def reference_tracker(model: HiddenModel):
    ref = ReferenceTracker(model)
    box = {}

    def init(vis, t):
        box["s"] = ref.initial(vis, t)
        return ref.to_state(box["s"])

    def step(S, now, dt, vis):
        box["s"] = ref.step(box["s"], now, dt, vis)
        return ref.to_state(box["s"])
    return init, step


@pytest.fixture
def soundness():
    return SimpleNamespace(run=run_soundness, kernel=kernel_tracker, reference=reference_tracker,
                           odd=ODD(), model=HiddenModel.of)
