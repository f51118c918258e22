"""Checks of a scenario against its SUMO network: edges, lanes and positions exist."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from occsim.errors import OccsimInputError
from occsim.road.lanes import RoadNetwork
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.model import Scenario


@lru_cache(maxsize=8)
def cached_network(net_file: Path) -> RoadNetwork:
    try:
        return load_network(net_file)
    except Exception as exc:  # sumolib raises a variety of parse errors
        raise OccsimInputError(f"cannot read network {net_file}: {str(exc).splitlines()[0]}") from None


def _check_route(net: RoadNetwork, route: tuple[str, ...], where: str) -> None:
    try:
        build_route(net, route)
    except ValueError as exc:
        raise OccsimInputError(f"{where}: {exc}") from None


def _check_lane_pos(net: RoadNetwork, lane: str, pos: float, where: str) -> None:
    if lane not in net.lanes:
        raise OccsimInputError(f"{where}.lane {lane!r} is not in the network")
    length = net.lane(lane).length
    if pos > length:
        raise OccsimInputError(f"{where}.pos_m = {pos} is beyond the end of lane {lane!r} ({length:.2f} m)")


def check_against_network(sc: Scenario) -> None:
    net = cached_network(sc.net_file)
    _check_route(net, sc.ego.route, "ego.route")
    route = build_route(net, sc.ego.route)
    if sc.ego.goal_s > route.length:
        raise OccsimInputError(f"ego.goal_s = {sc.ego.goal_s} is beyond the route's end ({route.length:.2f} m)")
    for i, p in enumerate(sc.parked):
        _check_lane_pos(net, p.lane, p.pos_m, f"parked.{i}")
    for i, v in enumerate(sc.vehicles):
        _check_route(net, v.route, f"vehicle.{i}.route")
        first = net.edge_lanes[v.route[0]][0]
        _check_lane_pos(net, first, v.pos_m, f"vehicle.{i}")
    for i, p in enumerate(sc.pursuers):
        _check_route(net, p.route, f"pursuer.{i}.route")
        _check_lane_pos(net, p.lane, p.pos_m, f"pursuer.{i}")
        if net.lane(p.lane).edge_id != p.route[0]:
            raise OccsimInputError(f"pursuer.{i}.lane {p.lane!r} is not on its first route edge {p.route[0]!r}")
    for i, f in enumerate(sc.flows):
        _check_route(net, f.route, f"traffic.flow.{i}.route")
