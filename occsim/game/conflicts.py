"""Conflict areas (docs/DESIGN.md §1.5): which lanes are the ego's own, which are its foes, and
the area a vehicle driving on a foe lane can cover.

Own lanes are the lanes of the route's cross-section that run in the ego's direction: the
route's lanes (junction-internal ones included) in slot 0, their same-direction neighbours to
the left in slots 1, 2, ... A foe lane is every other lane on which a vehicle could drive into
the ego's footprint. Lanes fed only by own lanes are not foes: a vehicle on one of them was
behind the ego in its own lane (a follower, held by the follower rule) or ahead of it (a
leader driving away), as a lane leaving the ego's incoming lane at a junction is.
"""

from __future__ import annotations

import numpy as np

from occsim.road.lanes import Lane, RoadNetwork

#: Length of the vehicle whose outward bulge on a curved foe lane is covered [m] (the design
#: vehicle of the occupancy tables; a longer vehicle counts as l_min-long pieces moving
#: together, each aligned with the lane where it is).
DESIGN_LENGTH_M = 5.0


def own_lane_slots(net: RoadNetwork, cross) -> dict[str, int]:
    """Own-direction lane id -> its slot, from a ``safe_set.CrossSection`` (first slot seen)."""
    slots: dict[str, int] = {}
    for i in range(len(cross.n_band)):
        for b in range(cross.n_band[i]):
            if cross.own[i, b]:
                slots.setdefault(str(cross.lane_ids[i, b]), b)
    return slots


def merges_into_route(lane: Lane, route_lanes: set[str]) -> bool:
    """A lane beside the route that leads into a route lane (the right lane where an
    acceleration lane on the route ends, any lane drop): its traffic drives into the ego's lane
    from the side, where the follower rule does not bind it."""
    return lane.id not in route_lanes and any(s in route_lanes for s in lane.successors)


def foe_lanes(net: RoadNetwork, own: dict[str, int] | set[str]) -> list[str]:
    """Every lane that is not own and is fed by some lane that is not own (or by none), and
    every own lane that merges into a route lane (slot 0 of ``own``, when it is a dict)."""
    own_ids = set(own)
    route_lanes = {lid for lid, q in own.items() if q == 0} if isinstance(own, dict) else set()
    out = []
    for lid, lane in net.lanes.items():
        if lid in own_ids:
            if merges_into_route(lane, route_lanes):
                out.append(lid)
            continue
        if lane.predecessors and all(p in own_ids for p in lane.predecessors):
            continue  # only the ego's followers and leaders can be on it
        out.append(lid)
    return out


def vertex_bulges(lane: Lane, design_length: float = DESIGN_LENGTH_M) -> np.ndarray:
    """(N,) how far [m] the corners of a vehicle body (``design_length`` long, no wider than the
    lane) reach beyond the lane edge because of the turn at each centreline vertex: a rectangle
    of half length a centred on an arc of radius R reaches sqrt((R + w)^2 + a^2) - (R + w) <=
    a^2 / (2 R) past the arc at offset w, so a^2 * curvature / 2, with the vertex's curvature
    (turning angle over the mean length of its two segments; 0 at the two ends)."""
    xy = np.asarray(lane.centre.xy)
    out = np.zeros(len(xy))
    if len(xy) < 3:
        return out
    d = np.diff(xy, axis=0)
    ln = np.hypot(d[:, 0], d[:, 1])
    hd = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs(np.angle(np.exp(1j * np.diff(hd))))
    a = 0.5 * design_length
    out[1:-1] = 0.5 * a * a * turn / (0.5 * (ln[:-1] + ln[1:]))
    return out


def foe_area(lane: Lane, design_length: float = DESIGN_LENGTH_M, spacing: float = 0.5):
    """The area a vehicle on the lane can cover (a shapely polygon): the centreline buffered by
    half the lane width, widened near each turning vertex by its bulge (``vertex_bulges``)
    wherever a body centred within half the design length of the vertex (along the lane) could
    be turning there; flat at the lane's two ends, round at its joints."""
    import shapely
    from shapely.ops import unary_union

    line = lane.centre
    bulge = vertex_bulges(lane, design_length)
    if not bulge.any():
        return shapely.LineString(np.asarray(line.xy)).buffer(lane.width / 2, cap_style="flat", join_style="round")
    s_v = np.asarray(line.s)
    s = np.unique(np.concatenate([s_v, np.arange(0.0, line.length, spacing), [line.length]]))
    xy = line.position(s)
    reach = 0.5 * design_length
    # a piece [s_i, s_i+1] is within `reach` of vertex k when the gap between them is
    radius = np.empty(len(s) - 1)
    pieces = []
    for i in range(len(s) - 1):
        near = (s_v >= s[i] - reach) & (s_v <= s[i + 1] + reach)
        radius[i] = lane.width / 2 + float(bulge[near].max(initial=0.0))
        pieces.append(shapely.LineString(xy[i:i + 2]).buffer(radius[i], cap_style="flat"))
    # the outer wedge at every turning vertex (a round join, not a whole disc, so that nothing
    # reaches past the lane's flat ends)
    for i in np.nonzero(np.isin(s, s_v[1:-1]))[0]:
        if 0 < i < len(s) - 1:
            r = max(radius[i - 1], radius[i])
            pieces.append(shapely.LineString(xy[i - 1:i + 2]).buffer(r, cap_style="flat", join_style="round"))
    return unary_union(pieces)
