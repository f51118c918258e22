"""Plugged-in planners: named package.module:ClassName or by an entry point of the group
occsim.planners, they run wherever a built-in does (run, batch on both runners, report,
campaign), and the campaign's safety verdict applies to those that claim safety."""

from pathlib import Path

import pandas as pd
import pytest

from occsim.campaign.report import safety_failures
from occsim.cli import main
from occsim.errors import OccsimInputError
from occsim.planning import registry

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
HERE = Path(__file__).resolve().parent
GAP_KEEPER = "gap_keeper:GapKeeper"
RECKLESS = "plugin_planners:Reckless"


@pytest.fixture
def plugin_path(monkeypatch):
    """examples/ and this folder importable here and in every worker process."""
    for folder in (EXAMPLES, HERE):
        monkeypatch.syspath_prepend(str(folder))
    import os
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(EXAMPLES), str(HERE), os.environ.get("PYTHONPATH", "")]))
    registry.planner_class.cache_clear()
    registry.planner_digest.cache_clear()
    yield
    registry.planner_class.cache_clear()
    registry.planner_digest.cache_clear()


def test_references_resolve_and_bad_ones_are_one_line_errors(plugin_path):
    from gap_keeper import GapKeeper

    assert registry.planner_class(GAP_KEEPER) is GapKeeper
    assert registry.parse_planner("hybrid") == "hybrid"
    assert [registry.claims_safe(p) for p in ("hybrid", "baseline", "naive", GAP_KEEPER, RECKLESS)] == \
        [True, True, False, False, True]
    assert registry.planner_digest("hybrid") == "" and len(registry.planner_digest(GAP_KEEPER)) == 16
    for bad, message in (("no_such_module:X", "cannot import 'no_such_module'"),
                         ("gap_keeper:Nope", "has no 'Nope'"),
                         ("plugin_planners:NOT_A_PLANNER", "is not a class with a tick(obs, dt) method"),
                         ("fast", "unknown planner 'fast'")):
        with pytest.raises(OccsimInputError, match="^planner|^unknown") as err:
            registry.parse_planner(bad)
        assert message in str(err.value) and "\n" not in str(err.value)


def test_entry_point_planner_runs_like_its_reference(plugin_path, tmp_path, monkeypatch):
    # a distribution registering the example under the name "gap_keeper"
    site = tmp_path / "site"
    info = site / "occsim_demo_planners-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: occsim-demo-planners\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(f"[occsim.planners]\ngap_keeper = {GAP_KEEPER}\n")
    monkeypatch.syspath_prepend(str(site))
    assert registry.parse_planner("gap_keeper") == "gap_keeper"
    args = ["run", "junction_pass", "--set", "duration_s=6.0", "--planner"]
    assert main(args + ["gap_keeper", "--out", str(tmp_path / "ep")]) == 0
    assert main(args + [GAP_KEEPER, "--out", str(tmp_path / "ref")]) == 0
    a = pd.read_json(tmp_path / "ep" / "summary.json", typ="series")
    b = pd.read_json(tmp_path / "ref" / "summary.json", typ="series")
    assert a["planner"] == "gap_keeper" and b["planner"] == GAP_KEEPER
    assert a["progress_m"] == b["progress_m"] > 20.0
    ta, tb = (pd.read_parquet(tmp_path / d / "trace.parquet") for d in ("ep", "ref"))
    assert ta["v_lon"].max() <= 10.0 + 1e-9           # its cruise speed
    assert ta[["s", "l", "v_lon"]].equals(tb[["s", "l", "v_lon"]])


EXPERIMENT = f"""
name = "plugin_batch"
planners = ["naive", "{GAP_KEEPER}"]
seeds = 2
scenarios = ["junction_pass"]
[set]
duration_s = 5.0
"""


def test_example_planner_through_batch_on_both_runners_and_report(plugin_path, tmp_path, capsys):
    exp = tmp_path / "plugin.toml"
    exp.write_text(EXPERIMENT)
    tables = {}
    for name, runner in (("pool", ["--workers", "2"]), ("dask", ["--dask", "local"])):
        out = tmp_path / name
        assert main(["batch", str(exp), *runner, "--out", str(out), "--no-progress", "--strict"]) == 0
        tables[name] = pd.read_parquet(out / "runs.parquet")
    pool, dask = tables["pool"], tables["dask"]
    for t in (pool, dask):
        assert len(t) == 4 and set(t["status"]) == {"ok"}
        assert sorted(t["planner"].unique()) == sorted(["naive", GAP_KEEPER])
    cols = ["run_id", "planner", "seed", "progress_m", "max_speed_mps", "ticks", "collided"]
    assert pool[cols].sort_values("run_id").reset_index(drop=True).equals(
        dask[cols].sort_values("run_id").reset_index(drop=True))
    gk = pool[pool["planner"] == GAP_KEEPER]
    assert (gk["max_speed_mps"] <= 10.0 + 1e-6).all() and (gk["progress_m"] > 20.0).all()
    # the plug-in's code is part of its rows' code digest
    assert pool.groupby("planner")["code_digest"].first().nunique() == 2
    # a second batch into the same folder has nothing left to run
    assert main(["batch", str(exp), "--workers", "2", "--out", str(tmp_path / "pool"), "--no-progress"]) == 0
    assert "(0 run now, 4 already done)" in capsys.readouterr().out
    assert main(["report", str(tmp_path / "pool")]) == 0
    summary = pd.read_csv(tmp_path / "pool" / "summary.csv")
    assert GAP_KEEPER in set(summary["planner"])


CAMPAIGN = f"""
name = "plugin_smoke"
episodes = 3
planners = ["{GAP_KEEPER}", "{RECKLESS}"]
seed = 0

[[scenario]]
name = "summit"
duration_s = 9.0
set = {{ "ego.start_s" = 200.0 }}
spawn_time_s = [0.0, 0.5]
speed_frac = [0.0, 0.3]
trigger_s = [2.0, 4.0]
behaviours = ["stopped"]
[[scenario.lane]]
lane = "E0_0"
route = ["E0"]
pos_frac = [0.30, 0.36]
"""


def test_smoke_campaign_holds_a_plugin_that_claims_safety_to_it(plugin_path, tmp_path, capsys):
    cfg = tmp_path / "campaign.toml"
    cfg.write_text(CAMPAIGN)
    out = tmp_path / "campaign"
    code = main(["campaign", "--config", str(cfg), "--workers", "2", "--out", str(out), "--no-progress"])
    text = capsys.readouterr().out
    table = pd.read_parquet(out / "campaign.parquet")
    assert len(table) == 6 and set(table["status"]) == {"ok"}
    reckless = table[table["planner"] == RECKLESS]
    assert reckless["collided"].astype(bool).sum() >= 1   # it holds 30 m/s over the crest
    assert code == 1 and f"SAFETY FAILURE: {RECKLESS} collided" in text
    assert f"SAFETY FAILURE: {GAP_KEEPER}" not in text
    assert list(safety_failures(table)["planner"].unique()) == [RECKLESS]


def test_safety_verdict_follows_claims_safe(plugin_path):
    rows = [{"status": "ok", "planner": p, "collided": True, "pursuer_admissible": True}
            for p in ("naive", GAP_KEEPER, RECKLESS, "hybrid")]
    assert sorted(safety_failures(pd.DataFrame(rows))["planner"]) == sorted([RECKLESS, "hybrid"])
