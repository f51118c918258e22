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
    signal_links: dict[tuple[str, str], tuple[str, int]] = {}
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
                if conn.getTLSID():
                    signal_links[(lid, target)] = (conn.getTLSID(), int(conn.getTLLinkIndex()))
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
                centre=_centre(net, shape, pred.get(lid, []), succ.get(lid, [])),
                width=float(ln.getWidth()),
                speed_limit=float(ln.getSpeed()),
                successors=tuple(dict.fromkeys(succ.get(lid, []))),
                predecessors=tuple(dict.fromkeys(pred.get(lid, []))),
                is_internal=is_internal, left_neighbour=left, opposite=opp,
                allows_cars=bool(ln.allows("passenger")),
            )
    junctions = {}
    for node in net.getNodes():
        if node.getType() in ("dead_end", "internal"):
            continue
        shape = node.getShape()
        if shape and len(shape) >= 3:
            junctions[node.getID()] = np.asarray(shape, dtype=float)[:, :2]
    return RoadNetwork(lanes=lanes, junction_shapes=junctions, edge_lanes=edge_lanes, signal_links=signal_links)


#: Length of the stand-in for a lane whose shape points are all equal [m].
DEGENERATE_PIECE_M = 0.01


def _centre(net, shape: np.ndarray, preds: list[str], succs: list[str]) -> Polyline:
    """The lane's centreline; a shape SUMO accepts with all its points equal (a zero-length
    internal lane: real networks have them) becomes a straight piece 1 cm long from that point,
    along the end of a lane leading into it or else the start of one leaving it (along +x with
    neither). Not the lane's declared length (often 0.1 m): SUMO draws the lanes before and
    after it as meeting at that point, and a longer piece would put everything downstream of it
    that much further along a lane path than it is on the road (a follower on the lane before
    would be modelled that much further from an ego on the lane after)."""
    try:
        return Polyline.from_points(shape)
    except ValueError:
        if len(shape) == 0:
            raise
    heading = None
    for lid, end in [(q, True) for q in preds] + [(q, False) for q in succs]:
        try:
            other = Polyline.from_points(np.asarray(net.getLane(lid).getShape3D(), dtype=float))
        except (KeyError, ValueError):
            continue
        heading = float(other.heading(other.length if end else 0.0))
        break
    heading = 0.0 if heading is None else heading
    p = shape[0]
    step = DEGENERATE_PIECE_M
    q = p.copy()
    q[0] += step * np.cos(heading)
    q[1] += step * np.sin(heading)
    return Polyline.from_points(np.stack([p, q]))
