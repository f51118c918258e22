"""The CI smoke subset of the adversarial campaign, with real SUMO on two worker processes:
short episodes whose pursuers are drawn from the tracked hidden set where they can reach the
ego (experiments/campaign_smoke.toml). The safe planners must never collide with an admissible
pursuer; the naive planner, on the very same samples, must collide often."""

from dataclasses import replace
from pathlib import Path

import re

import pandas as pd
import pytest

from occsim.batch.runner import run_batch
from occsim.campaign.campaign import CAMPAIGN_TABLE, FAILURES, run_campaign, run_with_search
from occsim.campaign.config import load_campaign, select
from occsim.campaign.report import admissible_mask, safety_failures
from occsim.campaign.falsify import FALSIFY, run_search
from occsim.batch.grid import Experiment, RunSpec
from occsim.batch.pool_runner import ProcessRunner
from occsim.planning.base import PlannerKind
from occsim.scenarios.loader import load_scenario

# the smoke and regression files are examples of the checkout, not package data
REPO = Path(__file__).resolve().parents[2]
SMOKE_TOML = REPO / "experiments" / "campaign_smoke.toml"
# safe-planner collisions the campaign once found, kept as replay files once fixed
REGRESSIONS = sorted((REPO / "experiments").glob("campaign_failure_*.toml"))


@pytest.fixture(scope="module")
def runner():
    with ProcessRunner(2) as pool:  # one warmed-up pool for every batch of this file
        yield pool


@pytest.fixture(scope="module")
def smoke(runner, tmp_path_factory):
    config = load_campaign(SMOKE_TOML)
    result, search = run_with_search(config, tmp_path_factory.mktemp("smoke"), runner, progress=False)
    assert search is None  # the smoke file does not search
    return config, result


def _collided(frame: pd.DataFrame) -> pd.Series:
    return frame["collided"] == True  # noqa: E712 (object column: True, False or None)


def test_every_sample_ran_once_for_every_planner_without_errors(smoke):
    config, result = smoke
    table = result.table
    assert len(table) == len(config.labels) * config.episodes * 3
    assert (table["status"] == "ok").all(), table.loc[table["status"] != "ok", "error"].tolist()
    per_sample = table.groupby("sample_id")["planner"].apply(sorted)
    assert all(planners == ["baseline", "hybrid", "naive"] for planners in per_sample)
    # paired: one set of sampled parameters and one SUMO seed per sample
    params = ["p_lane", "p_route", "p_spawn_time_s", "p_pos_frac", "p_speed_frac", "p_behaviour", "p_trigger_s",
              "seed"]
    assert (table.groupby("sample_id")[params].nunique() == 1).all().all()
    # each pursuer was drawn from the hidden set, so it spawned and was admissible
    assert (table["pursuers_spawned"] == 1).all() and admissible_mask(table).all()
    # and SUMO did insert it: a gap to it was measured in every episode (SUMO refuses, with
    # only a printed error, a car too fast to stop for an unprioritised junction just ahead)
    assert table["min_gap_to_pursuer_m"].notna().all(), table.loc[table["min_gap_to_pursuer_m"].isna(), "run_id"]
    on_disk = pd.read_parquet(result.out_dir / CAMPAIGN_TABLE)
    assert list(on_disk["run_id"]) == list(table["run_id"])


def test_hybrid_and_baseline_never_collide_with_an_admissible_pursuer(smoke):
    _, result = smoke
    failures = safety_failures(result.table)
    report = []
    for row in failures.itertuples(index=False):
        stem = f"{row.scenario}__{row.planner}__{row.sample_id.split('#')[1]}"
        text = (result.out_dir / FAILURES / f"{stem}.toml").read_text()
        report.append(f"{row.planner} on {row.scenario} ({row.sample_id}), replay file:\n{text}")
    safe = result.table[result.table["planner"].isin(["hybrid", "baseline"])]
    assert len(safe) == 2 * len(result.table) // 3
    assert not report, "safe planner collisions:\n" + "\n".join(report)


def test_the_naive_planner_collides_often_on_the_same_samples(smoke):
    config, result = smoke
    summary = result.summary.set_index(["scenario", "planner"])
    naive = summary.loc[("all", "naive")]
    assert naive.admissible == len(config.labels) * config.episodes
    assert naive.collision_rate >= 0.25 and naive.collision_ci_low >= 0.15  # measured: 0.33 [0.23, 0.45] (23/70)
    assert summary.loc[("summit", "naive")].collision_rate >= 0.5  # the stopped car beyond the crest
    assert naive.with_pursuer == naive.collisions
    assert naive.closest_m == 0.0


