"""A* over the lattice, maximising progress at the end of the horizon.

Cost of an edge = the progress it forgoes relative to driving at the speed cap
(``v_cap * dt - ds``, never negative) plus small penalties supplied by the planner; a complete
plan also pays the progress it would forgo over ``LatticeSpec.tail_s`` past the horizon
accelerating flat out from its final speed (the horizon is shorter than the manoeuvres it
must start, such as an overtake). The heuristic is the progress a node must still forgo even
accelerating flat out to the horizon, which never overestimates, so the first complete plan
popped is optimal for the search's cost.
"""

from __future__ import annotations

import heapq
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning import _search_kernels as SK
from occsim.planning import _seed_kernels as SEEDS
from occsim.planning.lattice import LatticeSpec, node_key
from occsim.planning.progress import max_progress, time_to_stop_at


@dataclass(eq=False, slots=True)
class Node:
    """A search node. ``payload`` is planner-specific (e.g. the node's own hidden set)."""

    k: int
    state: EgoState
    action: tuple[float, float]
    g: float
    parent: "Node | None" = None
    payload: object = None
    checked: bool = True   # False: pushed without its safety check, which runs when popped
    key: tuple | None = None   # the duplicate-pruning key (``node_key``), when already known

    def path(self) -> list["Node"]:
        out, n = [], self
        while n is not None:
            out.append(n)
            n = n.parent
        return out[::-1]


@dataclass(frozen=True)
class SearchResult:
    """Attributes:
        nodes: the plan's nodes from the root, or empty when no plan was found.
        complete: whether the plan reaches the full horizon.
        expanded: nodes expanded.  generated: children checked (accept calls).  elapsed_ms: search time [ms].
    """

    nodes: tuple[Node, ...]
    complete: bool
    expanded: int
    generated: int
    elapsed_ms: float

    def info(self) -> dict:
        """The numbers a planner reports for the trace."""
        return {"nodes_expanded": self.expanded, "nodes_checked": self.generated,
                "search_ms": self.elapsed_ms, "plan_complete": self.complete}


def search(root: EgoState, spec: LatticeSpec, actions: np.ndarray, v_cap: Callable[[float], float],
           a_max: float, accept: Callable[[Node, EgoState, tuple[float, float]], tuple[bool, object]],
           penalty: Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], np.ndarray],
           root_payload: object = None,
           max_expansions: int = 4000, max_checks: int = 100000,
           seeds: np.ndarray | list[list[tuple[float, float]]] | None = None,
           tail_room: Callable[[EgoState], float] | None = None,
           v_cap_many: Callable[[np.ndarray], np.ndarray] | None = None,
           stop_line: Callable[[EgoState], float] | None = None, compiled=None) -> SearchResult:
    """Find the plan of ``spec.horizon_steps`` edges with the least cost.

    ``accept(parent, child_state, action)`` decides whether a child is admissible (collision
    and safety checks) and returns its payload. ``penalty(s, l, a_lon, a_lat)`` gives the
    planner's extra cost of the edges ending at (s, l) with those accelerations, for arrays.
    ``seeds`` are whole action sequences tried first (e.g. constant decelerations, the
    previous plan; an (m, n, 2) array or lists of (a_lon, a_lat), see ``seed_actions``): the
    cheapest that passes every check becomes the incumbent, which bounds
    the search (nodes that cannot beat it are not expanded) and is returned if the budget runs
    out first. Seeds count against the check budget like any node: they stop when it is
    spent (a replan's time stays bounded). Without a complete plan the
    deepest accepted node with the least cost is returned with ``complete=False``.

    Children are checked lazily: pushed with their cost, and passed to ``accept`` only when
    popped (the best open node) or when they complete a plan (a possible incumbent). A* pops
    few of the children it generates, so most never cost a check; every node of a returned
    plan has passed one.

    The budget counts expansions and checks (``max_checks``), never wall time, so that a
    run is reproducible: the same seed gives the same plan on any machine.

    ``tail_room(final_state)`` caps the progress a complete plan is credited with past the
    horizon (e.g. the room behind an observed leader); never below what a node is charged, so
    the heuristic stays admissible.

    ``v_cap_many(s)``: ``v_cap`` for an array of arc lengths (the seeds' caps come from it
    when given; it must agree with ``v_cap`` element by element).

    ``stop_line(final_state)``: the room [m] to the next place where the ego may have to stop
    (the creep stop line of a junction; on a junction's foe lane, the line of the next conflict
    after it; inf where none follows), since past it nothing is known yet. It caps the tail's
    credit too, and a plan also pays ``ARRIVAL_COST`` per second it would still need to come to
    rest there (``progress.time_to_stop_at``; at most ``tail_s``, so that the term is continuous
    where the cap starts to bind and vanishes at the line): all plans that can reach
    the line within the tail would otherwise be worth the same progress, and a plan that waits
    and then accelerates (never carried out, since the next replan waits again) would win as
    often as one that moves now (``tail_cost``).

    ``compiled`` (``compiled_search.CompiledSearch``): run the checks of the seeds and the
    loop as one kernel call, with the same result (``accept`` is then not called).
    """
    return _Search(root, spec, actions, v_cap, a_max, accept, penalty, root_payload, max_expansions,
                   max_checks, tail_room, v_cap_many, stop_line, compiled).run(seeds)


