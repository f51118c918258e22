"""Typed scenario definitions (docs/DESIGN.md §5). Parsing and validation live in ``loader.py``."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

from occsim.odd import ODD


class Behaviour(str, Enum):
    """How a scripted pursuer drives once spawned (all ignore right of way and the ego, except
    for the follower rule the harness enforces, docs/DESIGN.md §1.2)."""

    CONSTANT = "constant"                  # hold the spawn speed
    MAX_SPEED = "max_speed"                # accelerate at a_max to limit + tol, hold it
    STOPPED = "stopped"                    # a stopped vehicle (e.g. beyond the crest)
    ACCELERATE_LATE = "accelerate_late"    # hold the spawn speed, then a_max from trigger_s
    BRAKE_THEN_ACCELERATE = "brake_then_accelerate"  # d_max until trigger_s, then a_max


@dataclass(frozen=True)
class EgoSpec:
    """The controlled vehicle.

    Attributes:
        route: edge ids the ego drives, in order.
        start_s: arc length of the footprint centre along the route's reference path [m].
        start_speed_mps: initial speed [m/s].
        goal_s: reference-path arc length at which the goal counts as reached [m].
        length_m: footprint length [m].
        width_m: footprint width [m].
    """

    route: tuple[str, ...]
    start_s: float
    start_speed_mps: float
    goal_s: float
    length_m: float = 4.5
    width_m: float = 1.8


@dataclass(frozen=True)
class SensorSpec:
    """Attributes:
        range_m: sensor range [m].
        height_m: sensor height above the road [m].
        sample_spacing_m: spacing of the lane sample points used for visibility [m].
        offset_m: how far forward of the ego's footprint centre the sensor sits [m] (0: the
            centre; half the ego's length: the front bumper).
    """

    range_m: float = 100.0
    height_m: float = 1.6
    sample_spacing_m: float = 0.5
    offset_m: float = 0.0


@dataclass(frozen=True)
class ParkedSpec:
    """A parked vehicle at the roadside (an occluder), placed by a SUMO parking stop.

    Attributes:
        lane: lane id it parks beside.
        pos_m: horizontal lane arc length of its front bumper [m].
        length_m: [m].  width_m: [m].
    """

    lane: str
    pos_m: float
    length_m: float = 12.0
    width_m: float = 2.5


@dataclass(frozen=True)
class VehicleSpec:
    """A scripted, observed vehicle (e.g. the truck being overtaken), driving its lane's route
    at constant speed, except that it brakes rather than drive into a vehicle ahead of it
    (SUMO's car following, at most 8 m/s^2).

    Attributes:
        route: edge ids it drives.
        pos_m: lane arc length of its front bumper on the first route edge's lane 0 [m].
        speed_mps: constant speed [m/s].
        length_m: [m].  width_m: [m].
    """

    route: tuple[str, ...]
    pos_m: float
    speed_mps: float
    length_m: float = 12.0
    width_m: float = 2.5


@dataclass(frozen=True)
class PursuerSpec:
    """A hidden adversary inserted at ``spawn_time_s``.

    Attributes:
        route: edge ids it drives (its first edge holds ``lane``).
        lane: lane id at spawn.
        pos_m: lane arc length of its front bumper at spawn [m].
        speed_mps: speed at spawn [m/s].
        spawn_time_s: simulation time of insertion [s].
        behaviour: how it drives.
        trigger_s: time after spawn at which a two-phase behaviour switches [s].
        length_m: [m].  width_m: [m].
        pos_frac: if set, the spawn position is drawn from the tracked hidden set instead of
            ``pos_m``: this fraction [0, 1] of the way through the admissible front positions
            on ``lane`` (bodies fully inside a shadow) at spawn time.
        speed_frac: with ``pos_frac``, the spawn speed as a fraction [0, 1] of the shadow's
            speed bound (instead of ``speed_mps``).
    """

    route: tuple[str, ...]
    lane: str
    pos_m: float
    speed_mps: float
    spawn_time_s: float = 0.0
    behaviour: Behaviour = Behaviour.CONSTANT
    trigger_s: float = 2.0
    length_m: float = 4.5
    width_m: float = 1.8
    pos_frac: float | None = None
    speed_frac: float | None = None

    @property
    def spawns_in_hidden_set(self) -> bool:
        return self.pos_frac is not None


@dataclass(frozen=True)
class FlowSpec:
    """Seeded background traffic on a route.

    Attributes:
        route: edge ids.
        rate_vph: mean arrival rate (Poisson departures) [veh/h].
        speed_mps: departure speed [m/s] (vehicles then follow SUMO's car following).
        density_vpkm: vehicles already on the route at t = 0, per km and lane [veh/km]; None
            (the default) for the flow's steady state, rate / speed; 0 for none.
    """

    route: tuple[str, ...]
    rate_vph: float
    speed_mps: float = 10.0
    density_vpkm: float | None = None


@dataclass(frozen=True)
class PlannerSpec:
    """Attributes:
        horizon_steps: number of lattice steps of the open-loop plan.
        step_s: planning step [s].
    """

    horizon_steps: int = 10
    step_s: float = 0.5


@dataclass(frozen=True)
class Scenario:
    """Everything needed to run one episode, independent of the planner and the seed.

    Attributes:
        name: scenario name (a built-in name or the TOML file's stem).
        variant: free-text variant label.
        net_file: the ``.net.xml`` to simulate.
        additional_files: SUMO additional files; their polygons are static occluders.
        route_files: SUMO route files with extra background traffic.
        duration_s: simulated time limit [s].
        ego, sensor, odd, planner: see their types.
        parked, vehicles, pursuers, flows: scenario objects.
        source: the file it was read from.
    """

    name: str
    variant: str
    net_file: Path
    additional_files: tuple[Path, ...]
    route_files: tuple[Path, ...]
    duration_s: float
    ego: EgoSpec
    sensor: SensorSpec = SensorSpec()
    odd: ODD = ODD()
    planner: PlannerSpec = PlannerSpec()
    parked: tuple[ParkedSpec, ...] = ()
    vehicles: tuple[VehicleSpec, ...] = ()
    pursuers: tuple[PursuerSpec, ...] = ()
    flows: tuple[FlowSpec, ...] = ()
    source: Path | None = field(default=None, compare=False)
