"""Generated junctions (issue 17, item 4): a seed draws a junction layout (3 or 4 skewed arms,
1-2 lanes per arm, which road has priority, corner buildings at random setbacks, the ego's
turn), netconvert builds it, and a scenario TOML in the README's schema drives the ego
through it. The pursuers are the caller's: :attr:`GeneratedJunction.foe_lanes` lists where
cross traffic can come from.

Geometry: the junction node is at the origin. Arms are named by their square slot, the
direction from the junction to the arm's far node: ``S`` (270 deg, the ego's approach, always
present), ``E`` (0), ``N`` (90), ``W`` (180); each arm is skewed off its slot. The ego goes
straight (to ``N``), left (``W``) or right (``E``). Every arm is an undivided two-way road,
its axis on the node line, ``lanes`` lanes each way. A corner building stands in the wedge
between two neighbouring arms whose angle is below :data:`WIDE_CORNER_DEG`: a parallelogram
with sides parallel to both arms, ``setback`` beyond both road edges, :data:`BUILDING_DEPTH_M`
along each arm (wider corners, such as the far side of a T, get none).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

import numpy as np

from occsim.road.lane_graph import lanes_of_interest
from occsim.road.lanes import RoadNetwork
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.netbuild import run_netconvert, strip_generated_header

SLOTS: dict[str, float] = {"S": 270.0, "E": 0.0, "N": 90.0, "W": 180.0}
#: Largest skew of an arm off its square slot [deg] (drawn uniformly in +-MAX_SKEW_DEG).
MAX_SKEW_DEG = 25.0
#: Corner buildings' setback range beyond the road edges [m].
SETBACK_RANGE_M = (3.0, 15.0)
#: Corners at least this wide get no building [deg].
WIDE_CORNER_DEG = 150.0
#: How far a corner building reaches along each of its arms [m].
BUILDING_DEPTH_M = 40.0
#: The road the ego approaches on (``S``-``N``) and the one crossing it (``E``-``W``).
EGO_ROAD, CROSS_ROAD = ("S", "N"), ("E", "W")


class Turn(str, Enum):
    """The ego's movement through the junction, and the arm it leaves by."""

    STRAIGHT = "straight"
    LEFT = "left"
    RIGHT = "right"

    @property
    def exit_arm(self) -> str:
        return {"straight": "N", "left": "W", "right": "E"}[self.value]


@dataclass(frozen=True)
class Arm:
    """One road leaving the junction.

    Attributes:
        name: its square slot (``S``, ``E``, ``N``, ``W``).
        angle_deg: direction from the junction to the arm's far node, counter-clockwise from +x [deg].
        lanes: lanes in each direction [-].
        length_m: distance from the junction node to the arm's far node [m].
    """

    name: str
    angle_deg: float
    lanes: int
    length_m: float = 150.0

    @property
    def skew_deg(self) -> float:
        """How far the arm is off its square slot [deg]."""
        return (self.angle_deg - SLOTS[self.name] + 180.0) % 360.0 - 180.0

    @property
    def direction(self) -> np.ndarray:
        a = math.radians(self.angle_deg)
        return np.array([math.cos(a), math.sin(a)])


