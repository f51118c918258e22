"""Experiment files: grid expansion, stable run ids, and up-front validation."""

import subprocess
import sys

import pytest

from occsim.errors import OccsimInputError
from occsim.batch.grid import RunSpec, load_experiment
from occsim.scenarios.validation import flatten
from occsim.planning.base import PlannerKind


def test_grid_is_the_full_product_with_precedence_and_trace_policy(experiment_file):
    path = experiment_file("""
planners = ["naive", "hybrid"]
seeds = 3
traces = "first_seed"
scenarios = ["summit_traffic"]
[set]
duration_s = 5.0
sensor.range_m = 80.0
[sweep]
"traffic.density_scale" = [0.5, 1.0]
sensor.range_m = [60.0, 90.0, 120.0]
[[scenario]]
name = "junction_pass"
planners = ["naive"]
seeds = [7, 7, 8]
sweep = {}
set = { duration_s = 2.5, "pursuer.0.spawn_time_s" = 1.0 }
""")
    exp = load_experiment(path)
    summit = [r for r in exp.runs if r.scenario == "summit_traffic"]
    junction = [r for r in exp.runs if r.scenario == "junction_pass"]
    assert len(summit) == 2 * 3 * 2 * 3 and len(junction) == 2  # duplicate seed 7 counted once
    assert exp.name == "exp" and exp.sweep_keys == ("sensor.range_m", "traffic.density_scale")
    # the sweep value beats the fixed [set] value for the same key
    assert {dict(r.overrides)["sensor.range_m"] for r in summit} == {60.0, 90.0, 120.0}
    assert {dict(r.overrides)["duration_s"] for r in summit} == {5.0}
    assert dict(junction[0].overrides) == {"duration_s": 2.5, "pursuer.0.spawn_time_s": 1.0, "sensor.range_m": 80.0}
    assert [r.seed for r in junction] == [7, 8]
    # first_seed: one kept trace per scenario x planner x sweep point
    assert sum(r.keep_trace for r in summit) == 2 * 2 * 3 and all(r.seed == 0 for r in summit if r.keep_trace)
    assert junction[0].keep_trace and not junction[1].keep_trace
    assert len({r.run_id for r in exp.runs}) == len(exp.runs) == 38
    assert summit[0].variant == "no obstacle, with traffic" and junction[0].scenario_name == "junction_pass"


def test_run_id_depends_on_parameters_only():
    a = RunSpec("summit", PlannerKind.NAIVE, 1, (("duration_s", 3.0), ("sensor.range_m", 80.0)), "summit")
    b = RunSpec("summit", PlannerKind.NAIVE, 1, (("duration_s", 3.0), ("sensor.range_m", 80.0)), "/elsewhere",
                keep_trace=True, scenario_name="x", variant="y")
    assert a.run_id == b.run_id and len(a.run_id) == 16 and int(a.run_id, 16) >= 0
    changed = [RunSpec("summit", PlannerKind.NAIVE, 2, a.overrides, "summit"),
               RunSpec("summit", PlannerKind.HYBRID, 1, a.overrides, "summit"),
               RunSpec("summit_traffic", PlannerKind.NAIVE, 1, a.overrides, "summit"),
               RunSpec("summit", PlannerKind.NAIVE, 1, (("duration_s", 3.5), ("sensor.range_m", 80.0)), "summit")]
    assert len({a.run_id, *(c.run_id for c in changed)}) == 5


def test_run_ids_are_stable_across_key_order_in_the_file(experiment_file):
    one = experiment_file('planners = ["naive"]\nscenarios = ["summit"]\n'
                                     '[set]\nduration_s = 2.0\n"sensor.range_m" = 70.0\n', "one.toml")
    two = experiment_file('scenarios = ["summit"]\nplanners = ["naive"]\n'
                                     '[set]\nsensor = { range_m = 70.0 }\nduration_s = 2.0\n', "two.toml")
    assert [r.run_id for r in load_experiment(one).runs] == [r.run_id for r in load_experiment(two).runs]


def test_flatten_turns_nested_tables_into_dotted_keys():
    assert flatten({"pursuer": {"0": {"spawn_time_s": 1.5}}, "duration_s": 3}) == {
        "pursuer.0.spawn_time_s": 1.5, "duration_s": 3}


