"""The scaling curves' computations: the fits recover known growth, the crowd scenarios hold
the vehicles they name, and the vehicle curve's keys and fit come from the measured points
(episodes replaced by a harness of known cost: no timing is asserted)."""

import math

import numpy as np
import pytest

from occsim.bench import scaling
from occsim.bench.scaling import (CROWD_FIRST_M, CROWD_LAST_M, HOLD_SPEED, crowd_toml, linear_fit, loglog_fit,
                                  vehicle_scaling)
from occsim.episode.loop import EpisodeResult
from occsim.episode.timing import STAGES, EpisodeTimings


def test_loglog_fit_recovers_a_power_law():
    x = np.array([10.0, 50.0, 200.0])
    fit = loglog_fit(x, 3.0 * x ** 1.7)
    assert fit.slope == pytest.approx(1.7, abs=1e-12)
    assert math.exp(fit.intercept) == pytest.approx(3.0, rel=1e-12)
    # quadratic growth reads as 2, a constant as 0
    assert loglog_fit(x, 0.01 * x ** 2).slope == pytest.approx(2.0)
    assert loglog_fit(x, np.full(3, 4.0)).slope == pytest.approx(0.0, abs=1e-12)


def test_linear_fit_recovers_the_cost_per_vehicle_through_noise():
    rng = np.random.default_rng(3)
    x = np.repeat([10.0, 50.0, 200.0], 20)
    y = 1.5 + 0.04 * x + rng.normal(0.0, 0.01, len(x))
    fit = linear_fit(x, y)
    assert fit.slope == pytest.approx(0.04, abs=1e-3)
    assert fit.intercept == pytest.approx(1.5, abs=0.02)


def test_fits_refuse_what_they_cannot_fit():
    with pytest.raises(ValueError):
        linear_fit([5.0, 5.0], [1.0, 2.0])
    with pytest.raises(ValueError):
        loglog_fit([1.0, 2.0], [0.0, 1.0])


@pytest.mark.parametrize("n", [1, 10, 51, 200])
def test_a_crowd_scenario_holds_n_vehicles_spread_over_both_lanes(tmp_path, n):
    from occsim.scenarios.loader import load_scenario

    path = tmp_path / f"crowd_{n}.toml"
    path.write_text(crowd_toml(n))
    sc = load_scenario(str(path))          # validated against the overtaking network
    assert len(sc.vehicles) == n and not sc.pursuers
    ahead = [v for v in sc.vehicles if v.route[0] == "E0"]
    assert len(ahead) == (n + 1) // 2 and len(sc.vehicles) - len(ahead) == n // 2
    pos = np.array([v.pos_m for v in sc.vehicles])
    assert pos.min() >= CROWD_FIRST_M - 0.01 and pos.max() <= CROWD_LAST_M + 0.01
    # ahead of the ego's front bumper, and never two on one spot of a lane
    assert min(v.pos_m for v in ahead) - ahead[0].length_m > sc.ego.start_s + sc.ego.length_m / 2
    for edge in ("E0", "-E0"):
        p = np.sort([v.pos_m for v in sc.vehicles if v.route[0] == edge])
        assert np.all(np.diff(p) > 7.0)


def _fake_result(ticks: int, harness_ms: float, planning_ms: float) -> EpisodeResult:
    stages = dict.fromkeys(STAGES, 0.0)
    stages["detection"] = harness_ms * ticks / 1e3
    stages["planning"] = planning_ms * ticks / 1e3
    loop = (harness_ms + planning_ms) * ticks / 1e3
    t = EpisodeTimings.from_parts(ticks=ticks, wall_s=loop + 1.0, setup_s=0.9, finish_s=0.1, stages=stages)
    return EpisodeResult(summary={}, trace=None, timings=t)


def test_vehicle_scaling_fits_the_measured_harness_cost(monkeypatch):
    import occsim.episode.loop as loop

    seen = []

    def fake_run(scenario, planner, **kw):
        seen.append((len(scenario.vehicles), planner, scenario.duration_s))
        n = len(scenario.vehicles)
        return _fake_result(20, harness_ms=2.0 + 0.05 * n, planning_ms=7.0)   # planning is left out

    monkeypatch.setattr(loop, "run_episode", fake_run)
    out = vehicle_scaling(counts=(10, 50, 200), duration_s=2.0, progress=lambda msg: None)
    assert [s[0] for s in seen] == [10, 10, 50, 200]          # a warm-up, then each count
    assert all(s[1] == HOLD_SPEED for s in seen) and seen[-1][2] == 2.0
    assert out["harness_ms_per_tick_10_vehicles"] == pytest.approx(2.5)
    assert out["harness_ms_per_tick_200_vehicles"] == pytest.approx(12.0)
    assert out["detection_ms_per_tick_50_vehicles"] == pytest.approx(4.5)
    assert out["fov_ms_per_tick_50_vehicles"] == 0.0 and "planning_ms_per_tick_50_vehicles" not in out
    assert out["harness_ms_per_vehicle"] == pytest.approx(0.05)
    assert out["harness_ms_per_tick_fit_intercept"] == pytest.approx(2.0)
    assert out["harness_ratio_200_vs_10_vehicles"] == pytest.approx(12.0 / 2.5)
    assert out["harness_loglog_slope_vehicles"] == pytest.approx(loglog_fit([10, 50, 200], [2.5, 4.5, 12.0]).slope)


