"""Random lane graphs and occlusion histories: the worlds the hidden set's soundness is tried on.

Everything here is seeded from a ``numpy.random.Generator`` and built of straight lanes, so a
world is reproducible and needs neither SUMO nor the perception layer:

* ``random_graph``: layers of lanes, long roads alternating with short junction lanes,
  merges and splits, some lanes with neighbours outside the graph;
* ``ring_graph``: a loop of three lanes fed by a source and left through a sink (cycles);
* ``spec_graph``: a graph written down by hand; ``gap_world``: one lane seen everywhere but a
  parked truck's shadow;
* ``random_history``: per tick, the visible intervals of every lane (three kinds, ``KINDS``).
"""

from __future__ import annotations

import numpy as np

from occsim.hidden.hidden_set import VisibleIntervals
from occsim.road.lane_graph import LaneGraph
from occsim.road.lanes import Lane, RoadNetwork
from occsim.road.polyline import Polyline

#: The kinds of occlusion history ``random_history`` draws.
KINDS = ("chaos", "drift", "mask")


def straight_lane(lid: str, x0: float, y: float, length: float, limit: float, succ, pred,
                  internal: bool) -> Lane:
    """A 3.2 m wide straight lane from ``(x0, y)`` along +x, ``length`` [m] long, with the
    speed limit ``limit`` [m/s] and the given successor and predecessor lane ids."""
    centre = Polyline.from_points(np.array([[x0, y], [x0 + length, y]]))
    return Lane(id=lid, edge_id=lid, index=0, centre=centre, width=3.2, speed_limit=limit,
                successors=tuple(succ), predecessors=tuple(pred), is_internal=internal)


def _network(lanes: dict[str, Lane]) -> RoadNetwork:
    return RoadNetwork(lanes=lanes, junction_shapes={}, edge_lanes={lid: (lid,) for lid in lanes})


def random_graph(rng: np.random.Generator) -> LaneGraph:
    """Three to five layers of one to three lanes, long roads (15-70 m) alternating with short
    junction lanes (1.5-8 m), each lane feeding a random non-empty subset of the next layer,
    speed limits of 8, 12 or 15 m/s; one lane of the first and of the last layer is usually
    left out of the graph, so that some lanes have neighbours outside it."""
    n_layers = int(rng.integers(3, 6))
    layers = [[f"L{i}_{k}" for k in range(int(rng.integers(1, 4)))] for i in range(n_layers)]
    succ: dict[str, list[str]] = {lid: [] for layer in layers for lid in layer}
    pred: dict[str, list[str]] = {lid: [] for lid in succ}
    for here, nxt in zip(layers, layers[1:]):
        for lid in here:
            for target in rng.choice(nxt, size=int(rng.integers(1, len(nxt) + 1)), replace=False):
                succ[lid].append(str(target))
                pred[str(target)].append(lid)
        for target in nxt:
            if not pred[target]:
                feeder = str(rng.choice(here))
                succ[feeder].append(target)
                pred[target].append(feeder)
    lanes, x = {}, 0.0
    for i, layer in enumerate(layers):
        internal = i % 2 == 1
        for k, lid in enumerate(layer):
            length = float(rng.uniform(1.5, 8.0) if internal else rng.uniform(15.0, 70.0))
            limit = float(rng.choice([8.0, 12.0, 15.0]))
            lanes[lid] = straight_lane(lid, x, 5.0 * k, length, limit, succ[lid], pred[lid], internal)
        x += 80.0
    keep = list(lanes)
    for layer in (layers[0], layers[-1]):
        if len(layer) > 1 and rng.random() < 0.7:
            keep.remove(str(rng.choice(layer)))
    return LaneGraph.from_lanes(_network(lanes), keep)


def spec_graph(spec: dict, keep=None, limit: float = 12.0) -> LaneGraph:
    """A graph of straight lanes from ``{id: (length [m], successors, predecessors)}``; lanes
    whose id starts with ":" are junction-internal. ``keep``: the lanes of interest (all);
    ``limit``: every lane's speed limit [m/s]."""
    lanes = {lid: straight_lane(lid, 50.0 * k, 0.0, length, limit, succ, pred, lid.startswith(":"))
             for k, (lid, (length, succ, pred)) in enumerate(spec.items())}
    return LaneGraph.from_lanes(_network(lanes), list(keep or lanes))


