"""The campaign without simulation: the sampler (ranges, determinism, pairing), the campaign
file, replay files that load back to the sampled scenario, the summary's counting rules and
the cross-entropy search on a synthetic objective."""

import math
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from occsim.cli import main
from occsim.errors import OccsimInputError
from occsim.campaign.campaign import CAMPAIGN_TOML, campaign_runs
from occsim.campaign.runs import check_spaces
from occsim.campaign.config import FalsifySettings, load_campaign, select
from occsim.campaign.report import safety_failures, summarise_campaign
from occsim.campaign.space import LaneOption, SampleSpace, draw_sample, draw_samples
from occsim.campaign.replay import file_stem, write_replay
from occsim.campaign.falsify import initial_state, propose, refit, score
from occsim.batch.grid import load_scenario_values
from occsim.scenarios.loader import load_scenario
from occsim.scenarios.model import Behaviour

SPACE = SampleSpace(
    scenario="junction_pass",
    lanes=(LaneOption("W2J_0", ("W2J", "J2E"), (0.7, 1.0), weight=3.0),
           LaneOption("E2J_0", ("E2J", "J2W"), (0.2, 0.4), spawn_time_s=(1.0, 2.0))),
    spawn_time_s=(0.0, 5.0), speed_frac=(0.3, 0.9), trigger_s=(0.5, 3.0),
    behaviours=(Behaviour.STOPPED, Behaviour.MAX_SPEED, Behaviour.BRAKE_THEN_ACCELERATE), duration_s=6.0,
    fixed=(("ego.start_s", 40.0),))


def test_samples_stay_inside_their_option_ranges_and_follow_the_weights():
    samples = draw_samples(SPACE, 3, 400, "junction_pass")
    for s in samples:
        opt = SPACE.lanes[0] if s.route == ("W2J", "J2E") else SPACE.lanes[1]
        assert s.lane == opt.lane
        assert opt.pos_frac[0] <= s.pos_frac <= opt.pos_frac[1]
        lo, hi = opt.spawn_time_s or SPACE.spawn_time_s
        assert lo <= s.spawn_time_s <= hi
        assert 0.3 <= s.speed_frac <= 0.9 and 0.5 <= s.trigger_s <= 3.0
        assert s.behaviour in SPACE.behaviours and s.duration_s == 6.0 and 0 <= s.seed < 2**31
    near = sum(s.lane == "W2J_0" for s in samples) / len(samples)
    assert 0.67 <= near <= 0.83  # weight 3 : 1
    assert {s.behaviour for s in samples} == set(SPACE.behaviours)
    # the per-option spawn window is honoured, and values are spread over the ranges
    far = [s.spawn_time_s for s in samples if s.lane == "E2J_0"]
    assert min(far) < 1.1 and max(far) > 1.9
    assert np.ptp([s.pos_frac for s in samples if s.lane == "W2J_0"]) > 0.25


def test_sample_k_depends_only_on_seed_label_and_k():
    a = draw_samples(SPACE, 7, 12, "junction_pass")
    assert draw_samples(SPACE, 7, 12, "junction_pass") == a
    assert draw_samples(SPACE, 7, 5, "junction_pass") == a[:5]  # a bigger campaign extends a smaller one
    assert draw_sample(SPACE, 7, 9, "junction_pass") == a[9]
    assert [s.sample_id for s in a[:2]] == ["junction_pass#0", "junction_pass#1"]
    other_seed = draw_samples(SPACE, 8, 12, "junction_pass")
    other_label = draw_samples(SPACE, 7, 12, "junction_pass_traffic")
    assert all(x.pos_frac != y.pos_frac for x, y in zip(a, other_seed))
    assert all(x.seed != y.seed for x, y in zip(a, other_label))


def test_every_sample_runs_once_per_planner_with_the_same_scenario_and_seed():
    config = select(load_campaign(CAMPAIGN_TOML), ["summit", "junction_pass_traffic"], episodes=4)
    runs = campaign_runs(config, check_spaces(config))
    assert len(runs) == 2 * 4 * 3
    by_sample = {}
    for spec, sample in runs.values():
        by_sample.setdefault(sample.sample_id, []).append(spec)
    assert len(by_sample) == 8
    for specs in by_sample.values():
        assert sorted(s.planner for s in specs) == ["baseline", "hybrid", "naive"]
        assert len({(s.seed, s.overrides_text(), s.scenario_path, s.digest) for s in specs}) == 1
    # with traffic, the samples differ from the summit's and carry the label's own digest
    digests = {spec.scenario: spec.digest for spec, _ in runs.values()}
    assert len(set(digests.values())) == 2 and all(len(d) == 16 for d in digests.values())


def test_the_shipped_campaign_covers_every_family_with_and_without_traffic():
    config = load_campaign(CAMPAIGN_TOML)
    families = {label.removesuffix("_traffic") for label in config.labels}
    assert families == {"summit", "junction_pass", "overtake_complete", "highway_merge", "highway_pass",
                        "urban_cross", "urban_turn"}
    assert len(config.labels) == 14
    for label in config.labels:
        space = config.space(label)
        own = {p.lane for p in load_scenario_values(space.scenario, ()).pursuers}
        assert own <= {o.lane for o in space.lanes}  # at least the scenario's own pursuer lane
        assert set(space.behaviours) == set(Behaviour)
    check_spaces(config)  # every lane option is a lane of interest, every window fits