@dataclass(frozen=True)
class JunctionLayout:
    """A junction to build.

    Attributes:
        arms: the arms, counter-clockwise from ``S`` (their slots' order: S, E, N, W), at least 3.
        turn: the ego's movement.
        cross_priority: True when the cross road (``E``-``W``) has priority, False when the
            ego's road (``S``-``N``) has it. A T whose stem is ``N``'s missing slot has only the
            cross road as a through road; the flag still picks which road's edges rank higher.
        setbacks_m: per corner, counter-clockwise from ``S``: the building's distance beyond
            both road edges [m] (a corner wider than :data:`WIDE_CORNER_DEG` has no building).
        lane_width_m: lane width [m].
        speed_mps: speed limit of every lane [m/s].
        start_before_m: ego start, before the end of its incoming lane [m].
        goal_after_m: ego goal, past the start of its exit lane [m].
        start_speed_mps: ego start speed [m/s].
        duration_s: episode length [s].
    """

    arms: tuple[Arm, ...]
    turn: Turn
    cross_priority: bool
    setbacks_m: tuple[float, ...]
    lane_width_m: float = 3.5
    speed_mps: float = 13.89
    start_before_m: float = 100.0
    goal_after_m: float = 80.0
    start_speed_mps: float = 10.0
    duration_s: float = 60.0

    def __post_init__(self) -> None:
        names = [a.name for a in self.arms]
        if len(self.arms) < 3 or names[0] != "S" or len(set(names)) != len(names):
            raise ValueError(f"a junction needs 3 or 4 distinct arms, S first: {names}")
        if names != [n for n in SLOTS if n in names]:
            raise ValueError(f"arms must be given counter-clockwise from S (S, E, N, W): {names}")
        if any(abs(a.skew_deg) >= 45.0 for a in self.arms):
            raise ValueError("an arm more than 45 deg off its slot would cross its neighbour's slot")
        if self.turn.exit_arm not in names:
            raise ValueError(f"turn {self.turn.value} needs arm {self.turn.exit_arm}: {names}")
        if len(self.setbacks_m) != len(self.arms):
            raise ValueError("one setback per corner (as many as arms)")

    def arm(self, name: str) -> Arm:
        return next(a for a in self.arms if a.name == name)

    @property
    def ego_route(self) -> tuple[str, str]:
        return ("S2J", f"J2{self.turn.exit_arm}")

    def describe(self) -> str:
        arms = ", ".join(f"{a.name} {a.angle_deg:.1f} deg x{a.lanes}" for a in self.arms)
        road = "cross road" if self.cross_priority else "ego's road"
        return f"{len(self.arms)} arms ({arms}); ego {self.turn.value}; the {road} has priority"


@dataclass(frozen=True)
class PursuerLane:
    """A lane a hidden cross-traffic vehicle may come from, and a route it may then drive.

    Attributes:
        lane: lane id on an incoming arm other than the ego's.
        route: (incoming edge, outgoing edge) ids.
    """

    lane: str
    route: tuple[str, str]


@dataclass(frozen=True)
class GeneratedJunction:
    """A built junction and its scenario.

    Attributes:
        seed: the seed it was drawn from (None for a layout given by hand).
        layout: what was built.
        folder: where its files are.
        scenario_file: the scenario TOML (no pursuers) [path].
        net_file: the built ``.net.xml`` [path].
        ego_route: the ego's edges.
        start_s: ego start along its route [m].  goal_s: ego goal along its route [m].
        junction_s: (entry, exit) of the ego's route through the junction: where its
            incoming lane ends and its exit lane begins [m].
        foe_lanes: where cross traffic can come from (every lane of every other incoming
            arm that is a lane of interest of the ego's route, with every route through the
            junction that leaves on another arm).
    """

    seed: int | None
    layout: JunctionLayout
    folder: Path
    scenario_file: Path
    net_file: Path
    ego_route: tuple[str, str]
    start_s: float
    goal_s: float
    junction_s: tuple[float, float]
    foe_lanes: tuple[PursuerLane, ...]


def draw_layout(seed: int, turn: Turn | None = None) -> JunctionLayout:
    """The layout of seed ``seed`` (``turn``: force the ego's movement; a 3-arm draw then
    keeps the arm it needs). Deterministic per seed."""
    rng = np.random.default_rng([int(seed), 17])
    n_arms = int(rng.integers(3, 5))
    others = ["E", "N", "W"]
    if n_arms == 3:
        keep = [a for a in others if turn is None or a != turn.exit_arm]
        others.remove(keep[int(rng.integers(len(keep)))])
    names = ["S", *others]
    arms = tuple(Arm(n, round(SLOTS[n] + float(rng.uniform(-MAX_SKEW_DEG, MAX_SKEW_DEG)), 2),
                     int(rng.integers(1, 3))) for n in names)
    if turn is None:
        choices = [t for t in Turn if t.exit_arm in names]
        turn = choices[int(rng.integers(len(choices)))]
    cross_priority = bool(rng.integers(2))
    lo, hi = SETBACK_RANGE_M
    setbacks = tuple(round(float(rng.uniform(lo, hi)), 2) for _ in arms)
    return JunctionLayout(arms=arms, turn=turn, cross_priority=cross_priority, setbacks_m=setbacks)


