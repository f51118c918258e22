"""The paper job end to end on a tiny grid, and its findings and README on a hand-made table."""

import re
from pathlib import Path

import pandas as pd
from PIL import Image

from occsim.batch.runner import BatchResult, scene_path, trace_path
from occsim.reporting.findings import findings_frame
from occsim.batch.grid import Experiment
from occsim.reporting.paper import readme_text, run_paper
from occsim.batch.pool_runner import ProcessRunner
from occsim.reporting.report import summarise_runs

TINY_PAPER = """
name = "tiny_paper"
description = "A two-scenario stand-in for experiments/paper.toml."
planners = ["naive"]
seeds = 1
traces = "first_seed"
animate = ["overtake_abort"]
scenarios = ["summit", "overtake_abort"]
[set]
duration_s = 2.0
"""

TINY_SWEEP = """
name = "tiny_sweep"
planners = ["naive"]
seeds = 1
scenarios = ["summit_traffic"]
[set]
duration_s = 1.0
[sweep]
"traffic.density_scale" = [0.5, 1.5]
"""

TINY_D_OBS = """
name = "tiny_d_obs"
planners = ["naive"]
seeds = 1
scenarios = ["overtake_abort"]
[set]
duration_s = 1.0
[sweep]
"odd.d_obs" = [0.0, 2.0]
"""


def test_paper_job_writes_table_findings_figures_and_readme(experiment_file, tmp_path):
    out = tmp_path / "paper"
    result = run_paper(ProcessRunner(2), out, experiment_file(TINY_PAPER, "p.toml"),
                       experiment_file(TINY_SWEEP, "s.toml"), experiment_file(TINY_D_OBS, "d.toml"), progress=False)
    runs = pd.read_parquet(out / "runs.parquet")
    assert len(runs) == 2 and (runs["status"] == "ok").all()
    sweep_runs = pd.read_parquet(out / "density_sweep" / "runs.parquet")
    assert len(sweep_runs) == 2
    density = pd.read_csv(out / "density_sweep.csv")
    assert list(density["density_scale"]) == [0.5, 1.5] and list(density["runs"]) == [1, 1]
    assert list(density["progress_m"]) == pytest_approx(list(sweep_runs.sort_values(
        "param.traffic.density_scale")["progress_m"]))
    assert (out / "density_sweep.md").read_text().count("summit_traffic") == 2
    d_obs_runs = pd.read_parquet(out / "d_obs_sweep" / "runs.parquet")
    assert sorted(d_obs_runs["param.odd.d_obs"]) == [0.0, 2.0] and (d_obs_runs["status"] == "ok").all()
    d_obs = pd.read_csv(out / "d_obs_sweep.csv")
    assert list(d_obs["d_obs"]) == [0.0, 2.0] and list(d_obs["completed"]) == [0.0, 0.0]  # 1 s: no pass
    assert list(d_obs["min_gap_to_pursuer_m"]) == pytest_approx(list(d_obs_runs.sort_values(
        "param.odd.d_obs")["min_gap_to_pursuer_m"]))
    assert d_obs["overtake_time_s"].isna().all() and d_obs_runs["overtake_time_s"].isna().all()
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary["runs"]) == [1, 1]
    assert summary.set_index("scenario").loc["summit", "progress_mean_m"] == pytest_approx(
        runs.set_index("scenario").loc["summit", "progress_m"])
    readme = (out / "README.md").read_text()
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", readme)
    assert images == ["figures/velocity_summit.png", "figures/velocity_overtake_abort.png",
                      "figures/episode_overtake_abort_naive.gif", "figures/sweep_traffic_density_scale.png",
                      "figures/sweep_d_obs.png"]
    for rel in images:
        with Image.open(out / rel) as im:
            assert im.size[0] > 0 and im.size[1] > 0
    with Image.open(out / images[2]) as gif:
        assert gif.n_frames == 7  # 2 s at one frame per 0.3 s
    # the animated run's scene was recorded by the worker: the truck and the oncoming pursuer
    animated = runs.set_index("scenario").loc["overtake_abort", "run_id"]
    scene = pd.read_parquet(scene_path(out, animated))
    trace = pd.read_parquet(trace_path(out, animated))
    assert set(scene["kind"]) == {"scripted", "pursuer"}
    assert set(scene["t"].round(6)) <= set(trace["t"].round(6)) and scene["t"].nunique() >= len(trace) - 1
    assert not scene_path(out, runs.set_index("scenario").loc["summit", "run_id"]).exists()
    # no hybrid or baseline runs: their claims stay pending, never passed
    assert set(result.findings.loc[result.findings["claim"].str.contains("hybrid|baseline"), "holds"]) == {"pending"}
    assert (out / "findings.md").exists() and "## The paper's findings" in readme
    assert "2 runs in `d_obs_sweep/` (0 errors)" in readme and (out / "d_obs_sweep.md").exists()