#: Cost [m per s] of the time a plan would still need, past its horizon, to reach the next stop
#: line (``search``'s ``stop_line``): it orders the plans that the line's cap makes equal in
#: progress, and beats the acceleration penalties of a last creep of 0.25-0.5 m (a tenth of a
#: second sooner at the line is worth 0.2 m).
ARRIVAL_COST = 2.0
# [m] how far below zero a plan's tail cost can come by rounding, with room to spare (it is
# cap * tail_s less a reach of at most max_progress, plus an arrival cost >= 0: off by ulps)
TAIL_SLACK = 1e-6


def seed_actions(seeds, n_steps: int) -> np.ndarray:
    """Whole-horizon seeds as one (m, n_steps, 2) float64 array: an (m, >= n_steps, 2) array
    cut to the horizon, or action sequences (lists of (a_lon, a_lat)) of which those shorter
    than the horizon are dropped and the rest cut to it."""
    if isinstance(seeds, np.ndarray):
        if seeds.ndim != 3 or seeds.shape[1] < n_steps:
            return np.empty((0, n_steps, 2))
        return np.ascontiguousarray(seeds[:, :n_steps], dtype=np.float64)
    seqs = [q[:n_steps] for q in seeds or () if len(q) >= n_steps]
    return np.array(seqs, dtype=np.float64).reshape(len(seqs), n_steps, 2)


