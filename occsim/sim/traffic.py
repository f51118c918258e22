"""Seeded background traffic: a temporary SUMO route file with vehicle types and Poisson flows,
and the vehicles already on the road when the episode starts."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable
from xml.sax.saxutils import quoteattr

import numpy as np

from occsim.road.lanes import RoadNetwork
from occsim.road.route import Route
from occsim.scenarios.model import FlowSpec, Scenario

BACKGROUND_TYPE = "occsim_bg"
#: the background type's footprint [m] (as in the flow file's vType)
BACKGROUND_LENGTH_M = 4.5
BACKGROUND_WIDTH_M = 1.8
#: time headway and standstill gap kept between vehicles placed at t = 0 [s, m]: SUMO inserts
#: a vehicle only where its car following (minGap 2.5 m, tau 1 s) is already safe, so the
#: placement's gap must exceed minGap + speed x tau; with 2 m it refused about 2 in 3 of a
#: dense queue
HEADWAY_S = 1.0
STANDSTILL_GAP_M = 3.0
#: the braking a placed follower is given credit for when closing on a slower leader [m/s^2]
PLACEMENT_DECEL = 4.0


@dataclass(frozen=True)
class InitialVehicle:
    """A background vehicle on the road at t = 0.

    Attributes:
        id: SUMO vehicle id.
        edges: its route, from the edge it starts on.
        lane_index: lane index on its first edge.
        pos_m: front bumper's arc length along that lane (horizontal) [m].
        speed_mps: departure speed [m/s].
    """

    id: str
    edges: tuple[str, ...]
    lane_index: int
    pos_m: float
    speed_mps: float


@dataclass(frozen=True)
class Occupant:
    """A vehicle already placed at t = 0 that background vehicles keep their distance to.

    Attributes:
        lane: SUMO lane id.
        rear_m, front_m: its extent along the lane [m].
        speed_mps: its speed [m/s].
    """

    lane: str
    rear_m: float
    front_m: float
    speed_mps: float


def safe_headway(v_follower: float, v_leader: float, decel: float = PLACEMENT_DECEL) -> float:
    """Bumper gap [m] a vehicle at ``v_follower`` keeps behind one at ``v_leader`` when both are
    placed: a time headway, what it needs to slow to the leader's speed braking at ``decel``
    (the background's own braking, the ODD's d_obs: a placement that needs harder braking would
    start the run outside the ODD), and a standstill gap."""
    closing = max(v_follower ** 2 - v_leader ** 2, 0.0) / (2 * decel)
    return v_follower * HEADWAY_S + closing + STANDSTILL_GAP_M


def flow_density(flow: FlowSpec) -> float:
    """Vehicles per km and lane on the road at t = 0: the flow's own ``density_vpkm``, or by
    default its steady state (rate / speed), so that the traffic is there from the first tick."""
    if flow.density_vpkm is not None:
        return flow.density_vpkm
    return flow.rate_vph / max(flow.speed_mps * 3.6, 1e-9)


def initial_vehicles(flows: tuple[FlowSpec, ...], net: RoadNetwork, rng: np.random.Generator,
                     occupants: tuple[Occupant, ...] = (), decel: float = PLACEMENT_DECEL) -> list[InitialVehicle]:
    """Background vehicles spread over each flow's route at t = 0: on every lane of every edge
    of the route, a Poisson number (``flow_density`` times the lane's length) at uniform
    positions, each departing at the flow's speed along the rest of the route. A vehicle is
    dropped when it would stand closer than ``safe_headway`` to one placed before it or to an
    occupant (the ego, scripted and parked vehicles) in the same lane, either way round, when
    braking at ``decel`` [m/s^2]."""
    placed: dict[str, list[Occupant]] = {}
    for o in occupants:
        placed.setdefault(o.lane, []).append(o)
    out: list[InitialVehicle] = []
    for i, f in enumerate(flows):
        density = flow_density(f)
        if density <= 0:
            continue
        v = f.speed_mps
        for j, edge in enumerate(f.route):
            for lane_id in net.edge_lanes.get(edge, ()):
                if not net.lane(lane_id).allows_cars:
                    continue
                length = net.lane(lane_id).length
                n = int(rng.poisson(density * length / 1000.0))
                # off the edge's start by a headway: a vehicle at the end of the edge before
                # keeps its gap to the first one here
                lo = BACKGROUND_LENGTH_M if j == 0 else min(BACKGROUND_LENGTH_M + safe_headway(v, v, decel), length)
                for pos in np.sort(rng.uniform(lo, length, n)):
                    rear = float(pos) - BACKGROUND_LENGTH_M
                    if any(_too_close(rear, float(pos), v, o, decel) for o in placed.get(lane_id, ())):
                        continue
                    vid = f"bg{i}_init{len(out)}"
                    out.append(InitialVehicle(vid, tuple(f.route[j:]), net.lane(lane_id).index, float(pos), v))
                    placed.setdefault(lane_id, []).append(Occupant(lane_id, rear, float(pos), v))
    return out


def _too_close(rear: float, front: float, v: float, o: Occupant, decel: float) -> bool:
    if front <= o.rear_m:
        return o.rear_m - front < safe_headway(v, o.speed_mps, decel)
    if rear >= o.front_m:
        return rear - o.front_m < safe_headway(o.speed_mps, v, decel)
    return True


def write_flow_file(flows: tuple[FlowSpec, ...], path: Path, end_s: float, decel: float = 4.0,
                    emergency_decel: float = 8.0) -> Path:
    """Write flows with exponentially distributed headways (SUMO draws them from ``--seed``).
    ``decel``: the braking SUMO's car following plans with (the ODD's d_obs) [m/s^2];
    ``emergency_decel``: the most it brakes at all (d_max, which only the ego's followers may
    use) [m/s^2]."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<routes>",
             f'    <vType id="{BACKGROUND_TYPE}" vClass="passenger" length="4.5" width="1.8" '
             f'accel="2.6" decel="{decel:g}" emergencyDecel="{emergency_decel:g}" sigma="0.5" speedFactor="1" '
             'speedDev="0" lcOpposite="0" color="0.3,0.5,1"/>']
    for i, f in enumerate(flows):
        if f.rate_vph <= 0:
            continue
        rate_per_s = f.rate_vph / 3600.0
        edges = " ".join(f.route)
        lines.append(f'    <flow id="bg{i}" type="{BACKGROUND_TYPE}" begin="0" end="{end_s:.1f}" '
                     f'period="exp({rate_per_s:.6f})" departLane="best" departPos="base" '
                     f'departSpeed="{f.speed_mps:.2f}" route={quoteattr("bg_route" + str(i))}/>')
        lines.insert(3, f'    <route id="bg_route{i}" edges={quoteattr(edges)}/>')
    lines.append("</routes>")
    path.write_text("\n".join(lines) + "\n")
    return path