def corner_buildings(layout: JunctionLayout) -> list[np.ndarray]:
    """(4, 2) corner polygons [m], counter-clockwise from ``S``; wide corners have none."""
    arms = layout.arms
    setbacks = dict(zip((a.name for a in arms), layout.setbacks_m))
    out = []
    for a1, a2 in zip(arms, arms[1:] + arms[:1]):
        gap = (a2.angle_deg - a1.angle_deg) % 360.0
        if gap >= WIDE_CORNER_DEG:
            continue
        u1, u2 = a1.direction, a2.direction
        n1 = np.array([-u1[1], u1[0]])     # a1's left normal points into the corner
        n2 = np.array([u2[1], -u2[0]])     # a2's right normal points into the corner
        s = setbacks[a1.name]
        d1 = a1.lanes * layout.lane_width_m + s
        d2 = a2.lanes * layout.lane_width_m + s
        corner = np.linalg.solve(np.vstack([n1, n2]), np.array([d1, d2]))
        depth = BUILDING_DEPTH_M
        out.append(np.array([corner, corner + depth * u1, corner + depth * (u1 + u2), corner + depth * u2]))
    return out


def _nodes_xml(layout: JunctionLayout) -> str:
    rows = ['    <node id="J" x="0.00" y="0.00" type="priority"/>']
    for a in layout.arms:
        x, y = a.length_m * a.direction
        rows.append(f'    <node id="{a.name}" x="{x:.2f}" y="{y:.2f}" type="priority"/>')
    return "<nodes>\n" + "\n".join(rows) + "\n</nodes>\n"


def _edges_xml(layout: JunctionLayout) -> str:
    major = CROSS_ROAD if layout.cross_priority else EGO_ROAD
    rows = []
    for a in layout.arms:
        prio = 2 if a.name in major else 1
        for eid, frm, to in ((f"{a.name}2J", a.name, "J"), (f"J2{a.name}", "J", a.name)):
            rows.append(f'    <edge id="{eid}" from="{frm}" to="{to}" numLanes="{a.lanes}" '
                        f'speed="{layout.speed_mps:.2f}" width="{layout.lane_width_m:.2f}" priority="{prio}"/>')
    return "<edges>\n" + "\n".join(rows) + "\n</edges>\n"


def _polys_xml(layout: JunctionLayout) -> str:
    rows = []
    for k, poly in enumerate(corner_buildings(layout)):
        shape = " ".join(f"{x:.2f},{y:.2f}" for x, y in poly)
        rows.append(f'    <poly id="building_{k}" type="building" color="0.6,0.6,0.6" fill="1" layer="1" '
                    f'shape="{shape}"/>')
    return "<additional>\n" + "\n".join(rows) + "\n</additional>\n"


def _sumocfg(name: str) -> str:
    return ("<configuration>\n    <input>\n"
            f'        <net-file value="{name}.net.xml"/>\n'
            f'        <additional-files value="{name}.poly.add.xml"/>\n'
            "    </input>\n    <time>\n        <step-length value=\"0.1\"/>\n    </time>\n</configuration>\n")


def _xml(comment: str, body: str) -> str:
    return f'<?xml version="1.0" encoding="UTF-8"?>\n<!-- {comment} -->\n{body}'


def _through(net: RoadNetwork, lane_id: str) -> set[str]:
    """Normal edges reachable from ``lane_id`` through the junction's internal lanes."""
    out, frontier = set(), list(net.lane(lane_id).successors)
    while frontier:
        ln = net.lane(frontier.pop())
        if ln.is_internal:
            frontier.extend(ln.successors)
        else:
            out.add(ln.edge_id)
    return out


def foe_lanes(net: RoadNetwork, layout: JunctionLayout, interest: set[str]) -> tuple[PursuerLane, ...]:
    """Every lane of every incoming arm but the ego's that is a lane of interest of the ego's
    route (``interest``: the others never come near it), with each route it can take (no U-turns)."""
    out = []
    for a in layout.arms[1:]:
        for lane_id in (l for l in net.edge_lanes[f"{a.name}2J"] if l in interest):
            for target in sorted(_through(net, lane_id)):
                if target != f"J2{a.name}":
                    out.append(PursuerLane(lane_id, (f"{a.name}2J", target)))
    return tuple(out)