def test_a_replay_file_loads_back_to_the_sampled_scenario(tmp_path):
    sample = draw_sample(SPACE, 11, 2, "junction_pass")
    path = write_replay(tmp_path, sample, "hybrid", "hybrid collided with pursuer0")
    assert path.name == f"{file_stem(sample.sample_id, 'hybrid')}.toml" == "junction_pass__hybrid__2.toml"
    text = path.read_text()
    assert f"occsim run {path} --planner hybrid --seed {sample.seed}" in text
    raw = tomllib.loads(text)
    assert raw["extends"] == "junction_pass" and raw["ego"] == {"start_s": 40.0}
    replayed = load_scenario(str(path))
    (p,) = replayed.pursuers
    assert (p.lane, p.route, p.behaviour) == (sample.lane, sample.route, sample.behaviour)
    assert (p.spawn_time_s, p.pos_frac, p.speed_frac, p.trigger_s) == \
        (sample.spawn_time_s, sample.pos_frac, sample.speed_frac, sample.trigger_s)
    assert replayed.duration_s == 6.0 and replayed.ego.start_s == 40.0
    # everything but the name is what the campaign ran (the base's other tables are inherited)
    ran = load_scenario_values("junction_pass", sample.overrides())
    assert replayed.variant == "sample junction_pass#2"
    assert replace(replayed, name=ran.name, variant=ran.variant) == ran
    assert len(ran.parked) == 2


def _config(body: str, tmp_path: Path):
    path = tmp_path / "c.toml"
    path.write_text(body)
    return load_campaign(path)


GOOD = """
[[scenario]]
name = "summit"
[[scenario.lane]]
lane = "E0_0"
route = ["E0"]
"""


@pytest.mark.parametrize("body, message", [
    (GOOD + "colour = 1\n", "unknown key 'scenario.0.lane.0.colour'"),
    (GOOD + "pos_frac = [0.9, 0.1]\n", "low 0.9 is above high 0.1"),
    (GOOD.replace('route = ["E0"]', 'route = ["E0"]\npos_frac = [0.5, 1.5]'), "scenario.0.lane.0.pos_frac must be >= 0 and <= 1, got 1.5"),
    (GOOD.replace("[[scenario]]", 'planners = ["naive", "fast"]\n[[scenario]]'), "unknown planner 'fast'"),
    (GOOD.replace('name = "summit"', 'name = "summit"\nbehaviours = ["sideways"]'), "behaviours must be"),
    (GOOD.replace('name = "summit"', 'name = "summit"\nset = { "pursuer.0.lane" = "x" }'),
     "set by the campaign itself"),
    ('[[scenario]]\nname = "summit"\n', "needs at least one [[scenario.lane]]"),
    ("episodes = 3\n", "no scenarios"),
])
def test_bad_campaign_files_fail_with_one_line(tmp_path, body, message):
    with pytest.raises(OccsimInputError, match=message.replace("[", r"\[").replace("]", r"\]")) as info:
        _config(body, tmp_path)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("lane, route, message", [
    ("J2E_0", ["J2E"], "not a lane of interest"),   # drives away from the junction, never meets the ego
    ("W2J_0", ["E2J"], "not on its first route edge"),
    ("Q_0", ["W2J"], "not in the network"),
])
def test_lanes_are_checked_against_the_network_before_any_run(tmp_path, lane, route, message):
    route_text = ", ".join(f'"{e}"' for e in route)
    config = _config(f'[[scenario]]\nname = "junction_pass"\n[[scenario.lane]]\nlane = "{lane}"\n'
                     f'route = [{route_text}]\n', tmp_path)
    with pytest.raises(OccsimInputError, match=message) as info:
        check_spaces(config)
    assert "junction_pass" in str(info.value) and "\n" not in str(info.value)


def test_spawn_windows_must_fit_in_the_episode(tmp_path):
    config = _config(GOOD.replace('name = "summit"', 'name = "summit"\nduration_s = 4.0\nspawn_time_s = [0.0, 5.0]'),
                     tmp_path)
    with pytest.raises(OccsimInputError, match="do not fit in the 4.0 s episode"):
        check_spaces(config)


def test_a_scenario_outside_the_file_gets_its_own_pursuers_lanes():
    config = select(load_campaign(CAMPAIGN_TOML), ["junction_yield"], episodes=2, seed=5)
    (space,) = config.spaces
    assert [(o.lane, o.route) for o in space.lanes] == [("W2J_0", ("W2J", "J2E"))]
    assert space.spawn_time_s == (0.0, round(25.0 / 3, 3)) and config.seed == 5 and config.episodes == 2
    empty = replace(load_campaign(CAMPAIGN_TOML), labels=(), spaces=())
    with pytest.raises(OccsimInputError, match="no pursuer to take lanes from"):
        select(empty, ["summit"])  # the plain summit has no pursuer of its own