def test_the_naive_planner_is_caught_on_the_new_networks_and_the_safe_planners_are_not(smoke):
    config, result = smoke
    summary = result.summary.set_index(["scenario", "planner"])
    new = [label for label in ("urban_cross", "highway_pass") if label in config.labels]
    assert len(new) == 2  # the urban grid and the highway (issue 20)
    for label in new:
        for planner in ("hybrid", "baseline", "naive"):
            row = summary.loc[(label, planner)]
            assert row.admissible == config.episodes
        for planner in ("hybrid", "baseline"):
            assert summary.loc[(label, planner)].collisions == 0
    # the car from the side street that speeds up as it comes into view (measured: 6 of 14)
    assert summary.loc[("urban_cross", "naive")].collision_rate >= 0.25
    # a stopped car in the trucks' shadow (measured: 3 of 14)
    assert summary.loc[("highway_pass", "naive")].collisions >= 1
    # each safe planner met the pursuer up close on each label: these samples test it
    # (measured: hybrid 9.3 and 1.3 m, baseline 10.8 and 1.7 m)
    assert max(summary.loc[(label, p)].closest_m for label in new for p in ("hybrid", "baseline")) < 15.0


def test_every_collision_is_saved_and_its_file_replays_it(smoke, runner):
    _, result = smoke
    hits = result.table[_collided(result.table)]
    assert len(result.failures) == len(hits) > 0
    assert sorted(p.name for p in (result.out_dir / FAILURES).glob("*.toml")) == sorted(p.name for p in result.failures)
    for path in result.failures:
        (pursuer,) = load_scenario(str(path)).pursuers
        assert pursuer.spawns_in_hidden_set
    # replay two naive failures from their files alone: same contact, same closest approach
    chosen = hits[hits["planner"] == "naive"].head(2)
    specs = []
    for row in chosen.itertuples(index=False):
        path = result.out_dir / FAILURES / f"{row.scenario}__naive__{row.sample_id.split('#')[1]}.toml"
        specs.append(RunSpec(path.stem, PlannerKind.NAIVE, int(row.seed), (), str(path)))
    replay = run_batch(Experiment("replay", "", tuple(specs), (), result.out_dir / "none"),
                       result.out_dir / "replay", runner, progress=False).table
    assert replay["collided"].tolist() == [True] * len(chosen)
    assert replay["first_collision_time_s"].tolist() == chosen["first_collision_time_s"].tolist()
    assert replay["min_gap_to_pursuer_m"].tolist() == chosen["min_gap_to_pursuer_m"].tolist()


def test_a_resumed_campaign_runs_nothing_again(smoke, runner):
    config, result = smoke
    again = run_campaign(config, result.out_dir, runner, progress=False)
    assert (again.batch.executed, again.batch.skipped) == (0, len(result.table))
    pd.testing.assert_frame_equal(again.summary, result.summary)


def test_the_falsification_search_finds_the_naive_planners_contact(smoke, runner):
    config, result = smoke
    small = select(config, ["summit"], planners=(PlannerKind.NAIVE,), falsify_iterations=3)
    small = replace(small, falsify=replace(small.falsify, population=4))
    search = run_search(small, result.labels, result.out_dir, runner, progress=False)
    (best,) = search.best.itertuples(index=False)
    assert best.closest_m == 0.0 and best.contact
    assert search.table["score_m"].min() == 0.0
    contacts = search.table[search.table["collided"] == True]  # noqa: E712
    assert len(contacts) >= 1 and all(Path(f).is_file() for f in contacts["replay_file"])
    # it stops at the first iteration with a contact: no approach can be closer
    assert search.table["iteration"].max() == best.iteration
    assert (search.table["iteration"] == 0).sum() == 4
    (path,) = search.files
    assert path.parent == result.out_dir / FALSIFY / "best" and f"--seed {best.seed}" in path.read_text()
    replayed = load_scenario(str(path)).pursuers[0]
    assert (replayed.pos_frac, replayed.behaviour.value) == (best.pos_frac, best.behaviour)


def test_saved_safe_planner_collisions_stay_fixed(runner, tmp_path):
    specs = []
    for path in REGRESSIONS:
        planner, seed = re.search(r"--planner (\w+) --seed (\d+)", path.read_text()).groups()
        specs.append(RunSpec(path.stem, PlannerKind(planner), int(seed), (), str(path)))
    assert len(specs) >= 4 and {s.planner for s in specs} == {PlannerKind.BASELINE, PlannerKind.HYBRID}
    table = run_batch(Experiment("regressions", "", tuple(specs), (), tmp_path / "none"), tmp_path, runner,
                      progress=False).table
    assert (table["status"] == "ok").all(), table["error"].tolist()
    assert (table["pursuers_spawned"] == 1).all()
    assert not _collided(table).any(), table.loc[_collided(table), "scenario"].tolist()
