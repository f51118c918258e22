"""One episode: SUMO step -> snapshot -> sense -> plan -> ego command, logged per tick."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from occsim.episode.consistency import SurpriseLog
from occsim.episode.metrics import overtake_time, summarise
from occsim.episode.overlays import Overlays
from occsim.episode.scene import SCENE_COLUMNS, scene_records
from occsim.episode.sensing import ObservationTracker, SensorFrame, pursuer_mask, sense
from occsim.episode.setup import EpisodeContext
from occsim.episode.timing import EpisodeTimings, StageClock
from occsim.episode.trace import TraceRow, trace_frame
from occsim.game.ego import EgoState
from occsim.game.follower_binding import bind_followers
from occsim.game.signals import SignalObeyer, signal_state
from occsim.hidden.hidden_set import HiddenSet
from occsim.planning.base import Decision, Observation, Planner, PlannerKind
from occsim.planning.context import PlanningContext
from occsim.planning.registry import make_planner, planner_name
from occsim.road.footprint import gaps, overlaps, rectangle_corners
from occsim.road.route import Route, build_route
from occsim.road.signals import route_signals
from occsim.scenarios.model import Scenario
from occsim.scenarios.network_check import cached_network
from occsim.sim.harness import EgoCommand, Harness
from occsim.sim.session import Backend
from occsim.sim.snapshot import Snapshot, VehicleKind
from occsim.sim.spawning import placed_admissible, spawn_from_hidden_set


@dataclass(frozen=True, eq=False)
class EpisodeResult:
    """Attributes:
        summary: the flat summary object (summary.json).
        trace: one row per tick (trace.parquet, columns ``trace.TRACE_COLUMNS``).
        scene: with ``record_scene``, one row per tick and other vehicle (columns
            ``scene.SCENE_COLUMNS``: poses for bird's-eye animations); otherwise None.
        timings: where the episode's wall time went, by stage of the tick
            (``timing.EpisodeTimings``; kept out of the summary and the trace).
    """

    summary: dict
    trace: pd.DataFrame
    scene: pd.DataFrame | None = None
    timings: EpisodeTimings | None = None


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


def ahead_of_ego(route: Route, first: Snapshot, start_s: float) -> dict[str, float]:
    """id -> length [m] of every scripted vehicle that started ahead of the ego on its route."""
    lengths = dict(zip(first.others.ids, first.others.length))
    return {k: float(lengths[k]) for k, s in _scripted_route_s(route, first).items() if s > start_s}


def _ahead_row(route: Route, snap: Snapshot, ahead: dict[str, float]) -> list[float]:
    """Route arc length of the centre of each of ``ahead`` now (NaN when off the corridor)."""
    now = _scripted_route_s(route, snap)
    return [now.get(k, math.nan) for k in ahead]


def overtook(route: Route, first: Snapshot, last: Snapshot, start_s: float, end_s: float, end_l: float,
             ego_length: float, lane_half_free: float) -> bool | None:
    """Whether the ego passed every scripted vehicle that started ahead of it on its route and
    ended back in its own lane; None when no scripted vehicle started ahead (the condition of
    ``metrics.overtake_time`` at the last tick)."""
    ahead = ahead_of_ego(route, first, start_s)
    if not ahead:
        return None
    t = overtake_time(np.zeros(1), np.array([end_s]), np.array([end_l]), ego_length, np.array([lane_half_free]),
                      np.array([_ahead_row(route, last, ahead)]), np.array(list(ahead.values())))
    return bool(math.isfinite(t))


Observer = Callable[[Observation, PlanningContext], None]


@dataclass(frozen=True)
class GuiOptions:
    """What the GUI backend shows.

    Attributes:
        layers: overlay layers drawn each tick (of ``sim.gui.LAYERS``: fov, hidden, danger).
        delay_ms: sumo-gui's delay per 0.1 s step [ms] (100: real time).
        screenshot: file sumo-gui writes its view to (PNG), or None.
        screenshot_t: episode time of the screenshot [s].
    """

    layers: tuple[str, ...] = ("fov", "hidden", "danger")
    delay_ms: float = 100.0
    screenshot: Path | None = None
    screenshot_t: float = 4.0


class _Episode:
    """The running state of one episode between ticks: the last snapshot and sensor frame,
    the ego's state, the tracked hidden set, and what is logged."""

    def __init__(self, ctx: EpisodeContext, harness: Harness, planner: Planner, record_scene: bool,
                 observer: Observer | None, gui: GuiOptions | None = None):
        self.ctx, self.h, self.planner = ctx, harness, planner
        self.clock = StageClock()
        self.record_scene, self.observer = record_scene, observer
        view = harness.gui_view(gui.layers) if gui is not None else None
        self.overlays = Overlays(view, ctx.sensing, ctx.planning.game) if view is not None else None
        self.gui = gui
        self.shot_taken = False
        sc = ctx.scenario
        self.state = EgoState(s=sc.ego.start_s, l=0.0, v_lon=sc.ego.start_speed_mps)
        self.snap = self.first_snap = harness.snapshot()
        self.tracker = ObservationTracker(ctx.sensing, ctx.net)
        self.frame: SensorFrame = sense(ctx.sensing, self.snap)
        self.hidden = HiddenSet.initial(ctx.sensing.graph, self.frame.cleared, self.snap.t, sc.odd)
        # the follower flags from the ego's true pose, every tick (docs/DESIGN.md §1.2, duty history)
        self.hidden = bind_followers(self.hidden, self.state, ctx.planning.game)
        # a pursuer present from t = 0 is admissible wherever it is: nothing was known before
        self.admissible: dict[int, bool] = {i: True for i in harness.spawn_states}
        self.mode = "open_loop"
        self.surprises = SurpriseLog()
        self.signals = SignalObeyer(route_signals(ctx.net, ctx.route), ctx.limits)
        self.surprised = True
        self.rows: list[TraceRow] = []
        self.scene_rows: list[tuple] = []
        self.sumo_partners: set[str] = set()
        # per tick, for overtake_time_s: where the scripted vehicles that started ahead are,
        # and half the free width of the ego's lane
        self.ahead = ahead_of_ego(ctx.route, self.first_snap, sc.ego.start_s)
        self.ahead_rows: list[list[float]] = []
        self.lane_half_free: list[float] = []

    def run(self) -> None:
        """Tick until the scenario's duration, the goal or the route's end."""
        route, limits = self.ctx.route, self.ctx.limits
        while True:
            sc = self.ctx.scenario
            done = self.snap.t >= sc.duration_s - 1e-9 or self.state.s >= sc.ego.goal_s
            decision, plan_ms = (None, 0.0) if done else self._decide()
            self._record(decision, plan_ms)
            if done:
                break
            self.state = decision.next_state
            if self.state.s >= route.length - limits.length:
                break  # the route ends: nothing more to drive
            self._advance()

    def _decide(self) -> tuple[Decision, float]:
        """This tick's observation (the tracker's split of the detected vehicles, the hidden
        set) and the planner's decision on it, with the planner's wall time [ms]."""
        snap, s = self.snap, self.state
        t = time.perf_counter()
        detected, obstacles, adversaries = self.tracker.update(snap, self.frame.detected)
        # a red or yellow light the ego must stop at is a wall in every planner's obstacles
        lines = self.signals.stop_lines(snap.signals, s.s + self.ctx.limits.length / 2, s.v_lon)
        if lines:
            walls = SignalObeyer.walls(lines, self.ctx.planning.graph, snap.t)
            detected, obstacles = detected.plus(walls), obstacles.plus(walls)
        self.surprises.record(snap.t, detected, obstacles)
        self.state = EgoState(s=s.s, l=s.l, v_lon=s.v_lon, v_lat=s.v_lat, t=snap.t)
        obs = Observation(t=snap.t, ego=self.state, speed_limit=self.ctx.planning.speed_limit(self.state.s),
                          obstacles=obstacles, adversaries=adversaries, hidden=self.hidden, detected=detected,
                          visibility=self.frame.visibility, stop_s=SignalObeyer.stop_s(lines))
        self.clock.lap("tracking", t)
        if self.observer is not None:
            self.observer(obs, self.ctx.planning)
        if self.overlays is not None:
            self._draw(obs)
        t0 = time.perf_counter()
        decision = self.planner.tick(obs, self.h.dt)
        spent = time.perf_counter() - t0
        self.clock.add("planning", spent)
        plan_ms = spent * 1e3
        self.mode = decision.mode.value
        self.surprised = self.surprises.surprised(float(decision.info.get("plan_t0", math.nan)), snap.t)
        return decision, plan_ms

    def _draw(self, obs: Observation) -> None:
        """The overlays of this tick, and the screenshot when its time has come (sumo-gui
        writes it when it renders the next step, so it shows this tick's overlays)."""
        self.overlays.draw(obs, self.snap)
        gui = self.gui
        if gui.screenshot is not None and not self.shot_taken and obs.t >= gui.screenshot_t - 1e-9:
            self.overlays.view.screenshot(gui.screenshot)
            self.shot_taken = True

    def _record(self, decision: Decision | None, plan_ms: float) -> None:
        """The trace row of this tick: the state at t and the decision taken at t."""
        snap, state, limits = self.snap, self.state, self.ctx.limits
        t = time.perf_counter()
        ego_c, rects, hit = _contacts(snap, limits.length, limits.width)
        pursuer = pursuer_mask(snap)
        gap = float(np.min(gaps(ego_c, rects[pursuer]))) if pursuer.any() else float("nan")
        t = self.clock.lap("collision", t)
        self.sumo_partners.update(snap.sumo_collisions)
        if self.record_scene:
            self.scene_rows.extend(scene_records(snap))
        if self.ahead:
            self.ahead_rows.append(_ahead_row(self.ctx.route, snap, self.ahead))
            self.lane_half_free.append(self._lane_half_free(state.s))
        replanned = decision is not None and "nodes_expanded" in decision.info
        self.rows.append(TraceRow(
            t=snap.t, s=state.s, l=state.l, x=snap.ego.x, y=snap.ego.y, yaw=snap.ego.yaw, v_lon=state.v_lon,
            v_lat=state.v_lat, a_lon=decision.a_lon if decision else 0.0,
            a_lat=decision.a_lat if decision else 0.0, mode=self.mode, plan_ms=plan_ms,
            visible_fraction=self.frame.visibility.visible_fraction, hidden_len_m=self.hidden.total_length(),
            pursuer_visible=bool((self.frame.detected & pursuer).any()), gap_to_pursuer_m=gap,
            collided=bool(hit.any()),
            collision_with=",".join(np.asarray(snap.others.ids)[hit]) if hit.any() else "",
            sumo_collision=bool(snap.sumo_collisions), replanned=replanned,
            nodes_expanded=int(decision.info.get("nodes_expanded", 0)) if decision else 0,
            plan=decision.plan.ravel().tolist() if replanned else [],
            verify_failed=bool(decision.info.get("verify_failed", False)) if decision else False,
            plan_t0=float(decision.info.get("plan_t0", math.nan)) if decision else math.nan,
            surprised=self.surprised if decision else True, n_observed=int(np.count_nonzero(self.frame.detected)),
            signal=self._next_signal(state.s + limits.length / 2)))
        self.clock.lap("trace", t)

    def _advance(self) -> None:
        """Spawn the pursuers due, step SUMO with the ego's next state, sense, and bring the
        hidden set to the new time."""
        h, dt, graph, clock = self.h, self.h.dt, self.ctx.sensing.graph, self.clock
        t = time.perf_counter()
        t_next = self.snap.t + dt
        for i in spawn_from_hidden_set(h, t_next, lambda: self.hidden.propagate(dt), graph):
            self.admissible[i] = True
        fixed = h.due_pursuers(t_next, in_hidden_set=False)
        t = clock.lap("hidden_set", t)
        command = ego_command(self.ctx.route, self.state)
        clock.lap("actuation", t)
        self.snap = h.step(command, self.snap)   # its own parts: Harness.step_seconds
        self.frame = sense(self.ctx.sensing, self.snap, clock)
        t = time.perf_counter()
        now_seen = {self.snap.others.ids[k] for k in np.flatnonzero(self.frame.detected)}
        lost = self.tracker.lost(now_seen, dt, self.ctx.scenario.odd, self.ctx.planning.game.lane_vmax)
        if fixed or len(lost):
            # the scripted pursuers entering now are judged against the set before this
            # step's observation (which may see them)
            before = self.hidden.propagate(dt).insert(lost)
            for i in fixed:
                self.admissible[i] = placed_admissible(h, i, before, graph)
            self.hidden = before.observe(self.frame.cleared)
        else:
            self.hidden = self.hidden.step(dt, self.frame.cleared)
        self.hidden = bind_followers(self.hidden, self.state, self.ctx.planning.game)
        clock.lap("hidden_set", t)

    def _next_signal(self, s_front: float) -> str:
        ahead = [sig for sig in self.signals.signals if sig.s_line >= s_front]
        return signal_state(self.snap.signals, ahead[0]) if ahead else ""

    def _lane_half_free(self, s: float) -> float:
        """Half the free width [m] of the ego's lane at route arc length ``s``."""
        return (self.ctx.net.lane(self.ctx.route.lane_at(s)[0]).width - self.ctx.limits.width) / 2

    def overtake_time(self, trace: pd.DataFrame) -> float:
        """``metrics.overtake_time`` over the recorded ticks (NaN with nothing ahead)."""
        if not self.ahead:
            return math.nan
        return overtake_time(trace["t"].to_numpy(), trace["s"].to_numpy(), trace["l"].to_numpy(),
                             self.ctx.limits.length, np.array(self.lane_half_free), np.array(self.ahead_rows),
                             np.array(list(self.ahead.values())))

    def summary(self, planner: str, seed: int, trace: pd.DataFrame) -> dict:
        ctx, sc, state = self.ctx, self.ctx.scenario, self.state
        route, net, limits = ctx.route, ctx.net, ctx.limits
        summary = {"scenario": sc.name, "variant": sc.variant, "planner": planner, "seed": int(seed)}
        lane_half_free = self._lane_half_free(state.s)
        summary.update(summarise(trace, start_s=sc.ego.start_s, goal_s=sc.ego.goal_s,
                                 junction_s=first_junction_s(route, net), crest_s=crest_s(route),
                                 ego_length=limits.length,
                                 overtaken=overtook(route, self.first_snap, self.snap, sc.ego.start_s, state.s,
                                                    state.l, limits.length, lane_half_free),
                                 overtaken_time_s=self.overtake_time(trace)))
        hit_ids = [c for c in trace["collision_with"] if c]
        summary["collision_with"] = hit_ids[0] if hit_ids else ""
        summary["sumo_collisions"] = len(self.sumo_partners)
        # a pursuer SUMO refused to insert never drove: it neither counts nor decides admissibility
        spawned = {i: a for i, a in self.admissible.items() if i not in self.h.refused}
        summary["pursuers_spawned"] = len(spawned)
        summary["pursuer_admissible"] = all(spawned.values()) if spawned else None
        summary["pursuers_refused"] = len(self.h.refused)
        summary["obs_decel_violations"] = int(self.h.obs_decel_violations)
        summary["initial_vehicles"] = int(self.h.initial_vehicles)
        summary["observed_max"] = int(trace["n_observed"].max()) if len(trace) else 0
        summary["signal_red_entries"] = int(self.signals.red_entries)
        return summary


def run_episode(scenario: Scenario, planner_kind: str | PlannerKind, seed: int = 0,
                fcd_file: Path | None = None, record_scene: bool = False,
                observer: Observer | None = None, backend: Backend = Backend.LIBSUMO,
                gui: GuiOptions | None = None) -> EpisodeResult:
    """Run one episode. ``observer``, if given, sees what the planner sees at every planning
    tick (for figures that need the hidden set or the game, which the trace does not keep).
    ``planner_kind`` is a planner name: a built-in kind, an entry point of ``occsim.planners``
    or ``package.module:ClassName`` (``planning.registry``). ``backend`` chooses libsumo or
    TraCI (headless sumo, or sumo-gui with the overlays and screenshot of ``gui``); the
    trace is the same on each (timing columns aside)."""
    planner = planner_name(planner_kind)
    wall0 = time.perf_counter()
    net = cached_network(scenario.net_file)
    route = build_route(net, scenario.ego.route)
    sumo_args = ("--fcd-output", str(fcd_file)) if fcd_file else ()
    backend = Backend(backend)
    gui = (gui or GuiOptions()) if backend is Backend.GUI else None
    with Harness(scenario, net, route, seed=seed, sumo_args=sumo_args, backend=backend,
                 gui_delay_ms=gui.delay_ms if gui else 100.0) as h:
        ctx = EpisodeContext.build(scenario, net, route, h.static_polygons())
        episode = _Episode(ctx, h, make_planner(planner, ctx.planning), record_scene, observer, gui)
        setup_end = time.perf_counter()
        episode.run()
        loop_end = time.perf_counter()
        # the harness timed its own parts of every step
        for stage, seconds in h.step_seconds.items():
            episode.clock.add(stage, seconds)
    t = time.perf_counter()
    trace = trace_frame(episode.rows)
    t_trace = episode.clock.lap("trace", t) - t
    summary = episode.summary(planner, seed, trace)
    wall_end = time.perf_counter()
    summary["wall_s"] = wall_end - wall0
    timings = EpisodeTimings.from_parts(ticks=len(episode.rows), wall_s=wall_end - wall0,
                                        setup_s=setup_end - wall0,
                                        finish_s=(wall_end - loop_end) - t_trace,
                                        stages=episode.clock.seconds)
    scene = pd.DataFrame.from_records(episode.scene_rows, columns=SCENE_COLUMNS) if record_scene else None
    return EpisodeResult(summary=summary, trace=trace, scene=scene, timings=timings)