def _scenario_toml(name: str, layout: JunctionLayout, seed: int | None, start_s: float, goal_s: float) -> str:
    origin = f"seed {seed}" if seed is not None else "a layout given by hand"
    route = ", ".join(f'"{e}"' for e in layout.ego_route)
    return (f"# Generated by occsim.scenarios.junctions from {origin}: {layout.describe()}.\n"
            "# No pursuer: the caller adds them ([[pursuer]] tables, or --set pursuer=...).\n"
            f'name = "{name}"\n'
            f'variant = "{layout.turn.value}, {len(layout.arms)} arms, '
            f'{"cross road" if layout.cross_priority else "ego road"} priority"\n'
            f'network = "{name}.sumocfg"\n'
            f"duration_s = {layout.duration_s}\n"
            "horizon_steps = 6\n\n"
            "[ego]\n"
            f"route = [{route}]\n"
            f"start_s = {start_s:.2f}\n"
            f"start_speed_mps = {layout.start_speed_mps}\n"
            f"goal_s = {goal_s:.2f}\n")


def write_junction(layout: JunctionLayout, folder: Path, name: str, seed: int | None = None) -> GeneratedJunction:
    """Write the plain-XML sources, build the ``.net.xml`` with netconvert, write the
    buildings, a ``.sumocfg`` and the scenario TOML into ``folder`` as ``name.*``. The net file
    is written without netconvert's dated header, so the same layout gives the same bytes.
    Raises RuntimeError when netconvert fails or the built net does not carry the ego's route."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    tag = f"occsim generated junction {name}: {layout.describe()}"
    nod, edg = folder / f"{name}.nod.xml", folder / f"{name}.edg.xml"
    nod.write_text(_xml(tag, _nodes_xml(layout)))
    edg.write_text(_xml(tag, _edges_xml(layout)))
    net_file = run_netconvert(nod, edg, folder / f"{name}.net.xml")
    net_file.write_text(strip_generated_header(net_file.read_text()))
    (folder / f"{name}.poly.add.xml").write_text(_xml("corner buildings: static occluders", _polys_xml(layout)))
    (folder / f"{name}.sumocfg").write_text(_xml(f"opens in sumo-gui: sumo-gui -c {name}.sumocfg", _sumocfg(name)))
    net = load_network(net_file)
    try:
        route = build_route(net, layout.ego_route)
    except ValueError as exc:
        raise RuntimeError(f"{name}: the built net does not carry the ego's route: {exc}") from None
    exit_k = next(k for k, lid in enumerate(route.lane_ids) if net.lane(lid).edge_id == layout.ego_route[1])
    entry_s, exit_s = float(route.lane_start_s[1]), float(route.lane_start_s[exit_k])
    start_s = round(entry_s - layout.start_before_m, 2)
    goal_s = round(exit_s + layout.goal_after_m, 2)
    if start_s <= 0 or goal_s >= route.length:
        raise RuntimeError(f"{name}: arms too short for the ego's start and goal "
                           f"(start {start_s:.1f} m, goal {goal_s:.1f} m of {route.length:.1f} m)")
    scenario = folder / f"{name}.toml"
    scenario.write_text(_scenario_toml(name, layout, seed, start_s, goal_s))
    return GeneratedJunction(seed=seed, layout=layout, folder=folder, scenario_file=scenario, net_file=net_file,
                             ego_route=layout.ego_route, start_s=start_s, goal_s=goal_s,
                             junction_s=(entry_s, exit_s),
                             foe_lanes=foe_lanes(net, layout, set(lanes_of_interest(net, route).lane_ids)))


def generate_junction(seed: int, folder: Path, turn: Turn | None = None, name: str | None = None) -> GeneratedJunction:
    """Draw the layout of ``seed`` and build it into ``folder`` (default name ``junction_<seed>``)."""
    return write_junction(draw_layout(seed, turn), folder, name or f"junction_{seed}", seed)