@pytest.mark.parametrize("body, needle", [
    ('scenarios = ["summit"]\nplanets = ["naive"]\n', "unknown key 'planets'"),
    ('scenarios = ["summit"]\n[sweep]\n"ego.warp" = [1, 2]\n', "unknown key 'ego.warp'"),
    ('scenarios = ["summit"]\n[sweep]\n"sensor.range_m" = [50.0, -1.0]\n', "sensor.range_m must be > 0"),
    ('scenarios = ["summit"]\n[sweep]\n"pursuer.0.spawn_time_s" = [1.0]\n', "index 0 out of range"),
    ('scenarios = ["summit"]\n[sweep]\n"duration_s" = 3.0\n', "must be a non-empty list"),
    ('scenarios = ["nowhere"]\n', "unknown scenario 'nowhere'"),
    ('scenarios = ["summit"]\nplanners = ["psychic"]\n', "unknown planner 'psychic'"),
    ('scenarios = ["summit"]\nseeds = 0\n', "seeds must be"),
    ('scenarios = ["summit"]\ntraces = "some"\n', "traces must be one of"),
    ('[[scenario]]\nname = "summit"\ncolour = "red"\n', "unknown key 'scenario.0.colour'"),
    ('scenarios = ["summit"]\nanimate = ["junction_pass"]\n', "animate must list scenarios of the grid"),
    ('scenarios = ["summit"\n', "malformed TOML"),
    ('scenarios = ["summit", "junction_pass", "summit"]\n',
     "scenario 'summit' (scenarios.2) is listed twice (scenarios.0); list each scenario once"),
    ('scenarios = ["summit"]\n[[scenario]]\nname = "summit"\nseeds = [4]\n',
     "scenario 'summit' (scenario.0) is listed twice (scenarios.0)"),
    ('scenarios = ["summit"]\n[set]\nduration_s = nan\n',
     "scenario 'summit' with duration_s=NaN: duration_s must be a finite number > 0, got nan"),
    ('scenarios = ["summit"]\n[sweep]\n"odd.a_max" = [4.0, inf]\n',
     "with odd.a_max=Infinity: odd.a_max must be a finite number > 0, got inf"),
    ('[[scenario]]\nname = "summit"\nset = { "sensor.range_m" = -inf }\n',
     "sensor.range_m must be a finite number > 0, got -inf"),
    ('scenarios = ["summit"]\nseeds = [0, 2147483648]\n', "list of seeds from 0 to 2147483647"),
])
def test_bad_experiments_fail_with_one_line_naming_the_problem(experiment_file, body, needle):
    with pytest.raises(OccsimInputError) as info:
        load_experiment(experiment_file(body))
    message = str(info.value)
    assert needle in message and "\n" not in message


def test_two_spellings_of_one_scenario_file_are_one_scenario_named_twice(experiment_file, tmp_path):
    (tmp_path / "own.toml").write_text('extends = "summit"\n')
    (tmp_path / "sub").mkdir()
    path = experiment_file('scenarios = ["own.toml", "sub/../own.toml"]\n')
    with pytest.raises(OccsimInputError) as info:
        load_experiment(path)
    assert str(info.value) == (f"{path}: scenario 'sub/../own.toml' (scenarios.1) names the same scenario as "
                               "'own.toml' (scenarios.0); list each scenario once (variants: a [sweep], or a "
                               "scenario file that extends it)")
    # a scenario file that extends another is a scenario of its own
    (tmp_path / "own2.toml").write_text('extends = "own.toml"\nduration_s = 3.0\n')
    runs = load_experiment(experiment_file('planners = ["naive"]\nscenarios = ["own.toml", "own2.toml"]\n')).runs
    assert [r.scenario for r in runs] == ["own.toml", "own2.toml"]


def test_cli_rejects_a_bad_key_before_any_run(experiment_file, tmp_path):
    # the bad key is in the last scenario: nothing of the valid first one may run
    path = experiment_file('planners = ["naive"]\nscenarios = ["summit", "junction_pass"]\n'
                                      '[[scenario]]\nname = "overtake_abort"\nset = { "ego.warp_drive" = 9 }\n')
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "occsim.cli", "batch", str(path), "--out", str(out)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "unknown key 'ego.warp_drive'" in lines[0] and "overtake_abort" in lines[0]
    assert not out.exists()
