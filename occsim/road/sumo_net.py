"""Loading a :class:`RoadNetwork` from a SUMO ``.net.xml`` with sumolib (no libsumo)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from occsim.road.lanes import Lane, RoadNetwork
from occsim.road.polyline import Polyline


def load_network(net_file: str | Path) -> RoadNetwork:
    """Read lanes (3-D shapes, widths, limits, connections) and junction outlines."""
    import sumolib  # lazy: importing occsim.road must stay cheap

    net = sumolib.net.readNet(str(net_file), withInternal=True, withPedestrianConnections=False)
    lanes: dict[str, Lane] = {}
    succ: dict[str, list[str]] = {}
    pred: dict[str, list[str]] = {}
    edge_lanes: dict[str, tuple[str, ...]] = {}
    for edge in net.getEdges(withInternal=True):
        ids = []
        for ln in edge.getLanes():
            lid = ln.getID()
            ids.append(lid)
            succ.setdefault(lid, [])
            pred.setdefault(lid, [])
            for conn in ln.getOutgoing():
                via = conn.getViaLaneID()
                target = via if via else conn.getToLane().getID()
                succ[lid].append(target)
            # internal lanes: sumolib exposes their onward connections the same way
        edge_lanes[edge.getID()] = tuple(ids)
    # internal lanes: successor from the connection table of internal edges
    for edge in net.getEdges(withInternal=True):
        if edge.getFunction() != "internal":
            continue
        for ln in edge.getLanes():
            for conn in ln.getOutgoing():
                via = conn.getViaLaneID()
                target = via if via else conn.getToLane().getID()
                if target not in succ[ln.getID()]:
                    succ[ln.getID()].append(target)
    for lid, targets in succ.items():
        for t in targets:
            pred.setdefault(t, []).append(lid)
    for edge in net.getEdges(withInternal=True):
        is_internal = edge.getFunction() == "internal"
        edge_ids = edge_lanes[edge.getID()]
        for ln in edge.getLanes():
            lid = ln.getID()
            shape = np.asarray(ln.getShape3D(), dtype=float)
            idx = ln.getIndex()
            left = edge_ids[idx + 1] if idx + 1 < len(edge_ids) else None
            neigh = ln.getNeigh()
            opp = (neigh if isinstance(neigh, str) else neigh.getID()) if neigh else None
            lanes[lid] = Lane(
                id=lid, edge_id=edge.getID(), index=idx,
                centre=Polyline.from_points(shape), width=float(ln.getWidth()),
                speed_limit=float(ln.getSpeed()),
                successors=tuple(dict.fromkeys(succ.get(lid, []))),
                predecessors=tuple(dict.fromkeys(pred.get(lid, []))),
                is_internal=is_internal, left_neighbour=left, opposite=opp,
            )
    junctions = {}
    for node in net.getNodes():
        if node.getType() in ("dead_end", "internal"):
            continue
        shape = node.getShape()
        if shape and len(shape) >= 3:
            junctions[node.getID()] = np.asarray(shape, dtype=float)[:, :2]
    return RoadNetwork(lanes=lanes, junction_shapes=junctions, edge_lanes=edge_lanes)
