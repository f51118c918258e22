"""Bird's-eye snapshot of one tick: road, occluders, field of view, lane-sample visibility,
ego, and optional hidden-set and danger-zone layers drawn by their owners.

Draws on a given matplotlib Axes (no pyplot state); returns the artists per layer so that
callers can restyle or test them.
"""

from __future__ import annotations

from typing import Callable, Iterable, Sequence, Union

import numpy as np

from occsim.perception.occluders import Occluders
from occsim.perception.visibility import LaneVisibility
from occsim.road.lanes import RoadNetwork

#: An optional layer: shapely geometry, several of them, or a function drawing on the Axes
#: and returning its artists.
Layer = Union[object, Sequence[object], Callable[[object], list]]

STYLE = {
    "road": dict(facecolor="#d9d9d9", edgecolor="none", zorder=1),
    "lanes_of_interest": dict(facecolor="none", edgecolor="#6a6a6a", linewidth=0.6, zorder=2),
    "fov": dict(facecolor="#ffe066", edgecolor="#c9a400", alpha=0.35, linewidth=0.6, zorder=3),
    "hidden": dict(facecolor="#e41a1c", edgecolor="none", alpha=0.35, zorder=4),
    "danger": dict(facecolor="none", edgecolor="#984ea3", hatch="///", linewidth=0.8, zorder=4),
    "static": dict(facecolor="#8c6d46", edgecolor="#4d3b26", linewidth=0.6, zorder=5),
    "vehicle": dict(facecolor="#404040", edgecolor="black", linewidth=0.6, zorder=6),
    "ego": dict(facecolor="#1f77b4", edgecolor="black", linewidth=0.8, zorder=7),
}


def lane_ribbon(lane, spacing: float = 2.0, lo: float = 0.0, hi: float | None = None) -> np.ndarray:
    """(K, 2) outline of a lane's surface between arc lengths ``lo`` and ``hi`` (default: all
    of it): right edge forward, left edge back [m]."""
    c = lane.centre
    lo, hi = max(lo, 0.0), c.length if hi is None else min(hi, c.length)
    inner = c.resample(spacing)
    s = np.unique(np.concatenate([inner[(inner > lo) & (inner < hi)], c.s[(c.s > lo) & (c.s < hi)], [lo, hi]]))
    half = 0.5 * lane.width
    right = c.position(s, -half)
    left = c.position(s, half)
    return np.vstack([right, left[::-1]])


def draw_birdseye(ax, net: RoadNetwork, occluders: Occluders | None = None, fov=None,
                  ego: np.ndarray | None = None, lanes: Iterable[str] | None = None,
                  visibility: LaneVisibility | None = None, hidden: Layer | None = None,
                  danger: Layer | None = None, view: tuple[float, float, float] | None = None) -> dict[str, list]:
    """Draw one tick.

    Args:
        ax: a matplotlib Axes.
        net: the road network (every lane is drawn as road surface).
        occluders: vehicles and static polygons.
        fov: the field-of-view polygon (``fov_polygon``), a shapely geometry.
        ego: (4, 2) ego footprint corners [m].
        lanes: lanes of interest, outlined.
        visibility: lane samples drawn green where visible, red where hidden, grey where
            occupied.
        hidden, danger: hidden-set and danger-zone layers (see ``Layer``).
        view: (x, y, half_size) [m] of the square to show; default: fit the drawn items.

    Returns:
        layer name -> list of artists.
    """
    from matplotlib.patches import Polygon as MplPolygon

    out: dict[str, list] = {}
    out["road"] = [ax.add_patch(MplPolygon(lane_ribbon(ln), closed=True, **STYLE["road"]))
                   for ln in net.lanes.values()]
    if lanes is not None:
        out["lanes_of_interest"] = [ax.add_patch(MplPolygon(lane_ribbon(net.lane(l)), closed=True,
                                                            **STYLE["lanes_of_interest"])) for l in lanes]
    if fov is not None:
        out["fov"] = _draw_geometry(ax, fov, STYLE["fov"])
    for name, layer in (("hidden", hidden), ("danger", danger)):
        if layer is not None:
            out[name] = layer(ax) if callable(layer) else _draw_geometry(ax, layer, STYLE[name])
    if occluders is not None:
        out["static"], out["vehicle"] = [], []
        for k, poly in enumerate(occluders.polygons()):
            kind = "vehicle" if occluders.is_vehicle[k] else "static"
            out[kind].append(ax.add_patch(MplPolygon(poly, closed=True, **STYLE[kind])))
    if visibility is not None:
        xy = visibility.samples.xyz[:, :2]
        state = np.where(visibility.occupied, 2, np.where(visibility.visible, 1, 0))
        out["samples"] = [ax.scatter(xy[state == k, 0], xy[state == k, 1], s=2, color=col, zorder=8, linewidths=0)
                          for k, col in ((1, "#2ca02c"), (0, "#d62728"), (2, "#7f7f7f")) if np.any(state == k)]
    if ego is not None:
        out["ego"] = [ax.add_patch(MplPolygon(np.asarray(ego, dtype=float), closed=True, **STYLE["ego"]))]
    ax.set_aspect("equal")
    if view is not None:
        x, y, h = view
        ax.set_xlim(x - h, x + h)
        ax.set_ylim(y - h, y + h)
    else:
        ax.autoscale_view()
    return out


def _draw_geometry(ax, geom, style: dict) -> list:
    """Add shapely polygons (holes included) or lines as patches; returns the artists."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    if isinstance(geom, (list, tuple)):
        return [a for g in geom for a in _draw_geometry(ax, g, style)]
    if geom is None or geom.is_empty:
        return []
    if hasattr(geom, "geoms"):
        return [a for g in geom.geoms for a in _draw_geometry(ax, g, style)]
    if geom.geom_type == "Polygon":
        rings = [np.asarray(geom.exterior.coords)] + [np.asarray(r.coords) for r in geom.interiors]
        verts = np.vstack(rings)
        codes = np.concatenate([[Path.MOVETO] + [Path.LINETO] * (len(r) - 2) + [Path.CLOSEPOLY] for r in rings])
        return [ax.add_patch(PathPatch(Path(verts, codes), **style))]
    xy = np.asarray(geom.coords)
    line_style = {k: v for k, v in style.items() if k in ("alpha", "zorder", "linewidth")}
    colour = style.get("edgecolor", "black")
    return ax.plot(xy[:, 0], xy[:, 1], color=style.get("facecolor") if colour == "none" else colour, **line_style)