class _Search:
    """One run of :func:`search`: its fixed inputs, its counters (``expanded``, ``generated``)
    and its incumbent (the best complete plan so far, whose cost ``bound`` prunes the rest)."""

    def __init__(self, root, spec, actions, v_cap, a_max, accept, penalty, root_payload, max_expansions,
                 max_checks, tail_room, v_cap_many, stop_line=None, compiled=None):
        self.t0 = time.perf_counter()
        self.root, self.spec, self.actions, self.a_max = root, spec, actions, a_max
        self.v_cap, self.v_cap_many, self.accept = v_cap, v_cap_many, accept
        self.penalty, self.tail_room = penalty, tail_room
        self.stop_line = stop_line
        self.compiled = compiled
        self.max_expansions, self.max_checks = max_expansions, max_checks
        self.dt = spec.step_s
        self.n_steps = spec.horizon_steps
        self.cap_root = v_cap(root.s)
        self.tail = spec.tail_s
        self.step = SK.SearchStep(actions, self.dt, spec.v_lat_max, self.cap_root, a_max, spec.resolution_s,
                                  spec.resolution_l, spec.resolution_v)
        self.start = Node(k=0, state=root, action=(0.0, 0.0), g=0.0, payload=root_payload)
        self.expanded = self.generated = 0
        # node times accumulate step by step, as the search's children do
        times = [root.t]
        for _ in range(self.n_steps):
            times.append(times[-1] + self.dt)
        self.times = times[1:]
        self.incumbent: Node | None = None
        self.bound = np.inf

    def h(self, k: int, st: EgoState) -> float:
        # the tail is left out: still admissible (its cost is never negative), and a heuristic
        # that weighs the speed over the tail too steers a small budget into fast nodes that
        # the safety checks then reject
        remaining = (self.n_steps - k) * self.dt
        return self.cap_root * remaining - max_progress(st.v_lon, self.cap_root, self.a_max, remaining)

    def tail_cost(self, child: EgoState) -> float:
        reach = max_progress(child.v_lon, self.cap_root, self.a_max, self.tail)
        if self.tail_room is not None:
            reach = min(reach, self.tail_room(child))
        arrival = 0.0
        if self.stop_line is not None:
            line = self.stop_line(child)
            if line < np.inf:
                reach = min(reach, line)
                arrival = ARRIVAL_COST * min(time_to_stop_at(line, child.v_lon, self.cap_root, self.a_max,
                                                             -min(self.spec.a_lon)), self.tail)
        return self.cap_root * self.tail - reach + arrival

    def seed_edges(self, acts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The kinematics and edge costs of every seed of ``acts`` ((m, n, 2) whole-horizon
        actions) at once, tails left out: (indices of the seeds that stay inside the lattice's
        limits, states (m, n, 4), edge costs (m, n))."""
        m, n_steps, dt, root = len(acts), self.n_steps, self.dt, self.root
        if m == 0:
            return np.empty(0, dtype=np.int64), np.empty((0, n_steps, 4)), np.empty((0, n_steps))
        X, s_from = SEEDS.seed_rollouts(root.s, root.l, root.v_lon, root.v_lat, acts, dt)
        if self.v_cap_many is not None:
            cap = self.v_cap_many(s_from.ravel()).reshape(m, n_steps)
        else:
            cap = np.array([self.v_cap(x) for x in s_from.ravel().tolist()]).reshape(m, n_steps)
        ok = ((X[:, :, 2] <= cap + 1e-9) & (np.abs(X[:, :, 3]) <= self.spec.v_lat_max + 1e-9)).all(axis=1)
        cost = np.maximum(cap * dt - (X[:, :, 0] - s_from), 0.0)
        cost += self.penalty(X[:, :, 0].ravel(), X[:, :, 1].ravel(), acts[:, :, 0].ravel(),
                             acts[:, :, 1].ravel()).reshape(m, n_steps)
        return np.flatnonzero(ok), X, cost

    def seed_tail(self, X: np.ndarray, i: int) -> float:
        fs, fl, fv, fvl = X[i, -1].tolist()
        return self.tail_cost(EgoState(s=fs, l=fl, v_lon=fv, v_lat=fvl, t=self.times[-1]))

    def seed_plans(self, acts: np.ndarray) -> tuple[list[float], list[int], np.ndarray, np.ndarray]:
        """What each seed of ``acts`` would cost if it passed every check (no checks run here),
        for every seed that stays inside the lattice's limits: (their costs, their indices into
        ``acts``, the states (m, n, 4) and the edge costs (m, n) of all seeds, the last edge's
        including the tail for those kept). Reference: ``seeds_reference.seed_plans_reference``."""
        idx, X, cost = self.seed_edges(acts)
        cost[idx, -1] += [self.seed_tail(X, i) for i in idx.tolist()]
        return SEEDS.row_totals(cost[idx]).tolist(), idx.tolist(), X, cost

    def seeds_cheapest_first(self, acts: np.ndarray):
        """Yield (cost, index, states (n, 4), edge costs (n,)) of the seeds in the order of
        ``sorted(zip(*seed_plans(acts)[:2]))``, stopping once none left could beat the incumbent.

        A seed's tail is computed only when it may come next: a tail is never negative (up to
        rounding), so a seed costs at least its cost without the tail less ``TAIL_SLACK``, and a
        seed whose lower bound exceeds the cheapest complete cost by more cannot precede it."""
        idx, X, cost = self.seed_edges(acts)
        bounds = sorted(zip(SEEDS.row_totals(cost[idx]).tolist(), idx.tolist()))
        ready: list[tuple[float, int]] = []
        p = 0
        while True:
            while p < len(bounds) and (not ready or bounds[p][0] - TAIL_SLACK <= ready[0][0]):
                if self.incumbent is not None and bounds[p][0] - TAIL_SLACK >= self.incumbent.g:
                    p = len(bounds)   # neither it nor any after it can beat the incumbent
                    break
                i = bounds[p][1]
                p += 1
                cost[i, -1] += self.seed_tail(X, i)
                g = 0.0
                for c in cost[i].tolist():
                    g += c
                heapq.heappush(ready, (g, i))
            if not ready:
                return
            g, i = heapq.heappop(ready)
            yield g, i, X[i], cost[i]

    def seed_rows(self, seeds) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The seeds that stay inside the lattice's limits, in the given order, for the
        compiled search (which adds the tails and orders them itself): states (m, n, 4),
        actions (m, n, 2), edge costs (m, n) without the tail."""
        acts = seed_actions(seeds, self.n_steps)
        idx, X, cost = self.seed_edges(acts)
        return X[idx], np.ascontiguousarray(acts[idx], dtype=np.float64), cost[idx]

    def seed_incumbent(self, seeds) -> None:
        """Check the seeds cheapest first: the first that passes is the incumbent, and every
        seed that could not beat it costs no check. They share prefixes (the edge-out creeps,
        the previous plan), so each (node, action) is checked once."""
        n_steps, times, accept = self.n_steps, self.times, self.accept
        acts = seed_actions(seeds, n_steps)
        seen: dict[tuple[Node, float, float], Node | None] = {}   # nodes hash by identity
        for cost, i, states, costs in self.seeds_cheapest_first(acts):
            if (self.incumbent is not None and cost >= self.incumbent.g) or self.generated >= self.max_checks:
                break
            states, costs = states.tolist(), costs.tolist()
            node = self.start
            for k, (a_lon, a_lat) in enumerate(acts[i].tolist()):
                key = (node, a_lon, a_lat)
                if key not in seen:
                    if self.generated >= self.max_checks:
                        node = None
                        break
                    self.generated += 1
                    cs, cl, cv, cvl = states[k]
                    child = EgoState(s=cs, l=cl, v_lon=cv, v_lat=cvl, t=times[k])
                    a = (a_lon, a_lat)
                    ok, payload = accept(node, child, a)
                    seen[key] = Node(k=node.k + 1, state=child, action=a, g=node.g + costs[k], parent=node,
                                     payload=payload) if ok else None
                node = seen[key]
                if node is None:
                    break
            if node is not None:
                self.incumbent = node
        self.bound = self.incumbent.g if self.incumbent is not None else np.inf

    def run(self, seeds) -> SearchResult:
        if self.compiled is not None:
            return self.run_compiled(seeds)
        self.seed_incumbent(seeds)
        n_steps, spec, dt = self.n_steps, self.spec, self.dt
        heap = [(self.h(0, self.root), 0, self.start)]
        self.counter = 1
        closed: set[tuple] = set()
        best_partial = self.start
        while heap:
            entry = heapq.heappop(heap)
            f, node = entry[0], entry[2]
            if f >= self.bound - 1e-9:
                break  # nothing left can beat the incumbent
            if node is None:
                # a child pushed as plain values: it becomes a Node only now that it is popped
                _, _, _, parent, s1, l1, v1, vl1, a, g, key = entry
                if key in closed:
                    continue
                node = Node(k=parent.k + 1, state=EgoState(s=s1, l=l1, v_lon=v1, v_lat=vl1, t=parent.state.t + dt),
                            action=a, g=g, parent=parent, checked=False, key=key)
            if node.k == n_steps:
                return self.result(node, True)
            key = node.key or node_key(node.k, node.state.s, node.state.l, node.state.v_lon, node.state.v_lat, spec)
            if key in closed:
                continue
            if not node.checked:
                # lazy checking: a child is checked only when it is the best open node, so the
                # many children A* never pops cost no safety check (the check budget counts these)
                if self.generated >= self.max_checks:
                    break
                self.generated += 1
                ok, payload = self.accept(node.parent, node.state, node.action)
                if not ok:
                    continue
                node.payload, node.checked = payload, True
            closed.add(key)
            if (node.k, -node.g) > (best_partial.k, -best_partial.g):
                best_partial = node
            if self.expanded >= self.max_expansions or self.generated >= self.max_checks:
                break
            self.expanded += 1
            self.expand(node, heap, closed)
        if self.incumbent is not None:
            return self.result(self.incumbent, True)
        return self.result(best_partial if best_partial.k > 0 else None, False)

    def expand(self, node: Node, heap: list, closed: set) -> None:
        """Push ``node``'s children worth pushing; a child that completes a plan is checked at
        once and, if it passes, becomes the incumbent."""
        n_steps, dt = self.n_steps, self.dt
        st = node.state
        cap = self.v_cap(st.s)
        k1 = node.k + 1
        # the children's kinematics, keys and costs for the whole action set in one kernel
        # call; only those worth pushing become Python values
        live, C, base, h_all, keys = SK.expand_children(st.s, st.l, st.v_lon, st.v_lat, cap, (n_steps - k1) * dt,
                                                        self.step)
        A = self.actions[live]
        g_all = node.g + base + self.penalty(C[:, SK.S], C[:, SK.L], A[:, SK.A_LON], A[:, SK.A_LAT])
        for (ks, kl, kv, kvl), (s1, l1, v1, vl1), (a_lon, a_lat), g, hh in zip(
                keys.tolist(), C.tolist(), A.tolist(), g_all.tolist(), h_all.tolist()):
            ckey = (k1, ks, kl, kv, kvl)
            if ckey in closed:
                continue
            a = (a_lon, a_lat)
            if k1 == n_steps:
                # a complete plan is checked at once: if it passes it is the new incumbent
                # (branch and bound), kept even if the budget runs out before it would be popped
                child = EgoState(s=s1, l=l1, v_lon=v1, v_lat=vl1, t=st.t + dt)
                g += self.tail_cost(child)
                if g + hh >= self.bound or self.generated >= self.max_checks:
                    continue
                self.generated += 1
                ok, payload = self.accept(node, child, a)
                if ok:
                    self.incumbent = Node(k=k1, state=child, action=a, g=g, parent=node, payload=payload, key=ckey)
                    self.bound = g
                continue
            if g + hh >= self.bound:
                continue
            # most pushed children are never popped: plain values until they are
            heapq.heappush(heap, (g + hh, self.counter, None, node, s1, l1, v1, vl1, a, g, ckey))
            self.counter += 1

    def run_compiled(self, seeds) -> SearchResult:
        rows, complete = self.compiled.run(self, *self.seed_rows(seeds))
        node = None
        for k, (state, action, g) in enumerate(rows):
            node = self.start if k == 0 else Node(k=k, state=state, action=action, g=g, parent=node)
        return self.result(node if len(rows) > 1 or complete else None, complete)

    def result(self, last: Node | None, complete: bool) -> SearchResult:
        nodes = tuple(last.path()) if last is not None else ()
        return SearchResult(nodes, complete, self.expanded, self.generated, (time.perf_counter() - self.t0) * 1e3)