@pytest.mark.parametrize("argv", [["--episodes", "0"], ["--planners", "naive,fast"], ["--scenarios", "nowhere"],
                                  ["--falsify-iterations", "-1"], ["--workers", "0"]])
def test_campaign_command_rejects_bad_input_with_exit_2_and_writes_nothing(tmp_path, capsys, argv):
    out = tmp_path / "out"
    assert main(["campaign", "--out", str(out), "--no-progress", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("occsim: error: ") and "\n" not in err
    assert not out.exists()


def _row(planner, collided=False, admissible=True, gap=5.0, spawned=1, status="ok", scenario="s", with_="pursuer0"):
    return {"run_id": f"{planner}{gap}{collided}{admissible}{status}", "status": status, "scenario": scenario,
            "planner": planner, "collided": collided, "collision_with": with_ if collided else "",
            "pursuer_admissible": admissible, "pursuers_spawned": spawned, "min_gap_to_pursuer_m": gap,
            "sample_id": "s#0", "seed": 1}


def test_summary_counts_collisions_among_admissible_episodes_only():
    rows = [_row("naive", True, gap=0.0), _row("naive", True, gap=0.0), _row("naive", gap=3.0),
            _row("naive", True, admissible=False, gap=0.0),           # a misplaced scripted pursuer
            _row("naive", False, admissible=None, gap=math.nan, spawned=0),   # no room: still counts
            _row("naive", status="error", gap=math.nan),
            _row("hybrid", gap=2.5), _row("hybrid", gap=7.0), _row("hybrid", True, admissible=False, gap=0.0)]
    summary = summarise_campaign(pd.DataFrame(rows), ["s"], ["hybrid", "naive"]).set_index(["scenario", "planner"])
    naive = summary.loc[("s", "naive")]
    assert (naive.episodes, naive.errors, naive.spawned, naive.admissible, naive.inadmissible) == (5, 1, 4, 4, 1)
    assert (naive.collisions, naive.with_pursuer, naive.collision_rate) == (2, 2, 0.5)
    assert 0.15 < naive.collision_ci_low < 0.5 < naive.collision_ci_high < 0.85
    assert naive.closest_m == 0.0
    hybrid = summary.loc[("s", "hybrid")]
    assert (hybrid.collisions, hybrid.admissible, hybrid.collision_rate, hybrid.closest_m) == (0, 2, 0.0, 0.0)
    assert hybrid.collision_ci_high == pytest.approx(4 / 6, abs=0.02)  # Wilson, 0 of 2
    assert summary.loc[("all", "hybrid")].episodes == 3
    # the inadmissible hybrid contact is not a safety failure; an admissible one would be
    assert len(safety_failures(pd.DataFrame(rows))) == 0
    assert len(safety_failures(pd.DataFrame(rows + [_row("baseline", True, gap=0.0)]))) == 1


def test_score_is_the_closest_approach_and_zero_at_contact():
    assert score({"status": "ok", "collided": True, "collision_with": "pursuer0", "min_gap_to_pursuer_m": 0.2}) == 0
    assert score({"status": "ok", "collided": False, "min_gap_to_pursuer_m": 3.5}) == 3.5
    assert score({"status": "ok", "collided": False, "min_gap_to_pursuer_m": math.nan}) == math.inf
    assert score({"status": "error"}) == math.inf


def test_cross_entropy_search_converges_on_a_synthetic_objective():
    space = SampleSpace("summit", (LaneOption("E0_0", ("E0",)), LaneOption("-E0_0", ("-E0",))),
                        spawn_time_s=(0.0, 10.0), trigger_s=(0.0, 4.0))
    target = np.array([0.8, 0.2, 0.6, 0.3])
    settings = FalsifySettings(iterations=8, population=24)

    def objective(c):  # lowest on the far lane, behaviour 'stopped', at the target point
        miss = (c.lane_k != 1) + (c.sample.behaviour is not Behaviour.STOPPED)
        return float(np.abs(np.array(c.unit) - target).sum()) + miss

    def run(seed):
        state, best = initial_state(space), math.inf
        for k in range(settings.iterations):
            cands = propose(space, state, np.random.default_rng([seed, k]), settings.population, "summit", k)
            scores = [objective(c) for c in cands]
            best = min(best, *scores)
            state = refit(state, cands, scores, settings)
        return state, best

    state, best = run(1)
    assert best < 0.4 and np.abs(state.mean - target).max() < 0.15
    assert state.lane_p[1] > 0.8 and state.behaviour_p[list(Behaviour).index(Behaviour.STOPPED)] > 0.6
    assert state.std.min() >= settings.min_std
    again, best_again = run(1)
    assert best_again == best and np.array_equal(again.mean, state.mean)  # seeded, deterministic
    # a population in which the pursuer never appeared leaves the distribution alone
    cands = propose(space, state, np.random.default_rng(0), 4, "summit", 3)
    assert refit(state, cands, [math.inf] * 4, settings) is state