def scenario_occupants(sc: Scenario, net: RoadNetwork, route: Route, ego_lane: str,
                       ego_front: float) -> tuple[Occupant, ...]:
    """What the initial traffic keeps clear of: the ego in every lane of its route (in that
    lane's own coordinates), the scripted and parked vehicles, and pursuers the scenario places
    at the start (one drawn from the hidden set later is placed clear of what is there then)."""
    ego = sc.ego
    k0 = route.lane_ids.index(ego_lane)
    out = []
    for q, lane in enumerate(route.lane_ids):
        off = float(route.lane_start_s[q] - route.lane_start_s[k0])
        out.append(Occupant(lane, ego_front - ego.length_m - off, ego_front - off, ego.start_speed_mps))
    for v in sc.vehicles:
        out.append(Occupant(net.first_car_lane(v.route[0]), v.pos_m - v.length_m, v.pos_m, v.speed_mps))
    for p in sc.parked:
        out.append(Occupant(p.lane, p.pos_m - p.length_m, p.pos_m, 0.0))
    for p in sc.pursuers:
        if p.spawn_time_s <= 0.0 and not p.spawns_in_hidden_set:
            out.append(Occupant(p.lane, p.pos_m - p.length_m, p.pos_m, p.speed_mps))
    return tuple(out)


def add_initial_traffic(ls, sc: Scenario, net: RoadNetwork, route: Route, ego_lane: str, ego_front: float,
                        seed: int, sumo_pos: Callable[[str, float], float], decel: float) -> set[str]:
    """Insert the flows' vehicles already on the road at t = 0 through the libsumo/TraCI handle
    ``ls`` (``initial_vehicles``, seeded by the run's ``seed``, braking at ``decel``), clear of
    ``scenario_occupants``; ``sumo_pos`` maps a lane arc length to SUMO's lane position.
    Returns their ids."""
    if not sc.flows:
        return set()
    rng = np.random.default_rng([seed, 7])
    ids = set()
    occupants = scenario_occupants(sc, net, route, ego_lane, ego_front)
    for b in initial_vehicles(sc.flows, net, rng, occupants, decel=decel):
        rid = f"{b.id}_route"
        ls.route.add(rid, list(b.edges))
        lane = net.edge_lanes[b.edges[0]][b.lane_index]
        ls.vehicle.add(b.id, rid, typeID=BACKGROUND_TYPE, departPos=str(sumo_pos(lane, b.pos_m)),
                       departSpeed=str(b.speed_mps), departLane=str(b.lane_index))
        ids.add(b.id)
    return ids
