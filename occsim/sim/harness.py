"""The co-simulation harness: a scenario brought to life in SUMO, stepped with ego commands.

Everything SUMO-specific about the scenario objects lives here: vehicle types, insertion,
parking stops, the ego's ``moveToXY`` actuation and the pursuers' scripted speeds.
"""

from __future__ import annotations

import math
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from occsim.road.lanes import RoadNetwork
from occsim.road.route import Route
from occsim.road.signals import route_signals
from occsim.scenarios.model import Scenario
from occsim.sim import pursuers as pursuer_rules
from occsim.sim.gui import GuiView
from occsim.sim.session import STEP_LENGTH_S, Backend, SumoSession
from occsim.sim.snapshot import EgoPose, Snapshot, VehicleArrays, VehicleKind
from occsim.sim.traffic import add_initial_traffic, write_flow_file

EGO_ID = "ego"
#: SUMO speed mode of scripted vehicles: regard the safe speed, the maximum acceleration and
#: the maximum deceleration (bits 0-2), not junction rules (they keep their speed through
#: intersections)
SCRIPTED_SPEED_MODE = 0b00111
#: SUMO's car following needs a positive decel; d_obs = 0 still counts any braking [m/s^2]
MIN_SUMO_DECEL = 0.1
#: how far the harness looks for a vehicle following a pursuer, or for a leader [m]
FOLLOWER_LOOKBACK_M = 200.0
#: braking above d_obs by less than this is SUMO's rounding, not a violation [m/s^2]
DECEL_TOL_MPS2 = 0.05


@dataclass(frozen=True)
class EgoCommand:
    """Target pose and speed of the ego for the next step: footprint centre ``x, y`` [m],
    heading ``yaw`` [rad] CCW from +x, ``speed`` [m/s]."""

    x: float
    y: float
    yaw: float
    speed: float


def sumo_angle(yaw: float) -> float:
    """SUMO angle (degrees clockwise from north) of a yaw (radians CCW from +x)."""
    return (90.0 - math.degrees(yaw)) % 360.0


def yaw_from_sumo(angle_deg):
    return np.radians(90.0 - np.asarray(angle_deg, dtype=float))


