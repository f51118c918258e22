"""Traffic signals along the ego's route: which signal link each of its junction connections
obeys, and where that link's stop line is on the route."""

from __future__ import annotations

from dataclasses import dataclass

from occsim.road.lanes import RoadNetwork
from occsim.road.route import Route


@dataclass(frozen=True)
class RouteSignal:
    """One signalised connection the ego's route takes.

    Attributes:
        tls_id: the traffic light's id.
        link_index: the connection's index in that light's state string.
        lane_id: the route lane that ends at the stop line.
        s_line: route arc length of the stop line (the end of ``lane_id``) [m].
    """

    tls_id: str
    link_index: int
    lane_id: str
    s_line: float


def route_signals(net: RoadNetwork, route: Route) -> tuple[RouteSignal, ...]:
    """The signalised connections along ``route`` in driving order."""
    out = []
    for k, (a, b) in enumerate(zip(route.lane_ids, route.lane_ids[1:])):
        link = net.signal_links.get((a, b))
        if link is not None:
            s_line = float(route.lane_start_s[k]) + net.lane(a).length
            out.append(RouteSignal(tls_id=link[0], link_index=link[1], lane_id=a, s_line=s_line))
    return tuple(out)