def ring_graph() -> LaneGraph:
    """A loop of three lanes (a roundabout-like cycle) fed by a source lane and left through
    a sink lane: the relaxation over chains and the overflow search must cope with cycles."""
    return spec_graph({"in": (40.0, ["r0"], []), "r0": (20.0, [":r1"], ["in", "r2"]),
                       ":r1": (5.0, ["r2", "out"], ["r0"]), "r2": (30.0, ["r0"], [":r1"]),
                       "out": (40.0, [], [":r1"])})


def gap_world(gap: float = 25.0, n_ticks: int = 60,
              limit: float = 15.0) -> tuple[LaneGraph, list[VisibleIntervals]]:
    """One 300 m lane with the speed limit ``limit`` [m/s], seen everywhere but a ``gap`` [m]
    after 100 m (a parked truck's shadow) at every one of ``n_ticks`` ticks: (graph, history)."""
    lane = straight_lane("A", 0.0, 0.0, 300.0, limit, [], [], False)
    graph = LaneGraph.from_lanes(_network({"A": lane}), ["A"])
    vis = VisibleIntervals.from_mapping(graph, {"A": np.array([[0.0, 100.0], [100.0 + gap, 300.0]])})
    return graph, [vis] * n_ticks


def random_history(rng: np.random.Generator, graph: LaneGraph, n_ticks: int, kind: str) -> list[VisibleIntervals]:
    """Per tick, visible intervals on every lane of ``graph``. ``chaos``: fresh random
    intervals each tick; ``drift``: intervals (some single points) that wander, grow, shrink
    and respawn, with blind ticks; ``mask``: runs of visible samples every 0.5 m from a moving
    random field."""
    if kind not in KINDS:
        raise ValueError(f"unknown history kind {kind!r}; expected one of {', '.join(KINDS)}")
    if kind == "chaos":
        return [_chaos(rng, graph) for _ in range(n_ticks)]
    if kind == "drift":
        return _drift(rng, graph, n_ticks)
    return _mask(rng, graph, n_ticks)


def _chaos(rng, graph: LaneGraph) -> VisibleIntervals:
    n_lanes = len(graph)
    n = rng.poisson(1.5, n_lanes)
    lanes = np.repeat(np.arange(n_lanes), n)
    centre = rng.uniform(-5, graph.length[lanes] + 5)
    half = rng.choice([0.0, 0.5, 3.0, 12.0], len(lanes)) * rng.random(len(lanes))
    return VisibleIntervals.from_mapping(graph, {
        graph.lane_ids[j]: np.column_stack([centre[lanes == j] - half[lanes == j], centre[lanes == j] + half[lanes == j]])
        for j in range(n_lanes)})


def _drift(rng, graph: LaneGraph, n_ticks: int) -> list[VisibleIntervals]:
    n_lanes, m = len(graph), 3
    centre = rng.uniform(0, 1, (n_lanes, m)) * graph.length[:, None]
    half = rng.choice([0.0, 1.0, 4.0, 10.0], (n_lanes, m)) * rng.uniform(0.5, 1.5, (n_lanes, m))
    bias = rng.normal(0, 2.0, (n_lanes, m))
    out = []
    for _ in range(n_ticks):
        centre += bias * 0.2 + rng.normal(0, 0.7, centre.shape)
        half = np.clip(half + rng.normal(0, 0.3, half.shape), 0, 15) * (half > 0)
        respawn = rng.random(centre.shape) < 0.02
        centre[respawn] = (rng.random(centre.shape) * graph.length[:, None])[respawn]
        if rng.random() < 0.15:
            out.append(VisibleIntervals.nothing(graph))
            continue
        out.append(VisibleIntervals.from_mapping(graph, {
            graph.lane_ids[j]: np.column_stack([centre[j] - half[j], centre[j] + half[j]]) for j in range(n_lanes)}))
    return out


def _mask(rng, graph: LaneGraph, n_ticks: int) -> list[VisibleIntervals]:
    n_lanes = len(graph)
    s_of = [np.arange(0.0, graph.length[j] + 1e-9, 0.5) for j in range(n_lanes)]
    lane = np.concatenate([np.full(len(s), j) for j, s in enumerate(s_of)])
    s = np.concatenate(s_of)
    out = []
    for k in range(n_ticks):
        if k == 0:
            phase = rng.uniform(0, 2 * np.pi, (n_lanes, 3))
            freq = rng.uniform(0.02, 0.3, (n_lanes, 3))
            speed = rng.normal(0, 0.4, (n_lanes, 3))
        phase += speed
        field = np.sum(np.sin(freq[lane] * s[:, None] + phase[lane]), axis=1)
        out.append(VisibleIntervals.from_mask(lane, s, field > 0.8, n_lanes))
    return out
