"""The summit family against the line-of-sight stopping bound (``perception/sight.py``): per
run, how the planner's speed profile compares with the bound computed from the network's own
3-D lane shape, until a hidden vehicle is first seen, and the figure of both.

The bound: the sensor at the scenario's height above the road, a target ``h_min`` above it,
one planning step of reaction, then full braking (``EgoLimits.a_lon_min``) with the front half
of the ego ahead of the sensor; capped at the route's speed limit.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from occsim.game.ego import EgoLimits
from occsim.perception.sight import SightBound, sight_bound
from occsim.road.route import build_route
from occsim.scenarios.model import Scenario
from occsim.scenarios.network_check import cached_network

#: the columns of :func:`sight_row`
SIGHT_COLUMNS = ["scenario", "planner", "seed", "until_s", "bound_lowest_mps", "lowest_speed_mps", "ratio",
                 "max_excess_mps", "max_decel_mps2", "unforeseen_before_seen", "verify_failures_before_seen",
                 "closed_loop_unforeseen_ticks", "plan_verify_failures"]


def scenario_bound(sc: Scenario) -> SightBound:
    """The bound along the scenario's route (its reference path: horizontal arc length and
    elevation of the route's lanes)."""
    net = cached_network(sc.net_file)
    route = build_route(net, sc.ego.route)
    limits = EgoLimits(length=sc.ego.length_m, width=sc.ego.width_m)
    cap = max(net.lane(l).speed_limit for l in route.lane_ids)
    return sight_bound(route.path.s, route.path.z, sensor_height=sc.sensor.height_m, target_height=sc.odd.h_min,
                       range_m=sc.sensor.range_m, reaction_s=sc.planner.step_s, decel=-limits.a_lon_min,
                       front_m=sc.ego.length_m / 2, speed_cap=cap)


def sight_row(trace: pd.DataFrame, summary: dict, bound: SightBound, speed_cap: float) -> dict:
    """The run's figures against the bound, over the ticks before a hidden vehicle is first
    seen (all of them when none is):

    - ``bound_lowest_mps``: the lowest speed the bound forces anywhere on the route;
    - ``lowest_speed_mps``: the run's lowest speed where the bound binds (below the speed
      limit), and ``ratio`` the two's quotient;
    - ``max_excess_mps``: the most the run's speed exceeds the bound at its position (<= 0:
      never above it);
    - ``max_decel_mps2``: its strongest braking (a positive number);
    - ``unforeseen_before_seen``, ``verify_failures_before_seen``: the plan-consistency
      counts of DESIGN §6.1 over those ticks (the summary's own are over the whole run)."""
    t = trace["t"].to_numpy(dtype=float)
    seen = summary.get("pursuer_detected_time_s")
    until = float(seen) if seen is not None and not (isinstance(seen, float) and math.isnan(seen)) else math.inf
    before = t < until - 1e-9
    s = trace["s"].to_numpy(dtype=float)[before]
    v = np.hypot(trace["v_lon"].to_numpy(dtype=float), trace["v_lat"].to_numpy(dtype=float))[before]
    a = trace["a_lon"].to_numpy(dtype=float)[before]
    vb = bound.at(s)
    binds = vb < speed_cap - 1e-6
    lowest = float(v[binds].min()) if binds.any() else math.nan
    b_low = float(bound.speed_mps.min())
    return {"scenario": summary.get("scenario"), "planner": summary.get("planner"), "seed": summary.get("seed"),
            "until_s": until, "bound_lowest_mps": b_low, "lowest_speed_mps": lowest,
            "ratio": lowest / b_low if b_low > 0 else math.nan,
            "max_excess_mps": float(np.max(v - vb)) if len(v) else math.nan,
            "max_decel_mps2": float(max(-a.min(), 0.0)) if len(a) else math.nan,
            "unforeseen_before_seen": _count_before(trace, before, "unforeseen"),
            "verify_failures_before_seen": _count_before(trace, before, "verify_failed"),
            "closed_loop_unforeseen_ticks": summary.get("closed_loop_unforeseen_ticks"),
            "plan_verify_failures": summary.get("plan_verify_failures")}


def _count_before(trace: pd.DataFrame, before: np.ndarray, what: str) -> float:
    """ClosedLoop ticks with nothing unforeseen (``unforeseen``) or plan give-ups
    (``verify_failed``) among the ``before`` rows; NaN for a trace without the columns."""
    if "verify_failed" not in trace or "surprised" not in trace:
        return math.nan
    if what == "verify_failed":
        return int(trace["verify_failed"].to_numpy(dtype=bool)[before].sum())
    cl = trace["mode"].to_numpy() == "closed_loop"
    return int((cl & ~trace["surprised"].to_numpy(dtype=bool))[before].sum())


def sight_figure(traces: dict[str, pd.DataFrame], bound: SightBound, title: str, path: Path,
                 until: dict[str, float] | None = None) -> Path:
    """Speed against route position for each planner (solid until a hidden vehicle is first
    seen, thin after), with the bound dashed."""
    from occsim.reporting.figures import PLANNER_ORDER, PLANNER_STYLE, new_figure

    fig = new_figure(6.0, 3.6)
    ax = fig.add_subplot()
    ax.plot(bound.s, bound.speed_mps, color="black", linestyle="--", linewidth=1.2,
            label="line-of-sight stopping bound")
    lo, hi = np.inf, -np.inf
    for planner in sorted(traces, key=lambda p: PLANNER_ORDER.index(p) if p in PLANNER_ORDER else 99):
        tr = traces[planner]
        style = PLANNER_STYLE.get(planner, {"color": "black", "linestyle": ":", "label": planner})
        s = tr["s"].to_numpy(dtype=float)
        v = np.hypot(tr["v_lon"].to_numpy(dtype=float), tr["v_lat"].to_numpy(dtype=float))
        cut = (until or {}).get(planner, math.inf)
        pre = tr["t"].to_numpy(dtype=float) < cut - 1e-9
        ax.plot(s[pre], v[pre], **style)
        if (~pre).any():
            ax.plot(s[~pre], v[~pre], color=style["color"], linewidth=0.8, alpha=0.6)
        lo, hi = min(lo, s.min()), max(hi, s.max())
    if np.isfinite(lo):
        ax.set_xlim(lo, hi)
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("position along route [m]")
    ax.set_ylabel("speed [m/s]")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path
