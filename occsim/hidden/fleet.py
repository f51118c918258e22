"""A fleet of random admissible hidden vehicles on a lane graph, vectorised over the fleet.

Each vehicle obeys the ODD the hidden set assumes (docs/DESIGN.md §2): it follows one lane path
(a successor at each lane end; the outside of the graph beyond sources and sinks), never
reverses, is at least ``l_min`` long, keeps its speed in ``[0, the lowest cap on its path]``
and its acceleration in ``[-d_max, a_max]``. The acceleration is piecewise constant, drawn
afresh four times per tick from four behaviours (random switching, full throttle, stop-and-go,
brake-then-go), and integrated exactly, clipped at 0 and at the cap. Most vehicles start inside
the initial hidden set (some hugging its rear edge), the rest wait outside a source lane.
"""

from __future__ import annotations

import numpy as np

from occsim.hidden import kernels as K
from occsim.hidden.hidden_set import HiddenModel

#: Share of the fleet that starts inside the initial hidden set (the rest enter at sources).
INSIDE_SHARE = 0.85
#: Acceleration switches per tick.
SUBSTEPS = 4


def _csr(lists) -> tuple[np.ndarray, np.ndarray]:
    off = np.zeros(len(lists) + 1, dtype=np.int64)
    off[1:] = np.cumsum([len(x) for x in lists])
    return off, np.array([j for x in lists for j in x], dtype=np.int64)


class Fleet:
    """``n`` admissible hidden vehicles, mutable state advanced in place.

    Attributes (arrays over the fleet):
        L: vehicle lengths [m]. x: front position along the vehicle's own path [m] (0 at the
        start of its first graph lane). v: speed [m/s]. cap: top speed, the lowest lane cap on
        the path [m/s]. lanes, start, end: (n, slots) the path as lane indices (-1: outside
        the graph, -2: unused slot) with each slot's start and end in path coordinates [m].
        t: the fleet's time [s].
    """

    def __init__(self, rng: np.random.Generator, model: HiddenModel, S0: np.ndarray, n: int, duration: float):
        """Draw ``n`` vehicles for a history of ``duration`` [s] that starts with the hidden
        set ``S0`` (kernel layout)."""
        g, odd = model.graph, model.odd
        self.rng, self.odd, self.model = rng, odd, model
        srcs = np.flatnonzero(g.is_source)
        if S0.shape[1] == 0 and len(srcs) == 0:
            raise ValueError("no hidden vehicle can exist: the initial hidden set is empty and no lane is a source")
        # all enter when nothing is hidden at the start; all start inside when nothing can enter
        n_in = int(INSIDE_SHARE * n) if S0.shape[1] and len(srcs) else (0 if len(srcs) else n)
        self.L = np.where(rng.random(n) < 0.3, odd.l_min, rng.uniform(odd.l_min, odd.l_min + 12.0, n))
        # inside vehicles: fronts in initial shadows (biased to fit, some hugging the rear edge)
        lens = S0[K.HI] - S0[K.LO]
        k = rng.choice(S0.shape[1], n_in, p=(lens + 1.0) / np.sum(lens + 1.0)) if n_in else np.zeros(0, dtype=int)
        lo, hi, L = S0[K.LO, k], S0[K.HI, k], self.L[:n_in]
        u = rng.random(n_in)
        x_fit = np.where(hi - lo > L, lo + L + u * np.maximum(hi - lo - L, 0), lo + u * (hi - lo))
        x_hug = lo + L + rng.uniform(0, 0.3, n_in)
        x0 = np.where(rng.random(n_in) < 0.2, x_hug, np.where(rng.random(n_in) < 0.8, x_fit, lo + u * (hi - lo)))
        lane0 = S0[K.LANE, k].astype(int)
        # entering vehicles: waiting outside a source lane
        lane1 = rng.choice(srcs, n - n_in) if n > n_in else np.zeros(0, dtype=int)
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
        self._q_max = min(int(np.max(self.L) / np.min(g.length)) + 2, self.lanes.shape[1])

    def __len__(self) -> int:
        return len(self.x)

    def _walk(self, start_lane, start_off, need, forward):
        """Slots of lane paths from ``start_lane`` forward (or backward) until ``need``."""
        g, rng = self.model.graph, self.rng
        nbrs = g.successors if forward else g.predecessors
        open_end = self.model.sink if forward else g.is_source
        off, flat = _csr(nbrs)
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
        back = [(np.where(entering, -2, lane), a, b) for lane, a, b in back]
        back.append((np.where(entering, -1, -2), np.full(n, -np.inf), np.zeros(n)))
        slots = back[::-1] + [(lane0, np.zeros(n), length0)] + fwd
        self.lanes = np.stack([s[0] for s in slots], axis=1)
        self.start = np.stack([s[1] for s in slots], axis=1)
        self.end = np.stack([s[2] for s in slots], axis=1)
        self.start[self.lanes == -2] = np.inf  # unused slots never hold the front
        self.end[self.lanes == -2] = np.inf

    def advance(self, dt: float, substeps: int = SUBSTEPS) -> None:
        """Move every vehicle on by ``dt`` [s], switching accelerations ``substeps`` times."""
        a_max, d_max, rng = self.odd.a_max, self.odd.d_max, self.rng
        h = dt / substeps
        n = len(self.x)
        throttle, scripted = self.mode == 1, self.mode >= 2
        for _ in range(substeps):
            # a third of the vehicles switch: to full throttle, full brake, coasting or anything between
            u, w = rng.random(n), rng.random(n)
            new = np.where(w < 0.15, a_max, np.where(w < 0.3, -d_max, np.where(
                w < 0.4, 0.0, -d_max + (w - 0.4) / 0.6 * (a_max + d_max))))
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

    def parts(self) -> tuple[np.ndarray, ...]:
        """Body parts on graph lanes, in lane coordinates [m]: ``(vehicle, lane, u, w,
        holds_front, holds_rear)``, the part covering ``[u, w]`` of ``lane``."""
        x = self.x[:, None]
        f = np.argmax((self.start < x) & (x <= self.end), axis=1)  # slot of the front
        rows, cols, fr = [], [], []
        for q in range(self._q_max):
            ok = f - q >= 0
            rows.append(np.flatnonzero(ok))
            cols.append((f - q)[ok])
            fr.append(np.full(int(ok.sum()), q == 0))
        r, c, front = np.concatenate(rows), np.concatenate(cols), np.concatenate(fr)
        on = self.lanes[r, c] >= 0
        r, c, front = r[on], c[on], front[on]
        lane, st, en = self.lanes[r, c], self.start[r, c], self.end[r, c]
        rear = self.x[r] - self.L[r]
        lo, hi = np.maximum(rear, st), np.minimum(self.x[r], en)
        keep = hi >= lo
        return r[keep], lane[keep], (lo - st)[keep], (hi - st)[keep], front[keep], (rear >= st)[keep]
