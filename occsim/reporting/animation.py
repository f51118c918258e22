"""A bird's-eye GIF of one episode, drawn from its trace (ego) and scene record (everyone else):
lanes from the network, buildings, the ego's field of view, vehicles coloured by role, the
ego's trail."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from occsim.reporting.figures import new_figure
from occsim.perception.fov import fov_polygon
from occsim.perception.occluders import Occluders
from occsim.perception.visibility import Sensor
from occsim.road.lanes import RoadNetwork
from occsim.road.footprint import rectangle_corners

KIND_COLOUR = {"background": "#4c72b0", "parked": "#555555", "scripted": "#2ca02c", "pursuer": "#d62728"}
EGO_COLOUR = "#ff00aa"


@dataclass(frozen=True)
class AnimationSpec:
    """Attributes:
        frame_dt_s: simulated time between frames [s] (stretched to keep ``max_frames``).
        max_frames: most frames per GIF (long episodes are sampled more sparsely).
        fps: GIF frames per second (playback speed = fps * frame spacing times real time).
        view_m: side of the square window that follows the ego [m].
        size_in: figure side [in] (100 dpi).
    """

    frame_dt_s: float = 0.3
    max_frames: int = 60
    fps: float = 10.0
    view_m: float = 120.0
    size_in: float = 5.0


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


def _frame_times(trace: pd.DataFrame, frame_dt_s: float, max_frames: int) -> np.ndarray:
    t = trace["t"].to_numpy(dtype=float)
    dt = max(frame_dt_s, (t[-1] - t[0]) / max(max_frames - 1, 1))
    wanted = np.arange(t[0], t[-1] + 1e-9, dt)
    return t[np.unique(np.searchsorted(t, wanted - 1e-9).clip(0, len(t) - 1))]


def _vehicle_patches(ax, others: pd.DataFrame | None) -> list:
    from matplotlib.patches import Polygon

    if others is None or not len(others):
        return []
    rects = rectangle_corners(others["x"], others["y"], others["yaw"], others["length"], others["width"])
    return [ax.add_patch(Polygon(rect, closed=True, facecolor=KIND_COLOUR.get(kind, "black"), edgecolor="black",
                                 linewidth=0.4, zorder=6))
            for rect, kind in zip(rects, others["kind"])]


def _fov(others: pd.DataFrame | None, statics: Occluders, x: float, y: float, range_m: float):
    occ = statics
    if others is not None and len(others):
        occ = statics.with_vehicles(others["x"], others["y"], others["yaw"], others["length"], others["width"])
    return fov_polygon(Sensor(x=float(x), y=float(y), range=range_m), occ)


def animate(trace: pd.DataFrame, scene: pd.DataFrame, net: RoadNetwork, path: Path,
            buildings: list[np.ndarray] = (), title: str = "", ego_size: tuple[float, float] = (4.5, 1.8),
            sensor_range_m: float | None = None, spec: AnimationSpec = AnimationSpec()) -> Path:
    """Write a GIF of the episode and return its path. Frames follow the ego; with
    ``sensor_range_m`` the ego's 2-D field of view (vehicles and buildings as occluders) is
    drawn too. Road, buildings and FOV come from ``birdseye.draw_birdseye``."""
    from matplotlib.animation import PillowWriter
    from matplotlib.patches import Patch

    from occsim.reporting.birdseye import draw_birdseye

    fig = new_figure(spec.size_in, spec.size_in)
    fig.set_layout_engine("none")
    ax = fig.add_axes((0.02, 0.02, 0.96, 0.9))
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_facecolor("#e8f0e0")
    statics = Occluders.from_polygons(list(buildings)) if len(buildings) else Occluders.empty()
    trail, = ax.plot([], [], color=EGO_COLOUR, linewidth=1.2, alpha=0.6, zorder=8)
    legend = [Patch(facecolor=EGO_COLOUR, label="ego")] + [Patch(facecolor=c, label=k) for k, c in KIND_COLOUR.items()]
    ax.legend(handles=legend, loc="lower left", fontsize=7, ncol=5, framealpha=0.8)
    heading = fig.text(0.5, 0.955, "", ha="center", va="center", fontsize=9)
    by_time = {round(float(t), 6): g for t, g in scene.groupby("t")} if len(scene) else {}
    t_all = trace["t"].to_numpy(dtype=float)
    xs, ys = trace["x"].to_numpy(dtype=float), trace["y"].to_numpy(dtype=float)
    artists: list = []
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = PillowWriter(fps=spec.fps)
    with writer.saving(fig, str(path), dpi=100):
        for t in _frame_times(trace, spec.frame_dt_s, spec.max_frames):
            for a in artists:
                a.remove()
            k = int(np.searchsorted(t_all, t - 1e-9))
            ego = trace.iloc[k]
            others = by_time.get(round(float(t), 6))
            fov = _fov(others, statics, ego["x"], ego["y"], sensor_range_m) if sensor_range_m else None
            ego_rect = rectangle_corners(ego["x"], ego["y"], ego["yaw"], *ego_size)[0]
            layers = draw_birdseye(ax, net, occluders=statics, fov=fov, ego=ego_rect,
                                   view=(float(ego["x"]), float(ego["y"]), spec.view_m / 2))
            artists = [a for layer in layers.values() for a in layer] + _vehicle_patches(ax, others)
            hit = bool(ego["collided"])
            for a in layers["ego"]:
                a.set_facecolor(EGO_COLOUR)
                a.set_edgecolor("red" if hit else "black")
                a.set_linewidth(2.0 if hit else 0.6)
            trail.set_data(xs[: k + 1], ys[: k + 1])
            speed = float(np.hypot(ego["v_lon"], ego["v_lat"]))
            heading.set_text(f"{title}   t = {t:4.1f} s   v = {speed:4.1f} m/s   {ego['mode']}"
                             + ("   COLLISION" if hit else ""))
            writer.grab_frame()
    return path