class Harness:
    """Runs one scenario in SUMO. Use as a context manager; ``step`` advances 0.1 s."""

    def __init__(self, scenario: Scenario, net: RoadNetwork, route: Route, seed: int = 0,
                 sumo_args: tuple[str, ...] = (), backend: Backend = Backend.LIBSUMO,
                 gui_delay_ms: float = 100.0):
        """``sumo_args``: extra command-line options for SUMO (e.g. ``--fcd-output``);
        ``backend``: libsumo, or TraCI with sumo / sumo-gui (``session.Backend``)."""
        self.scenario = scenario
        self.net = net
        self.route = route
        self.seed = seed
        #: the traffic lights the ego's route passes (their states go into every snapshot)
        self.signal_ids = tuple(dict.fromkeys(s.tls_id for s in route_signals(net, route)))
        self.dt = STEP_LENGTH_S
        self._tmp = tempfile.TemporaryDirectory(prefix="occsim_")
        routes = list(scenario.route_files)
        if scenario.flows:
            routes.append(write_flow_file(scenario.flows, Path(self._tmp.name) / "flows.rou.xml",
                                          end_s=scenario.duration_s + 10.0,
                                          decel=max(scenario.odd.d_obs, MIN_SUMO_DECEL),
                                          emergency_decel=scenario.odd.d_max))
        self.session = SumoSession(scenario.net_file, scenario.additional_files, tuple(routes), seed,
                                   extra_args=tuple(sumo_args), backend=backend, gui_delay_ms=gui_delay_ms)
        self.ls = None
        self.t0 = 0.0
        self.kinds: dict[str, VehicleKind] = {}
        self.dims: dict[str, tuple[float, float]] = {}
        self._pursuer_speed: dict[int, float] = {}
        self._spawned: set[int] = set()
        self._inserting: set[int] = set()
        self.refused: set[int] = set()   # pursuers SUMO refused to insert where due
        self._skipped: set[int] = set()
        self.spawn_states: dict[int, tuple[float, float]] = {}
        self._static_polygons: list[np.ndarray] | None = None
        self._prev_speed: dict[str, float] = {}
        #: steps x vehicles braking harder than d_obs, not as the ego's follower (docs/DESIGN.md §1.1)
        self.obs_decel_violations = 0
        self.first_violation: tuple[float, str, float] | None = None   # (t [s], vehicle, deceleration [m/s^2])
        #: background vehicles on the road at t = 0 (``traffic.add_initial_traffic``)
        self.initial_vehicles = 0
        #: wall time [s] spent in ``step`` so far, by part: ``sumo_step`` (SUMO's own
        #: simulationStep), ``snapshot`` (reading the vehicles back) and ``actuation`` (the
        #: rest of ``step``: spawning, the pursuers' speeds, the ego's moveToXY, counting
        #: d_obs violations); the episode's time budget reads it (``episode/timing.py``)
        self.step_seconds = {"sumo_step": 0.0, "snapshot": 0.0, "actuation": 0.0}

    # -- lifecycle --------------------------------------------------------------------------
    def __enter__(self) -> "Harness":
        self.ls = self.session.__enter__()
        try:
            self._setup()
        except Exception:
            self.session.__exit__(None, None, None)
            raise
        return self

    def gui_view(self, layers: tuple[str, ...]) -> GuiView | None:
        """The overlay view following the ego on the GUI backend (None on the others)."""
        if self.session.backend is not Backend.GUI:
            return None
        return GuiView(self.ls, layers, follow=EGO_ID)

    def __exit__(self, *exc) -> None:
        self.session.__exit__(*exc)
        self._tmp.cleanup()

    def _add_type(self, type_id: str, length: float, width: float, vclass: str = "passenger",
                  color=(1, 1, 0, 255)) -> None:
        ls = self.ls
        ls.vehicletype.copy("DEFAULT_VEHTYPE", type_id)
        ls.vehicletype.setLength(type_id, length)
        ls.vehicletype.setWidth(type_id, width)
        ls.vehicletype.setMinGap(type_id, 0.0)
        ls.vehicletype.setAccel(type_id, 4.0)
        ls.vehicletype.setDecel(type_id, 8.0)
        ls.vehicletype.setEmergencyDecel(type_id, 8.0)
        ls.vehicletype.setMaxSpeed(type_id, 60.0)
        ls.vehicletype.setColor(type_id, color)

    def _sumo_pos(self, lane_id: str, s_front: float) -> float:
        return float(self.net.lane(lane_id).centre.to_3d_length(s_front))

    def _setup(self) -> None:
        ls, sc = self.ls, self.scenario
        # Parked vehicles first: SUMO moves them to the roadside one step after insertion,
        # so they are in place before the episode's first snapshot.
        for i, p in enumerate(sc.parked):
            vid, tid = f"parked{i}", f"occsim_parked{i}"
            self._add_type(tid, p.length_m, p.width_m, vclass="truck", color=(120, 120, 120, 255))
            lane = self.net.lane(p.lane)
            ls.route.add(f"parked_route{i}", [lane.edge_id])
            pos = self._sumo_pos(p.lane, p.pos_m)
            ls.vehicle.add(vid, f"parked_route{i}", typeID=tid, departPos=str(pos), departSpeed="0",
                           departLane=str(lane.index))
            ls.vehicle.setStop(vid, lane.edge_id, pos=pos, laneIndex=lane.index, duration=1e7, flags=1)
            self.kinds[vid] = VehicleKind.PARKED
        ls.simulationStep()
        ego = sc.ego
        self._add_type("occsim_ego", ego.length_m, ego.width_m, color=(255, 0, 0, 255))
        ls.route.add("ego_route", list(ego.route))
        lane0, s0 = self.route.lane_at(ego.start_s + ego.length_m / 2)
        if lane0 != self.route.lane_ids[0]:
            raise ValueError("ego.start_s must lie on the route's first edge")
        ls.vehicle.add(EGO_ID, "ego_route", typeID="occsim_ego", departPos=str(self._sumo_pos(lane0, s0)),
                       departSpeed=str(ego.start_speed_mps), departLane=str(self.net.lane(lane0).index))
        ls.vehicle.setSpeedMode(EGO_ID, 0)
        ls.vehicle.setLaneChangeMode(EGO_ID, 0)
        for i, v in enumerate(sc.vehicles):
            vid, tid = f"vehicle{i}", f"occsim_vehicle{i}"
            self._add_type(tid, v.length_m, v.width_m, vclass="truck", color=(0, 150, 0, 255))
            ls.route.add(f"vehicle_route{i}", list(v.route))
            first = self.net.first_car_lane(v.route[0])
            # SUMO inserts without moving it in the insertion step: it stands at pos_m at t = 0
            pos = self._sumo_pos(first, v.pos_m)
            ls.vehicle.add(vid, f"vehicle_route{i}", typeID=tid, departPos=str(pos),
                           departSpeed=str(v.speed_mps), departLane=str(self.net.lane(first).index))
            # its set speed, but never through a vehicle ahead: it brakes as SUMO's car following
            # does, at most its type's 8 m/s^2 = d_max. Harder than d_obs is the follower duty
            # behind the ego; anywhere else it is counted (``obs_decel_violations``): a pursuer
            # placed too close or too slow in front of it forced it, and the run is inadmissible
            ls.vehicle.setSpeedMode(vid, SCRIPTED_SPEED_MODE)
            ls.vehicle.setLaneChangeMode(vid, 0)
            ls.vehicle.setSpeed(vid, v.speed_mps)
            self.kinds[vid] = VehicleKind.SCRIPTED
        for i, p in enumerate(sc.pursuers):
            self._add_type(f"occsim_pursuer{i}", p.length_m, p.width_m, color=(255, 0, 255, 255))
            ls.route.add(f"pursuer_route{i}", list(p.route))
        initial = add_initial_traffic(ls, sc, self.net, self.route, lane0, s0, self.seed, self._sumo_pos,
                                      decel=max(sc.odd.d_obs, MIN_SUMO_DECEL))
        self.t0 = ls.simulation.getTime() + self.dt
        self._spawn_due(0.0)
        self._place_ego_at_start()
        ls.simulationStep()
        self._drop_refused()
        # a placed vehicle SUMO could not insert at once would appear later out of nowhere
        for vid in set(ls.simulation.getPendingVehicles()) & initial:
            ls.vehicle.remove(vid)
        self.initial_vehicles = len(initial & set(ls.vehicle.getIDList()))

    def _place_ego_at_start(self) -> None:
        e = self.scenario.ego
        xy = self.route.path.position(e.start_s, 0.0)
        yaw = float(self.route.path.heading(e.start_s))
        self.move_ego(EgoCommand(float(xy[0]), float(xy[1]), yaw, e.start_speed_mps))

    def due_pursuers(self, t: float, in_hidden_set: bool) -> list[int]:
        """Indices of pursuers not yet spawned whose spawn time is <= ``t``, either those placed
        by the scenario (``in_hidden_set`` False) or those whose spawn state the episode draws
        from the hidden set (True)."""
        return [i for i, p in enumerate(self.scenario.pursuers)
                if i not in self._spawned and i not in self._skipped and p.spawn_time_s <= t + 1e-9
                and p.spawns_in_hidden_set == in_hidden_set]

    def spawn_pursuer(self, i: int, pos_m: float, speed_mps: float) -> None:
        """Insert pursuer ``i`` with its front bumper at lane arc length ``pos_m``; it appears in
        the snapshot after the next step (SUMO does not move a vehicle in its insertion step)."""
        p = self.scenario.pursuers[i]
        ls = self.ls
        vid = f"pursuer{i}"
        lane = self.net.lane(p.lane)
        ls.vehicle.add(vid, f"pursuer_route{i}", typeID=f"occsim_pursuer{i}",
                       departPos=str(self._sumo_pos(p.lane, pos_m)), departSpeed=str(speed_mps),
                       departLane=str(lane.index))
        ls.vehicle.setSpeedMode(vid, 32)
        ls.vehicle.setLaneChangeMode(vid, 0)
        ls.vehicle.setSpeed(vid, speed_mps)
        self._pursuer_speed[i] = speed_mps
        self._spawned.add(i)
        self._inserting.add(i)
        self.spawn_states[i] = (float(pos_m), float(speed_mps))
        self.kinds[vid] = VehicleKind.PURSUER

    def _drop_refused(self) -> None:
        """Pursuers SUMO dropped in this step instead of inserting them (e.g. too fast for a
        right-before-left junction just ahead) never existed: counted in ``refused``, never
        retried. One still pending is inserted by SUMO once there is room, as any vehicle."""
        if self._inserting:
            present = set(self.ls.vehicle.getIDList()) | set(self.ls.simulation.getPendingVehicles())
            for i in [i for i in self._inserting if f"pursuer{i}" not in present]:
                self._spawned.discard(i)
                self.spawn_states.pop(i, None)
                self.refused.add(i)
                self._skipped.add(i)
            self._inserting.clear()

    def skip_pursuer(self, i: int) -> None:
        """Pursuer ``i`` will not be spawned (no admissible hidden state existed)."""
        self._skipped.add(i)

    def _spawn_due(self, t: float) -> None:
        for i in self.due_pursuers(t, in_hidden_set=False):
            p = self.scenario.pursuers[i]
            self.spawn_pursuer(i, p.pos_m, p.speed_mps)

    # -- stepping ---------------------------------------------------------------------------
    def move_ego(self, cmd: EgoCommand) -> None:
        """Place the ego for the next SUMO step (``moveToXY``) and set its speed; nothing else
        is driven and SUMO is not stepped (``step`` does all three)."""
        half = self.scenario.ego.length_m / 2
        fx = cmd.x + half * math.cos(cmd.yaw)
        fy = cmd.y + half * math.sin(cmd.yaw)
        self.ls.vehicle.moveToXY(EGO_ID, "", -1, fx, fy, angle=sumo_angle(cmd.yaw), keepRoute=2)
        self.ls.vehicle.setSpeed(EGO_ID, max(cmd.speed, 0.0))

    @property
    def time(self) -> float:
        """Episode time [s] (0 at the first snapshot)."""
        return round(self.ls.simulation.getTime() - self.t0, 6)

    def _follower_view(self, vid: str, snap: Snapshot | None) -> pursuer_rules.FollowerView | None:
        if snap is None or snap.ego is None:
            return None
        lane_id = self.ls.vehicle.getLaneID(vid)
        if lane_id not in self.net.lanes:
            return None
        return pursuer_rules.run_follower_view(self.net, lane_id, self.ls.vehicle.getLanePosition(vid), snap.ego,
                                               self.scenario.ego.length_m, self.scenario.ego.width_m)

    def _drive_pursuers(self, t: float, snap: Snapshot | None) -> None:
        ls = self.ls
        present = set(ls.vehicle.getIDList())
        for i in self._spawned:
            vid = f"pursuer{i}"
            if vid not in present:
                continue
            p = self.scenario.pursuers[i]
            lane_id = ls.vehicle.getLaneID(vid)
            limit = self.net.lane(lane_id).speed_limit if lane_id in self.net.lanes else 50.0
            v = pursuer_rules.next_speed(p, t - p.spawn_time_s, self._pursuer_speed[i], limit,
                                         self.scenario.odd, self.dt, self._follower_view(vid, snap),
                                         self._observed_behind(vid, self._pursuer_speed[i]))
            self._pursuer_speed[i] = v
            ls.vehicle.setSpeed(vid, v)

    def _observed_behind(self, vid: str, speed: float) -> bool:
        """Whether a vehicle other than the ego follows ``vid`` within the distance in which
        its braking at d_obs could matter (its stopping distance at d_obs, plus 20 m)."""
        follower = self.ls.vehicle.getFollower(vid, FOLLOWER_LOOKBACK_M)
        if not follower or follower[0] in ("", EGO_ID):
            return False
        u = self.ls.vehicle.getSpeed(follower[0])
        return follower[1] <= u * u / (2 * max(self.scenario.odd.d_obs, 0.1)) + 20.0

    def step(self, cmd: EgoCommand, last: Snapshot | None = None) -> Snapshot:
        """Apply the ego command, drive the pursuers, advance SUMO by one step."""
        t0 = time.perf_counter()
        t_next = self.time + self.dt
        self._spawn_due(t_next)
        self._drive_pursuers(self.time, last)
        self.move_ego(cmd)
        t1 = time.perf_counter()
        self.ls.simulationStep()
        self._drop_refused()
        t2 = time.perf_counter()
        snap = self.snapshot()
        t3 = time.perf_counter()
        self._count_decel_violations(snap)
        spent = self.step_seconds
        spent["sumo_step"] += t2 - t1
        spent["snapshot"] += t3 - t2
        spent["actuation"] += (t1 - t0) + (time.perf_counter() - t3)
        return snap

    def _count_decel_violations(self, snap: Snapshot) -> None:
        """Every vehicle other than the ego, the pursuers and the parked ones that braked
        harder than d_obs over the last step without the ego as its leader (then the follower
        duty, up to d_max, binds it) counts once per step: the run left the ODD's world
        (``obs_decel_violations``). Speeds come from the step's snapshot; SUMO is asked for a
        leader only when one braked that hard."""
        ls, odd, others = self.ls, self.scenario.odd, snap.others
        speeds = {}
        for vid, kind, v in zip(others.ids, others.kind, others.speed.tolist()):
            if kind in (VehicleKind.PURSUER, VehicleKind.PARKED):
                continue
            speeds[vid] = v
            before = self._prev_speed.get(vid)
            if before is None or (before - v) / self.dt <= odd.d_obs + DECEL_TOL_MPS2:
                continue
            leader = ls.vehicle.getLeader(vid, FOLLOWER_LOOKBACK_M)
            if leader and leader[0] == EGO_ID:
                continue
            self.obs_decel_violations += 1
            if self.first_violation is None:
                self.first_violation = (self.time, vid, (before - v) / self.dt)
        self._prev_speed = speeds

    # -- observation -------------------------------------------------------------------------
    def snapshot(self) -> Snapshot:
        ls = self.ls
        ids = [v for v in ls.vehicle.getIDList() if v != EGO_ID]
        n = len(ids)
        arr = np.zeros((8, n))  # x, y, z, angle, speed, length, width, lane_s
        lanes, kinds = [], []
        for k, vid in enumerate(ids):
            x, y, z = ls.vehicle.getPosition3D(vid)
            if vid not in self.dims:
                self.dims[vid] = (ls.vehicle.getLength(vid), ls.vehicle.getWidth(vid))
            length, width = self.dims[vid]
            lane = ls.vehicle.getLaneID(vid)
            if lane in self.net.lanes:
                front = float(self.net.lane(lane).centre.from_3d_length(ls.vehicle.getLanePosition(vid)))
                lane_s = front - length / 2
            else:
                lane_s = np.nan
            arr[:, k] = (x, y, z, ls.vehicle.getAngle(vid), ls.vehicle.getSpeed(vid), length, width, lane_s)
            lanes.append(lane)
            kinds.append(self.kinds.get(vid, VehicleKind.BACKGROUND))
        if n == 0:
            others = VehicleArrays.empty()
        else:
            yaw = yaw_from_sumo(arr[3])
            # SUMO reports the front bumper; occsim uses the footprint centre
            cx = arr[0] - arr[5] / 2 * np.cos(yaw)
            cy = arr[1] - arr[5] / 2 * np.sin(yaw)
            others = VehicleArrays(tuple(ids), tuple(kinds), cx, cy, arr[2].copy(), yaw, arr[4].copy(),
                                   arr[5].copy(), arr[6].copy(), tuple(lanes), arr[7].copy())
        ego = None
        if EGO_ID in ls.vehicle.getIDList():
            x, y, z = ls.vehicle.getPosition3D(EGO_ID)
            yaw = float(yaw_from_sumo(ls.vehicle.getAngle(EGO_ID)))
            half = self.scenario.ego.length_m / 2
            ego = EgoPose(x - half * math.cos(yaw), y - half * math.sin(yaw), z, yaw,
                          ls.vehicle.getSpeed(EGO_ID), ls.vehicle.getLaneID(EGO_ID))
        sumo_coll = tuple(sorted({c.victim if c.collider == EGO_ID else c.collider
                                  for c in ls.simulation.getCollisions()
                                  if EGO_ID in (c.collider, c.victim)}))
        signals = {i: ls.trafficlight.getRedYellowGreenState(i) for i in self.signal_ids}
        return Snapshot(t=self.time, ego=ego, others=others, sumo_collisions=sumo_coll, signals=signals)

    def static_polygons(self) -> list[np.ndarray]:
        """Building-type polygons from the additional files, as (K, 2) arrays (cached)."""
        if self._static_polygons is None:
            polys = []
            for pid in self.ls.polygon.getIDList():
                shape = np.asarray(self.ls.polygon.getShape(pid), dtype=float)
                if len(shape) >= 3:
                    polys.append(shape[:, :2])
            self._static_polygons = polys
        return self._static_polygons
