"""Bird's-eye snapshots with the game drawn in (the paper's Fig. 8): at chosen times of one
episode, the road, buildings and vehicles, the ego's field of view, the tracked hidden set
and the danger zone of the ego's state.

The hidden set and the danger zone are not in the trace, so the episode is simulated again
here (same scenario, planner and seed: the same episode) with an observer that keeps what
the planner saw at the chosen ticks.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from occsim.episode.overlays import danger_intervals
from occsim.game.ego import EgoState
from occsim.game.observed import Observed
from occsim.planning.base import PlannerKind
from occsim.scenarios.model import Scenario


@dataclass(frozen=True, eq=False)
class GameMoment:
    """What the planner saw at one tick.

    Attributes:
        t: time [s].
        ego: the ego's Frenet state.
        hidden: the tracked hidden set: (lane id, rear end, front end) per shadow [m].
        obstacles: the observed vehicles.
        danger: lane id -> (P, 2) pursuer rear intervals [m] (lane arc length) from which a
            pursuer at the lane's top speed could catch the ego whatever it does.
    """

    t: float
    ego: EgoState
    hidden: tuple[tuple[str, float, float], ...]
    obstacles: Observed
    danger: dict[str, np.ndarray]


def capture(scenario: Scenario, planner: PlannerKind, times: tuple[float, ...], seed: int = 0
            ) -> tuple[list[GameMoment], pd.DataFrame, pd.DataFrame]:
    """Run the episode and keep the game at the ticks nearest to ``times``; also returns the
    trace and the scene record (other vehicles' poses)."""
    from occsim.episode.loop import run_episode

    wanted = sorted(times)
    kept: list[GameMoment] = []

    def observe(obs, planning) -> None:
        if len(kept) < len(wanted) and obs.t >= wanted[len(kept)] - 1e-6:
            game = planning.game
            sh = obs.hidden.as_arrays()
            ids = game.graph.lane_ids
            hidden = tuple((ids[int(k)], float(lo), float(hi)) for k, lo, hi in zip(sh.lane, sh.lo, sh.hi))
            danger = {ids[k]: danger_intervals(obs.ego, obs.obstacles, game, k)
                      for k in sorted(set(int(x) for x in sh.lane))}
            kept.append(GameMoment(t=obs.t, ego=obs.ego, hidden=hidden, obstacles=obs.obstacles, danger=danger))

    result = run_episode(scenario, planner, seed=seed, record_scene=True, observer=observe)
    return kept, result.trace, result.scene


def snapshot_figure(scenario: Scenario, planner: PlannerKind, times: tuple[float, ...], path: Path,
                    title: str = "", view_m: float = 110.0, seed: int = 0) -> Path:
    """One panel per time: road, buildings, vehicles, FOV, hidden set (red) and danger zone
    (hatched); written as PNG."""
    from matplotlib.patches import Patch, Polygon

    from occsim.reporting.animation import _fov, _vehicle_patches, building_polygons
    from occsim.reporting.birdseye import STYLE, draw_birdseye, lane_ribbon
    from occsim.reporting.figures import new_figure
    from occsim.perception.occluders import Occluders
    from occsim.road.footprint import rectangle_corners
    from occsim.scenarios.network_check import cached_network

    moments, trace, scene = capture(scenario, planner, times, seed)
    net = cached_network(scenario.net_file)
    buildings = building_polygons(scenario.additional_files)
    statics = Occluders.from_polygons(buildings) if buildings else Occluders.empty()
    by_time = {round(float(t), 6): g for t, g in scene.groupby("t")} if len(scene) else {}
    fig = new_figure(4.2 * max(len(moments), 1), 4.6)
    axes = fig.subplots(1, max(len(moments), 1), squeeze=False)[0]
    for ax, m in zip(axes, moments):
        k = int(np.searchsorted(trace["t"].to_numpy(dtype=float), m.t - 1e-9))
        ego_row = trace.iloc[k]
        others = by_time.get(round(float(m.t), 6))

        def hidden_layer(a, m=m):
            return [a.add_patch(Polygon(lane_ribbon(net.lane(lid), 1.0, lo, hi), closed=True, **STYLE["hidden"]))
                    for lid, lo, hi in m.hidden]

        def danger_layer(a, m=m):
            return [a.add_patch(Polygon(lane_ribbon(net.lane(lid), 1.0, lo, hi), closed=True, **STYLE["danger"]))
                    for lid, iv in m.danger.items() for lo, hi in iv]

        fov = _fov(others, statics, ego_row["x"], ego_row["y"], scenario.sensor.range_m)
        ego_rect = rectangle_corners(ego_row["x"], ego_row["y"], ego_row["yaw"], scenario.ego.length_m,
                                     scenario.ego.width_m)[0]
        draw_birdseye(ax, net, occluders=statics, fov=fov, hidden=hidden_layer, danger=danger_layer, ego=ego_rect,
                      view=(float(ego_row["x"]), float(ego_row["y"]), view_m / 2))
        _vehicle_patches(ax, others)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"t = {m.t:.1f} s, v = {m.ego.v_lon:.1f} m/s", fontsize=9)
    labels = {"fov": "field of view", "hidden": "hidden set", "danger": "danger zone (pursuer rear, top speed)"}
    handles = [Patch(**{k: v for k, v in STYLE[layer].items() if k != "zorder"}, label=text)
               for layer, text in labels.items()]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8, frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path
