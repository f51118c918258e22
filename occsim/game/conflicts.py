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


def foe_lanes(net: RoadNetwork, own: dict[str, int] | set[str]) -> list[str]:
    """Every lane that is not own and is fed by some lane that is not own (or by none)."""
    own_ids = set(own)
    out = []
    for lid, lane in net.lanes.items():
        if lid in own_ids:
            continue
        if lane.predecessors and all(p in own_ids for p in lane.predecessors):
            continue  # only the ego's followers and leaders can be on it
        out.append(lid)
    return out


def foe_bulge(lane: Lane, design_length: float = DESIGN_LENGTH_M) -> float:
    """How far [m] the corners of a vehicle body (``design_length`` long, no wider than the
    lane) reach beyond the lane edge on the lane's tightest curve: a rectangle of half length
    a centred on an arc of radius R reaches sqrt((R + w)^2 + a^2) - (R + w) <= a^2 / (2 R) past
    the arc at offset w, so a^2 * curvature / 2 (0 on a straight lane)."""
    a = 0.5 * design_length
    return 0.5 * a * a * lane.centre.max_curvature()


def foe_area(lane: Lane, design_length: float = DESIGN_LENGTH_M):
    """The area a vehicle on the lane can cover: its centreline buffered by half its width plus
    the bulge (flat caps, round joins), as a shapely polygon."""
    from shapely.geometry import LineString

    return LineString(np.asarray(lane.centre.xy)).buffer(lane.width / 2 + foe_bulge(lane, design_length),
                                                         cap_style="flat", join_style="round")