def pytest_approx(x):
    import pytest

    return pytest.approx(x)


def _run(scenario, planner, seed, **fields):
    row = {"run_id": f"{scenario}-{planner}-{seed}", "status": "ok", "error": "", "scenario": scenario,
           "variant": "v", "planner": planner, "seed": seed, "ticks": 100, "closed_loop_ticks": 0,
           "progress_m": 100.0, "mean_speed_mps": 10.0, "goal_reached": True, "time_to_goal_s": 10.0,
           "collided": False, "plan_ms_median": 1.0, "plan_ms_p95": 2.0, "plan_ms_max": 3.0,
           "speed_at_crest_mps": float("nan"), "stopped_before_junction": None, "overtake_completed": None}
    row.update(fields)
    return row


def test_findings_and_readme_on_a_hand_made_table(tmp_path):
    missing = "OccsimInputError: planner 'baseline' is not available yet in this version"
    runs = pd.DataFrame([
        _run("summit", "hybrid", 0, speed_at_crest_mps=24.0),
        _run("summit", "baseline", 0, status="error", error=missing),
        _run("summit", "naive", 0, speed_at_crest_mps=30.0, collided=True),
        _run("junction_pass_traffic", "hybrid", 0, progress_m=130.0, stopped_before_junction=False),
        _run("junction_pass_traffic", "hybrid", 1, progress_m=120.0, collided=True, stopped_before_junction=False),
        _run("junction_pass_traffic", "baseline", 0, progress_m=40.0, stopped_before_junction=True),
        _run("junction_pass_traffic", "naive", 0, progress_m=135.0),
    ])
    summary = summarise_runs(runs)
    f = findings_frame(summary).set_index(["scenario", "claim"])["holds"]
    assert f[("summit", "hybrid keeps a higher speed over the crest than the baseline")] == "pending"
    assert f[("summit", "hybrid never collides")] == "yes" and f[("summit", "baseline never collides")] == "pending"
    junction = "hybrid passes without stopping while the baseline stops before the junction"
    assert f[("junction_pass_traffic", junction)] == "yes"  # stopped 0 of 2 against 1 of 1
    assert f[("junction_pass_traffic", "hybrid never collides")] == "NO"
    assert f[("all", "naive collides in adversarial runs")] == "yes"
    experiment = Experiment("p", "The description.", (), (), Path("p.toml"))
    batch = BatchResult(tmp_path, runs, 7, 0, 1, 1.0)
    figure = tmp_path / "figures" / "velocity_summit.png"
    text = readme_text(experiment, batch, summary, findings_frame(summary), [figure], tmp_path, None)
    assert "7 runs: 6 ok, 1 errors, code `" in text
    assert f"- `baseline` (1 run): {missing}" in text
    assert "![velocity_summit](figures/velocity_summit.png)" in text
    assert "| junction_pass_traffic | hybrid passes" in text and "hybrid 0.00, baseline 1.00" in text


def test_the_paper_animates_the_late_overtake_and_keeps_its_traces():
    """The pass of overtake_complete is in results/paper: a GIF for hybrid and baseline (their
    runs keep scene and trace) and the velocity figure (every first seed keeps its trace)."""
    from occsim.batch.grid import load_experiment
    from occsim.reporting.paper import PAPER_TOML

    exp = load_experiment(PAPER_TOML)
    assert "overtake_complete" in exp.animate
    kept = {r.planner: (r.keep_trace, r.keep_scene) for r in exp.runs if r.scenario == "overtake_complete"}
    assert kept["hybrid"] == (True, True) and kept["baseline"] == (True, True)
