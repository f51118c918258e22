"""Checks of a scenario against its SUMO network: edges, lanes and positions exist, the ego
starts on its route's first lane short of its goal, and nothing placed at t = 0 stands inside
the ego."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from occsim.errors import OccsimInputError
from occsim.road.footprint import overlaps, rectangle_corners
from occsim.road.lanes import RoadNetwork
from occsim.road.route import Route, build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.model import Scenario


def _unreadable(net_file: Path, exc: Exception) -> str:
    """Why a network file could not be read, in one line (sumolib raises SAX parse errors,
    KeyError for a missing attribute, ValueError for a bad number, ...)."""
    if hasattr(exc, "getLineNumber"):  # xml.sax.SAXParseException
        return f"malformed XML at line {exc.getLineNumber()}, column {exc.getColumnNumber()} ({exc.getMessage()})"
    text = str(exc).strip().splitlines()
    return f"not a SUMO network ({type(exc).__name__}: {text[0] if text else ''})"


@lru_cache(maxsize=8)
def cached_network(net_file: Path) -> RoadNetwork:
    try:
        net = load_network(net_file)
    except Exception as exc:  # sumolib raises a variety of parse errors
        raise OccsimInputError(f"cannot read network {net_file}: {_unreadable(net_file, exc)}") from None
    if not net.lanes:
        raise OccsimInputError(f"cannot read network {net_file}: it has no lanes (not a SUMO .net.xml?)")
    return net


def _check_route(net: RoadNetwork, route: tuple[str, ...], where: str, *, lane_changes: bool = False) -> None:
    try:
        build_route(net, route, lane_changes=lane_changes)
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
    _check_ego_start(route, sc)
    if sc.ego.goal_s > route.length:
        raise OccsimInputError(f"ego.goal_s = {sc.ego.goal_s} is beyond the route's end ({route.length:.2f} m)")
    for i, p in enumerate(sc.parked):
        _check_lane_pos(net, p.lane, p.pos_m, f"parked.{i}")
    for i, v in enumerate(sc.vehicles):
        _check_route(net, v.route, f"vehicle.{i}.route", lane_changes=True)
        first = net.first_car_lane(v.route[0])
        _check_lane_pos(net, first, v.pos_m, f"vehicle.{i}")
    for i, p in enumerate(sc.pursuers):
        _check_route(net, p.route, f"pursuer.{i}.route", lane_changes=True)
        _check_lane_pos(net, p.lane, p.pos_m, f"pursuer.{i}")
        if net.lane(p.lane).edge_id != p.route[0]:
            raise OccsimInputError(f"pursuer.{i}.lane {p.lane!r} is not on its first route edge {p.route[0]!r}")
    for i, f in enumerate(sc.flows):
        _check_route(net, f.route, f"traffic.flow.{i}.route", lane_changes=True)
    _check_clear_of_ego(net, route, sc)


def _check_ego_start(route: Route, sc: Scenario) -> None:
    """The ego starts on the route, its front on the route's first lane (where SUMO inserts it)."""
    ego = sc.ego
    if ego.start_s > route.length:
        raise OccsimInputError(f"ego.start_s = {ego.start_s} is beyond the route's end ({route.length:.2f} m)")
    front = ego.start_s + ego.length_m / 2
    lane, _ = route.lane_at(front)
    if lane != route.lane_ids[0]:
        first = route.lane_ids[0]
        raise OccsimInputError(f"ego.start_s = {ego.start_s} puts the ego's front ({front:.2f} m) past its first "
                               f"route lane {first!r} ({route.lane_start_s[1]:.2f} m): the ego starts on the "
                               f"route's first edge")


def _body_on_lane(net: RoadNetwork, lane_id: str, front_m: float, length: float, width: float):
    """(4, 2) footprint of a vehicle whose front bumper is ``front_m`` along the lane."""
    centre = net.lane(lane_id).centre
    s = min(max(front_m - length / 2, 0.0), centre.length)
    x, y = centre.point(s)
    return rectangle_corners(x, y, float(centre.heading(s)), length, width)[0]


def _check_clear_of_ego(net: RoadNetwork, route: Route, sc: Scenario) -> None:
    """No pursuer placed at t = 0 and no scripted vehicle overlaps the ego's footprint at
    its start (SUMO would insert them into each other: a collision before the first tick).
    Pursuers spawned later, or drawn from the hidden set, are placed where the ego is not."""
    ego = sc.ego
    x, y = route.path.point(ego.start_s)
    ego_box = rectangle_corners(x, y, float(route.path.heading(ego.start_s)), ego.length_m, ego.width_m)[0]
    placed = [(f"pursuer.{i}", p.lane, p.pos_m, p.length_m, p.width_m) for i, p in enumerate(sc.pursuers)
              if p.pos_frac is None and p.spawn_time_s == 0.0]
    placed += [(f"vehicle.{i}", net.first_car_lane(v.route[0]), v.pos_m, v.length_m, v.width_m)
               for i, v in enumerate(sc.vehicles)]
    for where, lane, front, length, width in placed:
        if overlaps(ego_box, _body_on_lane(net, lane, front, length, width)[None])[0]:
            raise OccsimInputError(f"{where} (front at {front} m on lane {lane!r}) is inside the ego's footprint "
                                   f"at t = 0 (the ego's centre at ego.start_s = {ego.start_s} m)")
