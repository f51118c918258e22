"""The summit family against the line-of-sight bound: the per-run figures and the findings
drawn from them, on synthetic traces over the real network's bound."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from occsim.reporting.findings import sight_findings
from occsim.reporting.sight_bound import SIGHT_COLUMNS, scenario_bound, sight_row
from occsim.scenarios.loader import load_scenario


@pytest.fixture(scope="module")
def bound():
    return scenario_bound(load_scenario("summit"))


def trace_following(bound, share: float, t_step: float = 0.1) -> pd.DataFrame:
    """A trace at ``share`` of the bound's speed along the route (integrated in time)."""
    s, rows, t = 50.0, [], 0.0
    while s < 600.0:
        v = share * float(bound.at(np.array([s]))[0])
        rows.append((t, s, v))
        s += v * t_step
        t += t_step
    tr = pd.DataFrame(rows, columns=["t", "s", "v_lon"])
    tr["v_lat"] = 0.0
    tr["a_lon"] = -1.0  # the decided accelerations: only their extremes are read
    tr["mode"] = "open_loop"
    tr["verify_failed"] = False
    tr["surprised"] = False
    return tr


def test_bound_comes_from_the_network(bound):
    k = int(np.argmin(bound.speed_mps))
    assert 314.0 <= bound.s[k] <= 321.0 and 13.3 < bound.speed_mps[k] < 13.6
    assert bound.speed_mps.max() == pytest.approx(30.0)


def test_a_run_below_the_bound_meets_the_figures(bound):
    tr = trace_following(bound, 0.9)
    row = sight_row(tr, {"scenario": "summit", "planner": "hybrid", "seed": 0}, bound, 30.0)
    assert list(row) == SIGHT_COLUMNS
    assert row["ratio"] == pytest.approx(0.9, abs=0.01)
    assert row["max_excess_mps"] < 0 and math.isinf(row["until_s"])
    assert row["unforeseen_before_seen"] == 0 and row["verify_failures_before_seen"] == 0
    f = {x.claim: x.holds for x in sight_findings(pd.DataFrame([row]))}
    assert len(f) == 4 and f["hybrid is never above the line-of-sight bound"] is True
    assert any(k.startswith("hybrid's lowest speed") and v for k, v in f.items())


def test_findings_catch_a_run_above_the_bound_or_too_slow(bound):
    fast = sight_row(trace_following(bound, 1.05), {"scenario": "summit", "planner": "hybrid"}, bound, 30.0)
    slow = sight_row(trace_following(bound, 0.7), {"scenario": "summit_obstacle", "planner": "hybrid"}, bound, 30.0)
    assert fast["max_excess_mps"] > 0.5
    f = {(x.scenario, x.claim[:24]): x.holds for x in sight_findings(pd.DataFrame([fast, slow]))}
    assert f[("summit", "hybrid is never above th")] is False
    assert f[("summit_obstacle", "hybrid's lowest speed ov")] is False


def test_only_ticks_before_the_first_sighting_count(bound):
    tr = trace_following(bound, 0.9)
    late = tr["t"] > 10.0
    tr.loc[late, "mode"] = "closed_loop"
    tr.loc[late, "a_lon"] = -8.0
    row = sight_row(tr, {"pursuer_detected_time_s": 10.0}, bound, 30.0)
    assert row["until_s"] == 10.0 and row["max_decel_mps2"] < 4.0 and row["unforeseen_before_seen"] == 0
    whole = sight_row(tr, {}, bound, 30.0)
    assert whole["max_decel_mps2"] == 8.0 and whole["unforeseen_before_seen"] > 0
