"""One episode: SUMO step -> snapshot -> sense -> plan -> ego command, logged per tick."""

from __future__ import annotations

import math
import time
from functools import lru_cache
from dataclasses import dataclass
from typing import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from occsim.game.ego import EgoLimits, EgoState
from occsim.planning.base import Observation, PlannerKind
from occsim.planning.registry import make_planner
from occsim.road.route import Route, build_route
from occsim.scenarios.model import Scenario
from occsim.scenarios.network_check import cached_network
from occsim.road.footprint import gaps, overlaps, rectangle_corners
from occsim.sim.harness import EgoCommand, Harness
from occsim.sim.snapshot import Snapshot, VehicleKind
from occsim.episode.metrics import summarise
from occsim.episode.scene import SCENE_COLUMNS, scene_records
from occsim.episode.trace import TraceRow, trace_frame
from occsim.episode.sensing import ObservationTracker, SensingContext, pursuer_mask, sense
from occsim.game.closed_loop import GameContext
from occsim.road.lane_graph import lanes_of_interest
from occsim.planning.context import PlanningContext
from occsim.hidden.hidden_set import HiddenSet
from occsim.hidden.queries import contains_vehicle, draw_state

@dataclass(frozen=True, eq=False)
class EpisodeResult:
    """Attributes:
        summary: the flat summary object (summary.json).
        trace: one row per tick (trace.parquet, columns ``trace.TRACE_COLUMNS``).
        scene: with ``record_scene``, one row per tick and other vehicle (columns
            ``scene.SCENE_COLUMNS``: poses for bird's-eye animations); otherwise None.
    """

    summary: dict
    trace: pd.DataFrame
    scene: pd.DataFrame | None = None


def route_speed_limit(route: Route, net, s: float) -> float:
    lane_id, _ = route.lane_at(s)
    return net.lane(lane_id).speed_limit


def ego_command(route: Route, state: EgoState) -> EgoCommand:
    xy = route.path.position(state.s, state.l)
    yaw = float(route.path.heading(state.s))
    if state.v_lon > 1e-3 or abs(state.v_lat) > 1e-3:
        yaw += math.atan2(state.v_lat, max(state.v_lon, 1e-3))
    return EgoCommand(float(xy[0]), float(xy[1]), yaw, math.hypot(state.v_lon, state.v_lat))


def first_junction_s(route: Route, net) -> float | None:
    for k, lid in enumerate(route.lane_ids):
        if net.lane(lid).is_internal:
            return float(route.lane_start_s[k])
    return None


def crest_s(route: Route) -> float | None:
    z = route.path.z
    if np.ptp(z) < 1e-6:
        return None
    return float(route.path.s[int(np.argmax(z))])


