"""Scaling curves of ``occsim bench``: the harness's cost per tick against the number of
vehicles in the network, and the hybrid's replanning time against its horizon, each with
its fitted growth.

- **Vehicles.** The overtaking network (two 2 km lanes, one each way) with ``n`` scripted
  vehicles at 12 m/s, half ahead of the ego in its lane and half oncoming, evenly spaced, and
  the ego holding its speed (``HoldSpeed``: a planner that costs nothing, so the harness is
  what is measured). The figure is the tick's wall time without planning; the fit is a line
  (its slope: the cost of one more vehicle) and a log-log slope (1: linear growth, 2:
  quadratic, as detection is: each vehicle's axis is tested against all the others).
- **Horizon.** ``overtake_complete`` (and in a full run ``junction_pass`` and ``summit``) with
  ``horizon_steps`` overridden; the figure is the hybrid's median replanning time, the fit its
  log-log slope.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from occsim.planning.base import Decision, Mode, Observation, Planner, integrate

VEHICLE_COUNTS = (10, 50, 200)
HORIZONS = (6, 10, 15, 20)
#: the overtaking network's lanes run 2000 m; vehicles keep this clear of their ends [m]
CROWD_FIRST_M, CROWD_LAST_M = 130.0, 1750.0
#: the crowd's and the ego's speed [m/s]: slow enough that SUMO inserts 100 vehicles per lane
CROWD_SPEED_MPS = 6.0
#: the crowd's footprint: cars, not the scripted vehicles' default trucks [m]
CROWD_LENGTH_M, CROWD_WIDTH_M = 4.5, 1.8


class HoldSpeed(Planner):
    """Keeps the ego's speed and lane: a planner whose tick costs next to nothing (it looks at
    nothing), so that an episode measures the harness alone. Not safe, and says so."""

    claims_safe = False

    def __init__(self, context):
        super().__init__(context.limits)

    def tick(self, obs: Observation, dt: float) -> Decision:
        return Decision(next_state=integrate(obs.ego, 0.0, 0.0, dt), a_lon=0.0, a_lat=0.0, mode=Mode.OPEN_LOOP)


HOLD_SPEED = f"{__name__}:HoldSpeed"


@dataclass(frozen=True)
class Fit:
    """A straight line ``y = intercept + slope x`` fitted by least squares.

    Attributes:
        slope: dy/dx (in the units of y per unit of x; on log-log data, the growth exponent).
        intercept: y at x = 0.
    """

    slope: float
    intercept: float


def linear_fit(x, y) -> Fit:
    """Least-squares line through (x, y); needs two distinct x."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if len(x) < 2 or np.ptp(x) == 0:
        raise ValueError("a line needs at least two distinct x")
    slope, intercept = np.polyfit(x, y, 1)
    return Fit(float(slope), float(intercept))


def loglog_fit(x, y) -> Fit:
    """The power law ``y = exp(intercept) x ** slope`` fitted on log x, log y (positive data)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if np.any(x <= 0) or np.any(y <= 0):
        raise ValueError("a log-log fit needs positive x and y")
    return linear_fit(np.log(x), np.log(y))


def crowd_toml(n: int) -> str:
    """A scenario on the overtaking network with ``n`` scripted vehicles and no pursuer: every
    other one oncoming, the rest ahead of the ego in its lane, evenly spaced between
    ``CROWD_FIRST_M`` and ``CROWD_LAST_M`` on each lane."""
    ahead, oncoming = (n + 1) // 2, n // 2
    lines = ['extends = "overtake_complete"', f'name = "crowd_{n}"', "pursuer = []", "",
             "[ego]", f"start_speed_mps = {CROWD_SPEED_MPS}", ""]
    for count, edge in ((ahead, "E0"), (oncoming, "-E0")):
        for pos in np.linspace(CROWD_FIRST_M, CROWD_LAST_M, count) if count else ():
            lines += ["[[vehicle]]", f'route = ["{edge}"]', f"pos_m = {pos:.2f}", f"speed_mps = {CROWD_SPEED_MPS}",
                      f"length_m = {CROWD_LENGTH_M}", f"width_m = {CROWD_WIDTH_M}", ""]
    return "\n".join(lines)


def vehicle_scaling(counts=VEHICLE_COUNTS, duration_s: float = 3.0, progress=print) -> dict:
    """Harness ms per tick (no planning) with each count of vehicles, and each stage's share
    (``<stage>_ms_per_tick_<n>_vehicles``); the linear fit's per-vehicle cost and intercept,
    the log-log slope, and the ratio of the largest count's cost to the smallest's."""
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    out: dict = {}
    ms = []
    with tempfile.TemporaryDirectory(prefix="occsim_bench_crowd_") as tmp:
        # first calls (kernels, pandas) are paid here, not by the smallest count
        warm = Path(tmp) / "warm.toml"
        warm.write_text(crowd_toml(min(counts)))
        run_episode(load_scenario(str(warm), ["duration_s=0.5"]), HOLD_SPEED)
        for n in counts:
            progress(f"bench: {n} vehicles")
            path = Path(tmp) / f"crowd_{n}.toml"
            path.write_text(crowd_toml(n))
            res = run_episode(load_scenario(str(path), [f"duration_s={duration_s}"]), HOLD_SPEED)
            t = res.timings
            ms.append(t.harness_s * 1e3 / max(t.ticks, 1))
            out[f"harness_ms_per_tick_{n}_vehicles"] = ms[-1]
            out.update({f"{stage}_ms_per_tick_{n}_vehicles": v for stage, v in t.per_tick_ms().items()
                        if stage not in ("planning", "tick")})
    line, power = linear_fit(counts, ms), loglog_fit(counts, ms)
    out["harness_ms_per_vehicle"] = line.slope
    out["harness_ms_per_tick_fit_intercept"] = line.intercept
    out["harness_loglog_slope_vehicles"] = power.slope
    out[f"harness_ratio_{max(counts)}_vs_{min(counts)}_vehicles"] = ms[-1] / ms[0]
    return out


def horizon_scaling(scenarios: dict[str, str], horizons=HORIZONS, duration_s: float | None = None,
                    progress=print) -> dict:
    """The hybrid's median (and p95) replanning time per horizon on each scenario
    (``key -> built-in``) and the log-log slope of the median against the horizon."""
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    out: dict = {}
    for key, name in scenarios.items():
        medians = []
        for h in horizons:
            progress(f"bench: {name}, horizon {h}")
            overrides = [f"horizon_steps={h}"] + ([f"duration_s={duration_s}"] if duration_s else [])
            s = run_episode(load_scenario(name, overrides), "hybrid").summary
            medians.append(s["replan_ms_median"])
            out[f"replan_ms_median_{key}_h{h}"] = s["replan_ms_median"]
            out[f"replan_ms_p95_{key}_h{h}"] = s["replan_ms_p95"]
        # an episode without a replan has no median: fit the horizons that have one
        ok = [(h, m) for h, m in zip(horizons, medians) if np.isfinite(m) and m > 0]
        out[f"replan_loglog_slope_horizon_{key}"] = (loglog_fit(*zip(*ok)).slope if len({h for h, _ in ok}) >= 2
                                                      else float("nan"))
    return out