def test_horizon_scaling_overrides_the_lattice_horizon(monkeypatch):
    import occsim.episode.loop as loop

    def fake_run(scenario, planner, **kw):
        h = scenario.planner.horizon_steps
        return EpisodeResult(summary={"replan_ms_median": 0.5 * h ** 1.5, "replan_ms_p95": h ** 1.5}, trace=None)

    monkeypatch.setattr(loop, "run_episode", fake_run)
    out = scaling.horizon_scaling({"overtake": "overtake_complete"}, horizons=(6, 10, 15, 20), duration_s=3.0,
                                  progress=lambda msg: None)
    assert out["replan_ms_median_overtake_h15"] == pytest.approx(0.5 * 15 ** 1.5)
    assert out["replan_ms_p95_overtake_h20"] == pytest.approx(20 ** 1.5)
    assert out["replan_loglog_slope_horizon_overtake"] == pytest.approx(1.5)


def test_horizon_fit_skips_a_horizon_without_replans(monkeypatch):
    import occsim.episode.loop as loop

    def fake_run(scenario, planner, **kw):
        h = scenario.planner.horizon_steps
        median = float("nan") if h == 10 else 2.0 * h
        return EpisodeResult(summary={"replan_ms_median": median, "replan_ms_p95": median}, trace=None)

    monkeypatch.setattr(loop, "run_episode", fake_run)
    out = scaling.horizon_scaling({"summit": "summit"}, horizons=(6, 10, 15), progress=lambda msg: None)
    assert math.isnan(out["replan_ms_median_summit_h10"])
    assert out["replan_loglog_slope_horizon_summit"] == pytest.approx(1.0)
    out = scaling.horizon_scaling({"summit": "summit"}, horizons=(6, 10), progress=lambda msg: None)
    assert math.isnan(out["replan_loglog_slope_horizon_summit"])


def test_observed_scaling_bins_replans_by_vehicles_observed_and_counts_those_in_range(monkeypatch):
    import pandas as pd

    import occsim.episode.loop as loop
    from occsim.bench.scaling import OBSERVED_BIN, observed_crowd_toml, observed_scaling

    assert "density_vpkm = 50.0" in observed_crowd_toml(50.0) and "traffic" not in observed_crowd_toml(0.0)

    def fake_run(scenario, planner, record_scene=False, **kw):
        assert planner == "hybrid" and record_scene
        d = scenario.flows[0].density_vpkm if scenario.flows else 0.0
        n_obs = int(d // 10)  # 0 or 15 observed
        ts = [0.0, 0.5, 1.0]
        trace = pd.DataFrame({"t": ts, "x": 0.0, "y": 0.0, "replanned": [True, False, True],
                              "n_observed": n_obs, "plan_ms": [10.0 + 2.0 * n_obs] * 3})
        # vehicles at 10 m and 300 m from the ego at every tick: only the first in range (250 m)
        scene = pd.DataFrame([(t, f"v{k}", "background", x, 0.0, 0.0, 4.5, 1.8, 3.0)
                              for t in ts for k, x in enumerate([10.0] * (2 * n_obs) + [300.0])],
                             columns=["t", "id", "kind", "x", "y", "yaw", "length", "width", "speed"])
        return EpisodeResult(summary={}, trace=trace, scene=scene)

    monkeypatch.setattr(loop, "run_episode", fake_run)
    out = observed_scaling(densities=(0.0, 150.0), duration_s=1.0, progress=lambda msg: None)
    assert out["observed_replans"] == 4 and out["observed_max"] == 15 and out["in_range_max"] == 30
    assert out["replan_ms_median_observed_0"] == 10.0 and out[f"replan_ms_median_observed_{3 * OBSERVED_BIN}"] == 40.0
    assert out["replan_ms_per_observed_vehicle"] == pytest.approx(2.0)
    assert out["replan_ms_observed_fit_intercept"] == pytest.approx(10.0)
    assert out["replan_ratio_busiest_vs_emptiest_observed"] == pytest.approx(4.0)
