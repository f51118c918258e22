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
from occsim.planning.lattice import LatticeSpec, expand, expand_one, node_key


@dataclass(eq=False)
class Node:
    """A search node. ``payload`` is planner-specific (e.g. the node's own hidden set)."""

    k: int
    state: EgoState
    action: tuple[float, float]
    g: float
    parent: "Node | None" = None
    payload: object = None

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
        expanded: nodes expanded.  generated: children checked.  elapsed_ms: search time [ms].
    """

    nodes: tuple[Node, ...]
    complete: bool
    expanded: int
    generated: int
    elapsed_ms: float

    def info(self) -> dict:
        """The numbers a planner reports for the trace."""
        return {"nodes_expanded": self.expanded, "nodes_generated": self.generated,
                "search_ms": self.elapsed_ms, "plan_complete": self.complete}


def max_progress(v0: float, v_cap: float, a_max: float, t: float) -> float:
    """Largest distance in ``t`` seconds from speed v0 accelerating at a_max up to v_cap."""
    if v0 >= v_cap:
        return v_cap * t
    t_acc = min((v_cap - v0) / a_max, t)
    return v0 * t_acc + 0.5 * a_max * t_acc ** 2 + v_cap * (t - t_acc)


def search(root: EgoState, spec: LatticeSpec, actions: np.ndarray, v_cap: Callable[[float], float],
           a_max: float, accept: Callable[[Node, EgoState, tuple[float, float]], tuple[bool, object]],
           penalty: Callable[[EgoState, tuple[float, float]], float], root_payload: object = None,
           max_expansions: int = 4000, max_children: int = 100000,
           seeds: list[list[tuple[float, float]]] | None = None,
           tail_room: Callable[[EgoState], float] | None = None) -> SearchResult:
    """Find the plan of ``spec.horizon_steps`` edges with the least cost.

    ``accept(parent, child_state, action)`` decides whether a child is admissible (collision
    and safety checks) and returns its payload. ``seeds`` are whole action sequences tried
    first (e.g. constant decelerations, the previous plan): the cheapest that passes every
    check becomes the incumbent, which bounds the search (nodes that cannot beat it are not
    expanded) and is returned if the budget runs out first. Without a complete plan the
    deepest accepted node with the least cost is returned with ``complete=False``.

    The budget counts expansions and checked children, never wall time, so that a run is
    reproducible: the same seed gives the same plan on any machine.

    ``tail_room(final_state)`` caps the progress a complete plan is credited with past the
    horizon (e.g. the room behind an observed leader); never below what a node is charged, so
    the heuristic stays admissible.
    """
    t0 = time.perf_counter()
    dt = spec.step_s
    n_steps = spec.horizon_steps
    cap_root = v_cap(root.s)

    tail = spec.tail_s

    def h(k: int, st: EgoState) -> float:
        # the tail is left out: still admissible (its cost is never negative), and a heuristic
        # that weighs the speed over the tail too steers a small budget into fast nodes that
        # the safety checks then reject
        remaining = (n_steps - k) * dt
        return cap_root * remaining - max_progress(st.v_lon, cap_root, a_max, remaining)

    def edge_cost(k: int, cap: float, st: EgoState, child: EgoState, a) -> float:
        g = max(cap * dt - (child.s - st.s), 0.0) + penalty(child, a)
        if k == n_steps:
            reach = max_progress(child.v_lon, cap_root, a_max, tail)
            if tail_room is not None:
                reach = min(reach, tail_room(child))
            g += cap_root * tail - reach
        return g

    start = Node(k=0, state=root, action=(0.0, 0.0), g=0.0, payload=root_payload)
    expanded = generated = 0

    def child_of(node: Node, act) -> Node | None:
        st = node.state
        cap = v_cap(st.s)
        row = expand_one(st, float(act[0]), float(act[1]), dt, cap)
        if not row[4] or abs(row[3]) > spec.v_lat_max + 1e-9:
            return None
        child = EgoState(s=row[0], l=row[1], v_lon=row[2], v_lat=row[3], t=st.t + dt)
        a = (float(act[0]), float(act[1]))
        ok, payload = accept(node, child, a)
        if not ok:
            return None
        g = node.g + edge_cost(node.k + 1, cap, st, child, a)
        return Node(k=node.k + 1, state=child, action=a, g=g, parent=node, payload=payload)

    incumbent: Node | None = None
    # seeds share prefixes (the edge-out creeps, the previous plan): each (node, action) is
    # checked once; the budget still counts every seed step, so plans do not depend on it
    seen: dict[tuple[Node, float, float], Node | None] = {}   # nodes hash by identity
    for seq in seeds or ():
        node = start
        for act in seq[:n_steps]:
            generated += 1
            key = (node, float(act[0]), float(act[1]))
            if key not in seen:
                seen[key] = child_of(node, act)
            node = seen[key]
            if node is None:
                break
        if node is not None and node.k == n_steps and (incumbent is None or node.g < incumbent.g):
            incumbent = node
    bound = incumbent.g if incumbent is not None else np.inf
    heap = [(h(0, root), 0, start)]
    counter = 1
    closed: set[tuple] = set()
    best_partial = start
    while heap:
        f, _, node = heapq.heappop(heap)
        if f >= bound - 1e-9:
            break  # nothing left can beat the incumbent
        if node.k == n_steps:
            return SearchResult(tuple(node.path()), True, expanded, generated, (time.perf_counter() - t0) * 1e3)
        key = node_key(node.k, node.state.s, node.state.l, node.state.v_lon, node.state.v_lat, spec)
        if key in closed:
            continue
        closed.add(key)
        if (node.k, -node.g) > (best_partial.k, -best_partial.g):
            best_partial = node
        if expanded >= max_expansions or generated >= max_children:
            break
        expanded += 1
        st = node.state
        cap = v_cap(st.s)
        children = expand(st, actions, dt, cap)
        for row, act in zip(children, actions):
            if not row[4] or abs(row[3]) > spec.v_lat_max + 1e-9:
                continue
            child = EgoState(s=float(row[0]), l=float(row[1]), v_lon=float(row[2]), v_lat=float(row[3]),
                             t=st.t + dt)
            ckey = node_key(node.k + 1, child.s, child.l, child.v_lon, child.v_lat, spec)
            if ckey in closed:
                continue
            generated += 1
            a = (float(act[0]), float(act[1]))
            ok, payload = accept(node, child, a)
            if not ok:
                continue
            g = node.g + edge_cost(node.k + 1, cap, st, child, a)
            nxt = Node(k=node.k + 1, state=child, action=a, g=g, parent=node, payload=payload)
            if nxt.k == n_steps and g < bound:
                # a complete plan that passed every check: the new incumbent (branch and bound),
                # kept even if the budget runs out before it is popped
                incumbent, bound = nxt, g
            fn = g + h(node.k + 1, child)
            if fn < bound:
                heapq.heappush(heap, (fn, counter, nxt))
                counter += 1
    elapsed = (time.perf_counter() - t0) * 1e3
    if incumbent is not None:
        return SearchResult(tuple(incumbent.path()), True, expanded, generated, elapsed)
    nodes = tuple(best_partial.path()) if best_partial.k > 0 else ()
    return SearchResult(nodes, False, expanded, generated, elapsed)
