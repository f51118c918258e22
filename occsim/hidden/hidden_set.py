"""The hidden set (paper §IV-B, UpdateHidden): where an unseen vehicle could be now.

For each lane of interest the set is a few *shadows*: an interval ``[lo, hi]`` of lane arc
length that contains every body point of every undetected vehicle on that lane, an upper
speed bound ``v_hi`` (lower bound 0) of the vehicles whose *front* is in the shadow, a flag
``open_rear`` (vehicles may still enter from outside the graph at the lane's start) and
observation anchors that tighten ``v_hi`` from the history (see ``speed_bound``).

It is a forward reach-avoid set: it starts as everything unseen, is propagated with the ODD
(no reversing, acceleration <= a_max, speed <= the lane's cap, flowing into successor lanes,
new vehicles entering at sources), and loses whatever becomes visible. Space that was visible
and is hidden again holds no hidden vehicle. A connected hidden piece (joined across lane
joints) of length <= l_min holds none either, since the detection rule is: a vehicle is seen
iff a visible point lies within its body on the lanes it occupies.

``HiddenSet`` is immutable: ``propagate``, ``observe`` and ``step`` return a new set and share
nothing mutable with the old one, so ``copy()`` is free and planner nodes can branch freely.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field
from functools import cached_property
from typing import Mapping, Union

import numpy as np

from occsim.hidden import kernels as _k
from occsim.road.lane_graph import LaneGraph
from occsim.odd import ODD
from occsim.hidden.follower_duty import EgoOnLanes, bound_flags
from occsim.hidden.shadows import ShadowArrays
from occsim.hidden.speed_bound import max_displacement


def lane_speed_caps(graph: LaneGraph, odd: ODD) -> np.ndarray:
    """Top speed of a hidden vehicle whose front is on each lane [m/s]: the lane's legal
    limit plus ``odd.v_tol``. SUMO gives junction-internal lanes a turning-speed estimate,
    not a limit, so an internal lane takes the highest limit among the lanes that its chain
    of internal lanes joins (vehicles may take a turn at the road's limit)."""
    limit = np.array(graph.speed_limit, dtype=float)
    internal = np.array([ln.is_internal for ln in graph.lanes], dtype=bool)
    out = limit.copy()
    for i in np.flatnonzero(internal):
        seen, stack = {i}, [i]
        while stack:
            j = stack.pop()
            for k in graph.predecessors[j] + graph.successors[j]:
                out[i] = max(out[i], limit[k])
                if internal[k] and k not in seen:
                    seen.add(k)
                    stack.append(k)
    return out + odd.v_tol


def _csr(lists: tuple[tuple[int, ...], ...]) -> tuple[np.ndarray, np.ndarray]:
    off = np.zeros(len(lists) + 1, dtype=np.int64)
    off[1:] = np.cumsum([len(x) for x in lists])
    flat = np.array([j for x in lists for j in x], dtype=np.int64)
    return off, flat


@dataclass(frozen=True, eq=False)
class HiddenModel:
    """A lane graph and an ODD packed as flat arrays for the kernels (built once per pair).

    Attributes:
        graph: the lanes of interest.
        odd: the hidden vehicles' bounds.
        cap: (K,) top speed with the front on each lane [m/s] (``lane_speed_caps``).
        cap_down: (K,) top speed on the lane or anywhere downstream of it [m/s].
        sink: (K,) True where the lane's end leads outside the graph (or nowhere).
        kernel: all of it as the kernels' one model argument (``kernels.ModelArrays``).
    """

    graph: LaneGraph
    odd: ODD
    cap: np.ndarray
    cap_down: np.ndarray
    sink: np.ndarray
    kernel: _k.ModelArrays = field(repr=False)

    @staticmethod
    def of(graph: LaneGraph, odd: ODD) -> "HiddenModel":
        """The (cached) model of ``graph`` under ``odd``."""
        per_graph = _MODELS.setdefault(graph, {})
        if odd not in per_graph:
            per_graph[odd] = HiddenModel._build(graph, odd)
        return per_graph[odd]

    @staticmethod
    def _build(graph: LaneGraph, odd: ODD) -> "HiddenModel":
        cap = lane_speed_caps(graph, odd)
        cap_down = cap.copy()
        for _ in range(len(graph) + 1):
            nxt = np.array([max([cap_down[i]] + [cap_down[j] for j in graph.successors[i]])
                            for i in range(len(graph))])
            if np.array_equal(nxt, cap_down):
                break
            cap_down = nxt
        sink = np.array([len(graph.successors[i]) < len(set(ln.successors)) or not ln.successors
                         for i, ln in enumerate(graph.lanes)], dtype=bool)
        succ_off, succ = _csr(graph.successors)
        pred_off, pred = _csr(graph.predecessors)
        length = np.ascontiguousarray(graph.length, dtype=float)
        src = np.ascontiguousarray(graph.is_source, dtype=bool)
        stride = float(length.max()) + 1.0
        arrays = (length, cap, cap_down, src, sink, succ_off, succ, pred_off, pred)
        for a in arrays:
            a.setflags(write=False)
        return HiddenModel(graph=graph, odd=odd, cap=cap, cap_down=cap_down, sink=sink,
                           kernel=_k.ModelArrays(*arrays, stride, float(odd.a_max), float(odd.l_min)))


_MODELS: "weakref.WeakKeyDictionary[LaneGraph, dict[ODD, HiddenModel]]" = weakref.WeakKeyDictionary()


@dataclass(frozen=True, eq=False)
class VisibleIntervals:
    """Visible parts of every lane of interest as closed intervals, packed for the kernels.

    Attributes:
        off: (K+1,) lane ``i`` owns intervals ``off[i]:off[i+1]``.
        lo: (M,) interval starts in lane arc length [m], sorted within each lane.
        hi: (M,) interval ends [m]; intervals of a lane are disjoint.
    """

    off: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    @staticmethod
    def from_mapping(graph: LaneGraph, visible: Mapping[str, np.ndarray]) -> "VisibleIntervals":
        """From lane id -> (k, 2) closed intervals ``[a, b]``. Lanes absent from the mapping
        are entirely hidden; ids that are not lanes of interest are ignored. Overlapping
        intervals are fused."""
        parts, idx, count = [], [], []
        for i, lid in enumerate(graph.lane_ids):
            iv = visible.get(lid)
            if iv is not None and len(iv):
                parts.append(iv)
                idx.append(i)
                count.append(len(iv))
        if not parts:
            return VisibleIntervals.nothing(graph)
        a = np.asarray(np.concatenate(parts), dtype=float)
        if a.ndim != 2 or a.shape[1] != 2:
            raise ValueError(f"visible intervals must be (k, 2) arrays, got shape {a.shape} in total")
        owner = np.array(idx, dtype=np.int64)
        off, lo, hi = _k.pack_intervals(owner, np.array(count, dtype=np.int64),
                                        np.ascontiguousarray(a), len(graph))
        if off[0] < 0:
            raise ValueError(f"visible intervals of lane {graph.lane_ids[-off[0] - 1]!r} must be "
                             f"finite with start <= end")
        return VisibleIntervals(off=off, lo=lo, hi=hi)

    @staticmethod
    def from_mask(lane: np.ndarray, s: np.ndarray, mask: np.ndarray, n_lanes: int) -> "VisibleIntervals":
        """From lane samples sorted by (lane index, s): a run of visible samples from ``s_i``
        to ``s_j`` on one lane gives the interval ``[s_i, s_j]``."""
        off, lo, hi = _k.intervals_from_mask(np.ascontiguousarray(lane, dtype=np.int64),
                                             np.ascontiguousarray(s, dtype=float),
                                             np.ascontiguousarray(mask, dtype=np.bool_), int(n_lanes))
        return VisibleIntervals(off=off, lo=lo, hi=hi)

    @staticmethod
    def nothing(graph: LaneGraph) -> "VisibleIntervals":
        """Nothing visible anywhere."""
        return VisibleIntervals(off=np.zeros(len(graph) + 1, dtype=np.int64), lo=np.zeros(0), hi=np.zeros(0))

    def of_lane(self, i: int) -> np.ndarray:
        """(k, 2) intervals of lane ``i`` [m]."""
        return np.column_stack([self.lo[self.off[i]:self.off[i + 1]], self.hi[self.off[i]:self.off[i + 1]]])


Visible = Union[VisibleIntervals, Mapping[str, np.ndarray]]


@dataclass(frozen=True, eq=False)
class HiddenSet:
    """Shadows on the lanes of interest at time ``t``.

    Attributes:
        model: the lane graph and ODD it lives on.
        t: time of the set [s].
        state: (NCOL, N) kernel layout (see ``kernels.layout``), shadows sorted by (lane,
            lo); made read-only on construction, since copies share it.
    """

    model: HiddenModel
    t: float
    state: np.ndarray = field(repr=False)

    def __post_init__(self):
        self.state.setflags(write=False)  # shared by every copy: nobody may write into it

    @staticmethod
    def initial(graph: LaneGraph, visible: Visible, t: float, odd: ODD) -> "HiddenSet":
        """Everything on the lanes of interest that is not visible at time ``t`` [s]."""
        model = HiddenModel.of(graph, odd)
        K = len(graph)
        S = np.zeros((_k.NCOL, K))
        S[_k.LANE] = np.arange(K)
        S[_k.HI] = graph.length
        S[_k.VHI] = model.cap
        S[_k.OPEN] = graph.is_source
        return HiddenSet(model, float(t), S).observe(visible)

    def _run(self, dt: float, visible: Visible | None) -> "HiddenSet":
        _check_step(dt)
        vis = self._pack(visible) if visible is not None else _NO_VIS
        now = self.t + dt
        S = _k.step_kernel(self.state, now, float(dt), visible is not None, vis.off, vis.lo, vis.hi,
                           self.model.kernel)
        return HiddenSet(self.model, now, S)

    def _pack(self, visible: Visible) -> VisibleIntervals:
        if isinstance(visible, VisibleIntervals):
            if visible.off.shape[0] != len(self.model.graph) + 1:
                raise ValueError("visible intervals were packed for another lane graph")
            return visible
        return VisibleIntervals.from_mapping(self.model.graph, visible)

    def propagate(self, dt: float) -> "HiddenSet":
        """The set ``dt`` [s] later with no observation in between (the FRS mode)."""
        return self._run(dt, None)

    def observe(self, visible: Visible, t: float | None = None) -> "HiddenSet":
        """Remove what is visible now. ``t`` [s], if given, must be the set's own time."""
        if t is not None and abs(t - self.t) > 1e-9:
            raise ValueError(f"observation at t={t} but the hidden set is at t={self.t}; propagate first")
        return self._run(0.0, visible)

    def step(self, dt: float, visible: Visible) -> "HiddenSet":
        """``propagate(dt)`` then ``observe(visible)`` in one kernel call."""
        return self._run(dt, visible)

    def observe_then_step(self, visible: Visible, dt: float, visible_next: Visible) -> "HiddenSet":
        """``observe(visible).step(dt, visible_next)`` in one kernel call."""
        _check_step(dt)
        a, b = self._pack(visible), self._pack(visible_next)
        S = _k.observe_step_kernel(self.state, self.t, float(dt), a.off, a.lo, a.hi, b.off, b.lo, b.hi,
                                   self.model.kernel)
        return HiddenSet(self.model, self.t + dt, S)

    def emptied(self) -> "HiddenSet":
        """A set on the same lanes and ODD at the same time with no shadow at all."""
        S = np.zeros((_k.NCOL, 0))
        S.setflags(write=False)
        return HiddenSet(self.model, self.t, S)

    def insert(self, shadows: ShadowArrays) -> "HiddenSet":
        """The set with more shadows added (e.g. the reach of a tracked vehicle that has just
        gone out of sight). Overlapping shadows fuse; a fused shadow keeps only anchors that
        hold for all its members, so the new ones (which carry none) make it lose them, and
        the new ones are unbound, so a shadow they fuse with loses its follower flag."""
        if len(shadows) == 0:
            return self
        n = len(shadows)
        add = np.zeros((_k.NCOL, n))
        add[_k.LANE] = shadows.lane
        add[_k.LO] = shadows.lo
        add[_k.HI] = shadows.hi
        add[_k.VHI] = np.minimum(shadows.v_hi, self.model.cap[np.asarray(shadows.lane, dtype=np.int64)])
        add[_k.OPEN] = shadows.open_rear
        add[_k.BOUND] = _k.BOUND_NO   # vehicles that went out of sight: not known to be bound
        S = np.ascontiguousarray(np.concatenate([self.state, add], axis=1))
        merged = _k.merge(S, self.t, self.model.kernel)
        merged.setflags(write=False)
        return HiddenSet(self.model, self.t, merged)

    def bind_followers(self, ego: EgoOnLanes, delay: float, held: np.ndarray | None = None) -> "HiddenSet":
        """The set with every shadow's follower flag set for the ego's pose ``ego`` (where it
        is certainly present, its rear and stopping point there; docs/DESIGN.md §1.2, duty
        history): bound if on such a lane, wholly behind the rear, with the lane's entrants
        compliant, and bound already or compliant at its corner ``(hi, v_hi)``; unbound
        otherwise. ``delay`` [s]: the follower's reaction delay (``DangerParams.follower_delay``).
        Applied by the tracker every tick from the ego's true pose and by the hybrid planner's
        nodes from their planned poses; nothing else about the set changes. ``held``: if
        given, the lanes in which the ego has stayed certainly present since the flags were
        last set (a planning edge's intermediate poses); a flag on any other lane is dropped
        before the update."""
        return self.with_bound_row(self.bound_row(ego, delay, held))

    def bound_row(self, ego: EgoOnLanes, delay: float, held: np.ndarray | None = None) -> np.ndarray:
        """The kernel row ``BOUND`` that ``bind_followers`` would give the set (``BOUND_YES``
        or ``BOUND_NO`` per shadow)."""
        S = self.state
        lane = S[_k.LANE].astype(np.int64)
        was = S[_k.BOUND] == _k.BOUND_YES
        if held is not None:
            keep = set(np.asarray(held, dtype=np.int64).tolist())
            was = was & np.array([k in keep for k in lane.tolist()], dtype=bool)
        flags = bound_flags(lane, S[_k.HI], S[_k.VHI], was, ego, self.model.cap, self.model.odd, float(delay))
        return np.where(flags, _k.BOUND_YES, _k.BOUND_NO)

    def with_bound_row(self, row: np.ndarray) -> "HiddenSet":
        """The set with its ``BOUND`` row replaced (``bound_row``); itself if nothing changes."""
        if np.array_equal(row, self.state[_k.BOUND]):
            return self   # the set is immutable
        out = self.state.copy()
        out[_k.BOUND] = row
        return HiddenSet(self.model, self.t, out)

    def copy(self) -> "HiddenSet":
        """An independent handle (the state is immutable, so nothing is copied)."""
        return HiddenSet(self.model, self.t, self.state)

    def __len__(self) -> int:
        return int(self.state.shape[1])

    @cached_property
    def _arrays(self) -> ShadowArrays:
        S = self.state
        out = ShadowArrays(lane=S[_k.LANE].astype(np.int64), lo=S[_k.LO], hi=S[_k.HI],
                           v_hi=S[_k.VHI], open_rear=S[_k.OPEN] > 0.5, bound=S[_k.BOUND] == _k.BOUND_YES)
        for a in (out.lane, out.open_rear, out.bound):
            a.setflags(write=False)
        return out

    def as_arrays(self) -> ShadowArrays:
        """The shadows as flat arrays (read-only views; lane = index into the LaneGraph)."""
        return self._arrays

    def anchors(self, k: int) -> np.ndarray:
        """(m, 2) observation anchors ``(t_k [s], a_k [m])`` of shadow ``k``: every vehicle
        with its front in the shadow had its rear beyond ``a_k`` at ``t_k``."""
        n = int(self.state[_k.NANC, k])
        return np.column_stack([self.state[_k.T0:_k.T0 + n, k], self.state[_k.A0:_k.A0 + n, k]])

    def reach_intervals(self, tau: float) -> tuple[np.ndarray, np.ndarray]:
        """Per shadow, the body interval ``(lo, hi)`` [m] its vehicles can occupy ``tau`` [s]
        from now, in the shadow lane's coordinates; ``hi`` beyond the lane's length continues
        on the lanes ``LaneGraph.downstream`` lists. Rears never move back, so ``lo`` stays."""
        a = self.as_arrays()
        reach = max_displacement(a.v_hi, tau, self.model.odd.a_max, self.model.cap_down[a.lane])
        return a.lo.copy(), a.hi + reach

    def reach_interval(self, k: int, tau: float) -> tuple[float, float]:
        """``reach_intervals(tau)`` of shadow ``k`` alone."""
        S = self.state
        lane = int(S[_k.LANE, k])
        reach = _k.max_disp1(S[_k.VHI, k], float(tau), self.model.odd.a_max, self.model.cap_down[lane])
        return float(S[_k.LO, k]), float(S[_k.HI, k] + reach)

    def total_length(self) -> float:
        """Summed length of all shadows [m] (``hidden_len_m`` in the trace)."""
        return float(np.sum(self.state[_k.HI] - self.state[_k.LO]))

    def occupancy_polygons(self) -> list:
        """Per shadow, a shapely polygon of the lane ribbon over ``[lo, hi]`` (for figures;
        an empty polygon for a zero-length shadow)."""
        from shapely.geometry import LineString, Polygon

        out = []
        a = self.as_arrays()
        for lane, lo, hi in zip(a.lane, a.lo, a.hi):
            ln = self.model.graph.lanes[lane]
            if hi - lo < 1e-6:
                out.append(Polygon())
                continue
            c = ln.centre
            s = np.concatenate([[lo], c.s[(c.s > lo) & (c.s < hi)], [hi]])
            out.append(LineString(c.position(s)).buffer(0.5 * ln.width, cap_style="flat", join_style="mitre"))
        return out


def _check_step(dt: float) -> None:
    if dt < 0 or not math.isfinite(dt):
        raise ValueError(f"propagation step must be finite and >= 0, got {dt}")


_NO_VIS = VisibleIntervals(off=np.zeros(1, dtype=np.int64), lo=np.zeros(0), hi=np.zeros(0))
