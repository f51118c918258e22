"""The per-tick budget's figures, tables and files, from episodes of known timings (no
timing is asserted), and the memory figures' measurement in a fresh process."""

import json

import numpy as np
import pandas as pd
import pytest

from occsim.bench.budget import BUDGET_COLUMNS, PLANNERS, budget_figures, budget_table, planner_table, \
    planner_time_figures
from occsim.bench.suite import budget_scenarios, write_outputs
from occsim.episode.loop import EpisodeResult
from occsim.episode.timing import STAGES, EpisodeTimings


def _result(ticks=40) -> EpisodeResult:
    stages = {k: 0.001 * (i + 1) * ticks for i, k in enumerate(STAGES)}   # stage i: i + 1 ms per tick
    loop = sum(stages.values()) + 0.5e-3 * ticks                           # and 0.5 ms of rest
    t = EpisodeTimings.from_parts(ticks=ticks, wall_s=loop + 2.0, setup_s=1.5, finish_s=0.5, stages=stages)
    plan_ms = np.linspace(1.0, 40.0, ticks)
    plan_ms[-1] = 0.0                                                      # the last tick decides nothing
    return EpisodeResult(summary={"sim_time_s": 3.9}, trace=pd.DataFrame({"plan_ms": plan_ms}), timings=t)


def test_budget_figures_per_tick_and_against_bare_sumo():
    out = budget_figures("junction_pass", _result(), bare_steps_per_s=20_000.0)
    planning = STAGES.index("planning") + 1
    for i, stage in enumerate(STAGES):
        assert out[f"tick_ms_{stage}_junction_pass"] == pytest.approx(i + 1)
    assert out["tick_ms_rest_junction_pass"] == pytest.approx(0.5)
    tick = sum(range(1, len(STAGES) + 1)) + 0.5
    assert out["tick_ms_tick_junction_pass"] == pytest.approx(tick)
    assert out["harness_ms_per_tick_junction_pass"] == pytest.approx(tick - planning)
    assert out["bare_sumo_ms_per_step_junction_pass"] == pytest.approx(0.05)
    assert out["harness_only_ratio_junction_pass"] == pytest.approx((tick - planning) / 0.05)
    assert out["setup_s_junction_pass"] == pytest.approx(1.5)


def test_planner_times_leave_out_the_undecided_last_tick():
    res = _result()
    out = planner_time_figures("baseline", "summit", res)
    decided = np.linspace(1.0, 40.0, 40)[:-1]
    assert out["plan_ms_tick_median_baseline_summit"] == pytest.approx(np.median(decided))
    assert out["plan_ms_tick_p95_baseline_summit"] == pytest.approx(np.percentile(decided, 95))


def _figures() -> dict:
    figures = {"machine_cores": 2}
    for key in budget_scenarios(quick=True):
        figures.update(budget_figures(key, _result(), 25_000.0))
        for p in PLANNERS:
            figures.update(planner_time_figures(p, key, _result()))
    figures.update({"harness_ms_per_tick_10_vehicles": 3.0, "harness_ms_per_tick_50_vehicles": 6.0,
                    "harness_ms_per_tick_200_vehicles": 30.0})
    figures.update({f"replan_ms_median_overtake_h{h}": 0.2 * h for h in (6, 10, 15, 20)})
    return figures


def test_tables_have_a_row_per_scenario_and_a_column_per_stage():
    figures = _figures()
    keys = list(budget_scenarios(quick=True))
    rows = budget_table(figures, keys).splitlines()
    assert len(rows) == 2 + len(keys)
    head = [c.strip() for c in rows[0].strip("|").split("|")]
    assert head[1:1 + len(BUDGET_COLUMNS)] == list(BUDGET_COLUMNS)
    first = [c.strip() for c in rows[2].strip("|").split("|")]
    assert first[0] == keys[0] and float(first[1]) == pytest.approx(1.0)
    assert rows[2].rstrip(" |").endswith("x")
    prow = planner_table(figures, keys).splitlines()
    assert len(prow) == 2 + len(keys) and all("/" in c for c in prow[2].strip("|").split("|")[1:])


def test_outputs_are_the_json_the_tables_and_the_figures(tmp_path):
    figures = _figures()
    written = write_outputs(tmp_path / "bench_quick.json", figures, quick=True)
    names = sorted(p.relative_to(tmp_path).as_posix() for p in written)
    assert names == ["bench_quick.json", "bench_quick_budget.md", "bench_quick_figures/scaling_horizon.png",
                     "bench_quick_figures/scaling_vehicles.png"]
    back = json.loads((tmp_path / "bench_quick.json").read_text())
    assert back == pytest.approx(figures)
    for key in budget_scenarios(quick=True):
        for col in BUDGET_COLUMNS:
            assert f"tick_ms_{col}_{key}" in back
        assert {f"harness_only_ratio_{key}", f"plan_ms_tick_p95_hybrid_{key}", f"plan_ms_tick_median_naive_{key}"} <= set(back)
    md = (tmp_path / "bench_quick_budget.md").read_text()
    assert md.count("| overtake_complete |") == 2
    for png in written[2:]:
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5_000


def test_peak_memory_of_a_fresh_process_sees_what_it_allocated():
    from occsim.bench.memory import _in_fresh_process, peak_rss_mb

    here = peak_rss_mb()
    assert here > 10.0                                          # this process: Python, numpy, pandas
    out = _in_fresh_process("_touch(96)")
    assert out["peak_rss_mb"] >= 96.0                         # the child's peak holds its 96 MiB
    assert out["peak_rss_mb"] - out["before_mb"] >= 90.0