def _contacts(snap: Snapshot, ego_len: float, ego_w: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(ego corners, others' corners, overlap mask) from SUMO's reported poses."""
    e = snap.ego
    ego = rectangle_corners(e.x, e.y, e.yaw, ego_len, ego_w)[0]
    o = snap.others
    rects = rectangle_corners(o.x, o.y, o.yaw, o.length, o.width) if len(o) else np.zeros((0, 4, 2))
    return ego, rects, overlaps(ego, rects)


@lru_cache(maxsize=4)
def _game_context(net_file: Path, edges: tuple[str, ...], odd, limits) -> GameContext:
    """The closed-loop game's tables depend only on these; a worker process running many
    episodes of one scenario family builds them once."""
    net = cached_network(net_file)
    route = build_route(net, edges)
    return GameContext.build(net, route, lanes_of_interest(net, route), odd=odd, limits=limits)


def _scripted_route_s(route: Route, snap: Snapshot) -> dict[str, float]:
    """Route arc length of the centre of every scripted vehicle on the route corridor."""
    out = {}
    o = snap.others
    for k, kind in enumerate(o.kind):
        if kind is VehicleKind.SCRIPTED:
            s, l = route.path.project(np.array([o.x[k], o.y[k]]))
            if abs(float(l)) < 2.0:
                out[o.ids[k]] = float(s)
    return out


def overtook(route: Route, first: Snapshot, last: Snapshot, start_s: float, end_s: float, end_l: float,
             ego_length: float, lane_half_free: float) -> bool | None:
    """Whether the ego passed every scripted vehicle that started ahead of it on its route and
    ended back in its own lane; None when no scripted vehicle started ahead."""
    before = {k: s for k, s in _scripted_route_s(route, first).items() if s > start_s}
    if not before:
        return None
    after = _scripted_route_s(route, last)
    lengths = dict(zip(last.others.ids, last.others.length))
    passed = all(k in after and end_s - ego_length / 2 > after[k] + lengths[k] / 2 for k in before)
    return bool(passed and abs(end_l) <= lane_half_free)


def run_episode(scenario: Scenario, planner_kind: PlannerKind, seed: int = 0,
                fcd_file: Path | None = None, record_scene: bool = False,
                observer: Callable[[Observation, PlanningContext], None] | None = None) -> EpisodeResult:
    """Run one episode. ``observer``, if given, sees what the planner sees at every planning
    tick (for figures that need the hidden set or the game, which the trace does not keep)."""
    wall0 = time.perf_counter()
    net = cached_network(scenario.net_file)
    route = build_route(net, scenario.ego.route)
    limits = EgoLimits(length=scenario.ego.length_m, width=scenario.ego.width_m)
    state = EgoState(s=scenario.ego.start_s, l=0.0, v_lon=scenario.ego.start_speed_mps)
    rows: list[TraceRow] = []
    scene_rows: list[tuple] = []
    extra = ("--fcd-output", str(fcd_file)) if fcd_file else ()
    harness = Harness(scenario, net, route, seed=seed)
    harness.session.extra_args = extra
    sumo_partners: set[str] = set()
    with harness as h:
        snap = h.snapshot()
        first_snap = snap
        game = _game_context(scenario.net_file, tuple(scenario.ego.route), scenario.odd, limits)
        sensing = SensingContext.build(scenario, net, route, h.static_polygons(), graph=game.graph)
        planning = PlanningContext.build(net, route, sensing.graph, odd=scenario.odd, limits=limits,
                                         horizon_steps=scenario.planner.horizon_steps,
                                         step_s=scenario.planner.step_s, statics=sensing.statics,
                                         terrain=sensing.terrain, sensor_height=scenario.sensor.height_m,
                                         sensor_range=scenario.sensor.range_m,
                                         game=game)
        planner = make_planner(planner_kind, planning)
        tracker = ObservationTracker(sensing, net)
        perceived = sense(sensing, snap)
        hidden = HiddenSet.initial(sensing.graph, perceived.cleared, snap.t, scenario.odd)
        # a pursuer present from t = 0 is admissible wherever it is: nothing was known before
        admissible: dict[int, bool] = {i: True for i in h.spawn_states}
        dt = h.dt
        mode = "open_loop"
        while True:
            ego_c, rects, hit = _contacts(snap, limits.length, limits.width)
            pursuer = pursuer_mask(snap)
            gap = float(np.min(gaps(ego_c, rects[pursuer]))) if pursuer.any() else float("nan")
            sumo_partners.update(snap.sumo_collisions)
            if record_scene:
                scene_rows.extend(scene_records(snap))
            done = snap.t >= scenario.duration_s - 1e-9 or state.s >= scenario.ego.goal_s
            decision = None
            plan_ms = 0.0
            if not done:
                detected, obstacles, adversaries = tracker.update(snap, perceived.detected)
                state = EgoState(s=state.s, l=state.l, v_lon=state.v_lon, v_lat=state.v_lat, t=snap.t)
                obs = Observation(t=snap.t, ego=state, speed_limit=planning.speed_limit(state.s),
                                  obstacles=obstacles, adversaries=adversaries, hidden=hidden, detected=detected,
                                  visibility=perceived.visibility)
                if observer is not None:
                    observer(obs, planning)
                t0 = time.perf_counter()
                decision = planner.tick(obs, dt)
                plan_ms = (time.perf_counter() - t0) * 1e3
                mode = decision.mode.value
            replanned = decision is not None and "nodes_expanded" in decision.info
            rows.append(TraceRow(
                t=snap.t, s=state.s, l=state.l, x=snap.ego.x, y=snap.ego.y, yaw=snap.ego.yaw, v_lon=state.v_lon,
                v_lat=state.v_lat, a_lon=decision.a_lon if decision else 0.0,
                a_lat=decision.a_lat if decision else 0.0, mode=mode, plan_ms=plan_ms,
                visible_fraction=perceived.visibility.visible_fraction, hidden_len_m=hidden.total_length(),
                pursuer_visible=bool((perceived.detected & pursuer).any()), gap_to_pursuer_m=gap,
                collided=bool(hit.any()),
                collision_with=",".join(np.asarray(snap.others.ids)[hit]) if hit.any() else "",
                sumo_collision=bool(snap.sumo_collisions), replanned=replanned,
                nodes_expanded=int(decision.info.get("nodes_expanded", 0)) if decision else 0,
                plan=decision.plan.ravel().tolist() if replanned else []))
            if done:
                break
            state = decision.next_state
            if state.s >= route.length - limits.length:
                break  # the route ends: nothing more to drive
            ahead = None
            for i in h.due_pursuers(snap.t + dt, in_hidden_set=True):
                ahead = ahead or hidden.propagate(dt)
                p = scenario.pursuers[i]
                lane = net.lane(p.lane)
                drawn = draw_state(ahead.as_arrays(), sensing.graph.index(p.lane), p.length_m, p.pos_frac,
                                   p.speed_frac if p.speed_frac is not None else 1.0,
                                   scenario.odd.v_max(lane.speed_limit))
                if drawn is None:
                    h.skip_pursuer(i)
                else:
                    h.spawn_pursuer(i, *drawn)
                    admissible[i] = True
            fixed = h.due_pursuers(snap.t + dt, in_hidden_set=False)
            snap = h.step(ego_command(route, state), snap)
            perceived = sense(sensing, snap)
            now_seen = {snap.others.ids[k] for k in np.flatnonzero(perceived.detected)}
            lost = tracker.lost(now_seen, dt, scenario.odd, planning.game.lane_vmax)
            if fixed or len(lost):
                before = hidden.propagate(dt).insert(lost)
                for i in fixed:
                    p = scenario.pursuers[i]
                    admissible[i] = (p.lane in sensing.graph.lane_ids and contains_vehicle(
                        before.as_arrays(), sensing.graph.index(p.lane), p.pos_m, p.length_m, p.speed_mps))
                hidden = before.observe(perceived.cleared)
            else:
                hidden = hidden.step(dt, perceived.cleared)
    trace = trace_frame(rows)
    summary = {"scenario": scenario.name, "variant": scenario.variant, "planner": planner_kind.value,
               "seed": int(seed)}
    summary.update(summarise(trace, start_s=scenario.ego.start_s, goal_s=scenario.ego.goal_s,
                             junction_s=first_junction_s(route, net), crest_s=crest_s(route),
                             ego_length=limits.length,
                             overtaken=overtook(route, first_snap, snap, scenario.ego.start_s, state.s, state.l,
                                                limits.length,
                                                (net.lane(route.lane_at(state.s)[0]).width - limits.width) / 2)))
    hit_ids = [c for c in trace["collision_with"] if c]
    summary["collision_with"] = hit_ids[0] if hit_ids else ""
    summary["sumo_collisions"] = len(sumo_partners)
    summary["pursuers_spawned"] = len(admissible)
    summary["pursuer_admissible"] = all(admissible.values()) if admissible else None
    summary["wall_s"] = time.perf_counter() - wall0
    scene = pd.DataFrame.from_records(scene_rows, columns=SCENE_COLUMNS) if record_scene else None
    return EpisodeResult(summary=summary, trace=trace, scene=scene)
