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
- **Observed vehicles.** The highway's three lanes filled with traffic at 3 m/s from the first
  tick, ahead of and behind the ego, at several densities; per replanning tick the vehicles
  detected and those within sensor range, and the replanning time. The figure is the median
  per bin of observed vehicles; the fit a line over every replan.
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


#: vehicles per km and lane drawn for the observed-vehicles curve on the highway's three lanes,
#: ahead of and behind the ego, from empty to a crawling queue (the placement's headways thin
#: the densest draw)
OBSERVED_DENSITIES = (0.0, 25.0, 50.0, 150.0)
#: the crowd's and the ego's speed [m/s]
OBSERVED_SPEED_MPS = 3.0
#: the sensor's range in the crowd [m]: the planner's cost grows with what is in it
OBSERVED_RANGE_M = 250.0
#: bins of vehicles observed at a replanning tick for the curve's medians
OBSERVED_BIN = 5


def observed_crowd_toml(density_vpkm: float) -> str:
    """``highway_pass`` without its trucks and its pursuer, the ego at ``OBSERVED_SPEED_MPS``
    300 m into the motorway's three-lane stretch, in traffic on every lane of its route at that
    speed and ``density_vpkm`` from the first tick, its sensor reaching ``OBSERVED_RANGE_M``."""
    lines = ['extends = "highway_pass"', f'name = "observed_crowd_{density_vpkm:g}"', "pursuer = []", "vehicle = []",
             "", "[ego]", f"start_speed_mps = {OBSERVED_SPEED_MPS}", "start_s = 300.0", "",
             "[sensor]", f"range_m = {OBSERVED_RANGE_M}", ""]
    if density_vpkm > 0:
        lines += ["[[traffic.flow]]", 'route = ["W2M", "M2A", "A2D", "D2E"]', "rate_vph = 0.0",
                  f"speed_mps = {OBSERVED_SPEED_MPS}", f"density_vpkm = {density_vpkm}", ""]
    return "\n".join(lines)


def observed_samples(densities=OBSERVED_DENSITIES, duration_s: float = 10.0, progress=print):
    """Per replanning tick of the hybrid in ``observed_crowd_toml`` at each density: (vehicles
    detected, vehicles within sensor range, replanning time [ms]) as an (N, 3) array."""
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    rows = []
    with tempfile.TemporaryDirectory(prefix="occsim_bench_observed_") as tmp:
        for density in densities:
            progress(f"bench: hybrid in {density:g} veh/km per lane")
            path = Path(tmp) / f"crowd_{density:g}.toml"
            path.write_text(observed_crowd_toml(density))
            sc = load_scenario(str(path), [f"duration_s={duration_s}"])
            res = run_episode(sc, "hybrid", record_scene=True)
            tr, scene = res.trace, res.scene
            ego = tr[["t", "x", "y"]].rename(columns={"x": "x_ego", "y": "y_ego"})
            near = scene.merge(ego, on="t", how="left")
            in_range = np.hypot(near["x"] - near["x_ego"], near["y"] - near["y_ego"]) <= sc.sensor.range_m
            counts = in_range.groupby(near["t"]).sum()
            for row in tr[tr["replanned"]].itertuples(index=False):
                rows.append((row.n_observed, int(counts.get(row.t, 0)), row.plan_ms))
    return np.array(rows, dtype=float).reshape(-1, 3)


def observed_scaling(densities=OBSERVED_DENSITIES, duration_s: float = 10.0, progress=print) -> dict:
    """The hybrid's replanning time against the vehicles it observes: the median per bin of
    ``OBSERVED_BIN`` observed vehicles (``replan_ms_median_observed_<lo>``), the linear fit
    over every replanning tick (ms per observed vehicle), the log-log slope of the bins'
    medians (against the bin's mean count, bins with a vehicle in them), the largest counts
    seen and the ratio of the busiest bin's median to the emptiest's."""
    samples = observed_samples(densities, duration_s, progress)
    out: dict = {"observed_replans": int(len(samples))}
    if not len(samples):
        return out
    obs, rng, ms = samples[:, 0], samples[:, 1], samples[:, 2]
    out["observed_max"] = int(obs.max())
    out["in_range_max"] = int(rng.max())
    bins = (obs // OBSERVED_BIN).astype(int)
    meds = []
    for b in sorted(set(bins.tolist())):
        sel = bins == b
        out[f"replan_ms_median_observed_{b * OBSERVED_BIN}"] = float(np.median(ms[sel]))
        out[f"replan_observed_mean_{b * OBSERVED_BIN}"] = float(obs[sel].mean())
        out[f"replans_observed_{b * OBSERVED_BIN}"] = int(sel.sum())
        meds.append(float(np.median(ms[sel])))
    if np.ptp(obs) > 0:
        line = linear_fit(obs, ms)
        out["replan_ms_per_observed_vehicle"] = line.slope
        out["replan_ms_observed_fit_intercept"] = line.intercept
    xs = [out[f"replan_observed_mean_{b * OBSERVED_BIN}"] for b in sorted(set(bins.tolist()))]
    usable = [(x, m) for x, m in zip(xs, meds) if x >= 1 and m > 0]
    if len({x for x, _ in usable}) >= 2:
        out["replan_loglog_slope_observed"] = loglog_fit(*zip(*usable)).slope
    if len(meds) >= 2:
        out["replan_ratio_busiest_vs_emptiest_observed"] = meds[-1] / meds[0]
    return out
