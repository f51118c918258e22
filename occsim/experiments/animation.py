"""A bird's-eye GIF of one episode, drawn from its trace (ego) and scene record (everyone else):
lanes from the network, static occluders, vehicles coloured by role, the ego's trail."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from occsim.experiments.figures import new_figure
from occsim.road.lanes import RoadNetwork
from occsim.sim.collision import rectangle_corners

KIND_COLOUR = {"background": "#4c72b0", "parked": "#555555", "scripted": "#2ca02c", "pursuer": "#d62728"}
EGO_COLOUR = "#ff00aa"


@dataclass(frozen=True)
class AnimationSpec:
    """Attributes:
        frame_dt_s: simulated time between frames [s].
        fps: GIF frames per second (playback speed = fps * frame_dt_s times real time).
        view_m: side of the square window that follows the ego [m].
        size_in: figure side [in] (100 dpi).
    """

    frame_dt_s: float = 0.3
    fps: float = 10.0
    view_m: float = 120.0
    size_in: float = 5.0


def lane_outline(lane, spacing: float = 2.0) -> np.ndarray:
    """(K, 2) closed outline of a lane: its left edge forward, then its right edge back."""
    s = np.linspace(0.0, lane.length, max(2, int(np.ceil(lane.length / spacing)) + 1))
    left = np.asarray(lane.centre.position(s, lane.width / 2))
    right = np.asarray(lane.centre.position(s, -lane.width / 2))
    return np.vstack([left, right[::-1]])


def draw_road(ax, net: RoadNetwork, buildings: list[np.ndarray] = ()) -> None:
    """Lanes, junction areas and building polygons (static background of every frame)."""
    from matplotlib.patches import Polygon

    for shape in net.junction_shapes.values():
        if len(shape) >= 3:
            ax.add_patch(Polygon(shape[:, :2], closed=True, facecolor="#bdbdbd", edgecolor="none", zorder=1))
    for lane in net.lanes.values():
        ax.add_patch(Polygon(lane_outline(lane), closed=True, facecolor="#bdbdbd",
                             edgecolor="white" if not lane.is_internal else "none", linewidth=0.6, zorder=1))
        if not lane.is_internal:
            xy = np.asarray(lane.centre.xy)
            ax.plot(xy[:, 0], xy[:, 1], color="white", linewidth=0.5, linestyle=(0, (4, 4)), zorder=2)
    for poly in buildings:
        ax.add_patch(Polygon(np.asarray(poly)[:, :2], closed=True, facecolor="#8c6d46", edgecolor="#5a4630",
                             zorder=3))


def building_polygons(files) -> list[np.ndarray]:
    """(K, 2) outlines of the ``building`` polygons in SUMO additional files (as the harness
    treats them: static occluders)."""
    import sumolib.shapes.polygon as sumo_polygon

    out = []
    for f in files:
        for poly in sumo_polygon.read(str(f)):
            if poly.type == "building" and len(poly.shape) >= 3:
                out.append(np.asarray(poly.shape, dtype=float)[:, :2])
    return out


def _frame_times(trace: pd.DataFrame, frame_dt_s: float) -> np.ndarray:
    t = trace["t"].to_numpy(dtype=float)
    wanted = np.arange(t[0], t[-1] + 1e-9, frame_dt_s)
    return t[np.unique(np.searchsorted(t, wanted - 1e-9).clip(0, len(t) - 1))]


def animate(trace: pd.DataFrame, scene: pd.DataFrame, net: RoadNetwork, path: Path,
            buildings: list[np.ndarray] = (), title: str = "", ego_size: tuple[float, float] = (4.5, 1.8),
            spec: AnimationSpec = AnimationSpec()) -> Path:
    """Write a GIF of the episode; returns the path. Frames follow the ego."""
    from matplotlib.animation import PillowWriter
    from matplotlib.patches import Patch, Polygon

    fig = new_figure(spec.size_in, spec.size_in)
    fig.set_layout_engine("none")
    ax = fig.add_axes((0.02, 0.02, 0.96, 0.9))
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_facecolor("#e8f0e0")
    draw_road(ax, net, buildings)
    trail, = ax.plot([], [], color=EGO_COLOUR, linewidth=1.2, alpha=0.6, zorder=4)
    legend = [Patch(facecolor=EGO_COLOUR, label="ego")] + [Patch(facecolor=c, label=k) for k, c in KIND_COLOUR.items()]
    ax.legend(handles=legend, loc="lower left", fontsize=7, ncol=5, framealpha=0.8)
    heading = fig.text(0.5, 0.955, "", ha="center", va="center", fontsize=9)
    by_time = {round(float(t), 6): g for t, g in scene.groupby("t")} if len(scene) else {}
    t_all = trace["t"].to_numpy(dtype=float)
    artists: list = []
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = PillowWriter(fps=spec.fps)
    with writer.saving(fig, str(path), dpi=100):
        for t in _frame_times(trace, spec.frame_dt_s):
            for a in artists:
                a.remove()
            artists = []
            k = int(np.searchsorted(t_all, t - 1e-9))
            ego = trace.iloc[k]
            others = by_time.get(round(float(t), 6))
            if others is not None and len(others):
                rects = rectangle_corners(others["x"], others["y"], others["yaw"], others["length"], others["width"])
                for rect, kind in zip(rects, others["kind"]):
                    artists.append(ax.add_patch(Polygon(rect, closed=True, facecolor=KIND_COLOUR.get(kind, "black"),
                                                        edgecolor="black", linewidth=0.4, zorder=5)))
            ego_rect = rectangle_corners(ego["x"], ego["y"], ego["yaw"], *ego_size)[0]
            hit = bool(ego["collided"])
            artists.append(ax.add_patch(Polygon(ego_rect, closed=True, facecolor=EGO_COLOUR,
                                                edgecolor="red" if hit else "black",
                                                linewidth=2.0 if hit else 0.6, zorder=6)))
            trail.set_data(trace["x"].to_numpy()[: k + 1], trace["y"].to_numpy()[: k + 1])
            half = spec.view_m / 2
            ax.set_xlim(ego["x"] - half, ego["x"] + half)
            ax.set_ylim(ego["y"] - half, ego["y"] + half)
            speed = float(np.hypot(ego["v_lon"], ego["v_lat"]))
            heading.set_text(f"{title}   t = {t:4.1f} s   v = {speed:4.1f} m/s   {ego['mode']}"
                             + ("   COLLISION" if hit else ""))
            writer.grab_frame()
    return path
