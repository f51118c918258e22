"""The campaign's generated-junction family: ``[generated]`` in a campaign file becomes one
campaign scenario per drawn junction, built into the output folder; a tiny real run."""

from pathlib import Path

import pytest

from occsim.batch.pool_runner import ProcessRunner
from occsim.campaign.campaign import CAMPAIGN_TOML, campaign_runs, run_campaign
from occsim.campaign.config import load_campaign, select
from occsim.campaign.generated import GENERATED_DIR, materialise
from occsim.campaign.runs import check_spaces
from occsim.errors import OccsimInputError
from occsim.planning.base import PlannerKind
from occsim.scenarios.junctions import draw_layout
from occsim.scenarios.model import Behaviour

FILE = """
episodes = 2
planners = ["hybrid", "baseline"]

[generated]
count = 2
seed = 3
duration_s = 12.0
spawn_time_s = [0.0, 4.0]
pos_frac = [0.7, 1.0]
behaviours = ["constant", "stopped"]

[[scenario]]
name = "summit"
[[scenario.lane]]
lane = "E0_0"
route = ["E0"]
"""


def _load(tmp_path: Path, body: str = FILE):
    path = tmp_path / "c.toml"
    path.write_text(body)
    return load_campaign(path)


def test_a_generated_family_becomes_one_scenario_per_junction_in_the_output_folder(tmp_path):
    config = _load(tmp_path)
    assert config.labels == ("summit",) and config.generated.count == 2
    out = tmp_path / "out"
    full = materialise(config, out)
    assert full.labels == ("summit", "junction_3", "junction_4") and full.generated is None
    for label, seed in (("junction_3", 3), ("junction_4", 4)):
        space = full.space(label)
        folder = out / GENERATED_DIR / label
        assert Path(space.scenario) == (folder / f"{label}.toml").resolve()
        assert (folder / f"{label}.net.xml").is_file() and (folder / f"{label}.poly.add.xml").is_file()
        assert space.duration_s == 12.0 and space.spawn_time_s == (0.0, 4.0)
        assert space.behaviours == (Behaviour.CONSTANT, Behaviour.STOPPED)
        assert all(o.pos_frac == (0.7, 1.0) for o in space.lanes)
        # cross traffic from every other arm, never from the ego's own approach
        arms = {a.name for a in draw_layout(seed).arms} - {"S"}
        assert {o.route[0][0] for o in space.lanes} == arms
    infos = check_spaces(full)  # every lane option is a lane of interest and every window fits
    runs = campaign_runs(full, infos)
    assert len(runs) == 3 * 2 * 2
    # building the family again gives the same files, so a rerun resumes rather than reruns
    again = check_spaces(materialise(config, out))
    assert {k: v.digest for k, v in again.items()} == {k: v.digest for k, v in infos.items()}


def test_select_keeps_the_family_only_when_asked_for(tmp_path):
    config = _load(tmp_path)
    assert select(config, None).generated == config.generated
    assert select(config, ["summit"]).generated is None
    only = select(config, ["generated"])
    assert only.labels == () and only.generated == config.generated
    with pytest.raises(OccsimInputError, match="no \\[generated\\] family"):
        select(_load(tmp_path, FILE.split("[generated]")[0] + FILE.split("behaviours = [\"constant\", \"stopped\"]")[1]),
               ["generated"])


@pytest.mark.parametrize("table, message", [
    ("count = 0", "generated.count must be an integer >= 1"),
    ("seed = 1", "needs count"),
    ("count = 2\ncolour = 1", "unknown key 'generated.colour'"),
    ("count = 2\nduration_s = 5.0\nspawn_time_s = [0.0, 6.0]", "do not fit in the 5.0 s episode"),
    ("count = 2\npos_frac = [0.5, 1.5]", "generated.pos_frac must be >= 0 and <= 1"),
])
def test_bad_generated_tables_fail_with_one_line(tmp_path, table, message):
    with pytest.raises(OccsimInputError, match=message.replace("[", r"\[")) as info:
        _load(tmp_path, f"[generated]\n{table}\n")
    assert "\n" not in str(info.value)


def test_the_shipped_campaign_names_a_generated_family():
    config = load_campaign(CAMPAIGN_TOML)
    assert config.generated is not None and config.generated.count >= 4
    assert set(config.generated.behaviours) == set(Behaviour)
    # it draws every turn and both arm counts
    layouts = [draw_layout(s) for s in config.generated.seeds()]
    assert {l.turn.value for l in layouts} == {"straight", "left", "right"}
    assert {len(l.arms) for l in layouts} == {3, 4}


def test_a_tiny_generated_campaign_runs_with_real_sumo(tmp_path):
    config = select(_load(tmp_path), ["generated"], episodes=1, planners=(PlannerKind.NAIVE,))
    with ProcessRunner(1) as runner:
        result = run_campaign(config, tmp_path / "out", runner, progress=False)
    table = result.table
    assert len(table) == 2 and (table["status"] == "ok").all(), table["error"].tolist()
    assert set(table["scenario"]) == {"junction_3", "junction_4"}
    assert (table["pursuers_spawned"] == 1).all() and (table["pursuer_admissible"] == True).all()  # noqa: E712
    assert set(result.summary["scenario"]) >= {"junction_3", "junction_4"}


def test_bad_input_beside_a_family_fails_before_the_junctions_are_built(tmp_path):
    from occsim.campaign.campaign import run_with_search

    config = _load(tmp_path, FILE.replace('lane = "E0_0"', 'lane = "nowhere_0"'))
    with pytest.raises(OccsimInputError, match="nowhere_0"):
        run_with_search(config, tmp_path / "out", ProcessRunner(1), progress=False)
    assert not (tmp_path / "out").exists()


def test_on_the_shipped_family_s_sixth_junction_the_naive_planner_is_caught_and_the_safe_ones_are_not(tmp_path):
    """Junction 5 of the shipped generated family (4 arms, the ego's road of 2 lanes), its first
    10 samples as the shipped campaign draws them: treating unseen space as empty, the naive
    planner crosses into a pursuer (sample 3, a max-speed car from the north arm); the hybrid
    and the baseline, on the same samples, never collide. The generated family's pursuers are
    therefore a real test of the safe planners, not only harmless traffic."""
    shipped = load_campaign(CAMPAIGN_TOML)
    body = "\n".join([
        "episodes = 10", 'planners = ["hybrid", "baseline", "naive"]', f"seed = {shipped.seed}", "[generated]",
        "count = 1", "seed = 5", f"duration_s = {shipped.generated.duration_s}",
        f"spawn_time_s = {list(shipped.generated.spawn_time_s)}", f"speed_frac = {list(shipped.generated.speed_frac)}",
        f"trigger_s = {list(shipped.generated.trigger_s)}", f"pos_frac = {list(shipped.generated.pos_frac)}"])
    with ProcessRunner(2) as runner:
        table = run_campaign(_load(tmp_path, body), tmp_path / "out", runner, progress=False).table
    assert len(table) == 30 and (table["status"] == "ok").all(), table["error"].tolist()
    assert (table["pursuer_admissible"] == True).all()  # noqa: E712
    collided = table.groupby("planner")["collided"].sum()
    assert collided["naive"] >= 1
    assert collided["hybrid"] == 0 and collided["baseline"] == 0
