import math

import pytest

from occsim.errors import OccsimInputError
from occsim.planning.base import PlannerKind
from occsim.scenarios.model import Behaviour
from occsim.scenarios.validation import (Where, apply_override, check_keys, choice, choice_list, integer, interval,
                                         number, parse_assignment, planner_list, read_toml, require)


def _message(fn, *args, **kwargs) -> str:
    with pytest.raises(OccsimInputError) as info:
        fn(*args, **kwargs)
    assert "\n" not in str(info.value)
    return str(info.value)


def test_unknown_and_missing_keys_are_named_by_their_full_path_after_the_file():
    at = Where("c.toml", "scenario.0") / "lane" / 1
    assert str(at) == "c.toml: scenario.0.lane.1" and str(Where() / "ego") == "ego"
    assert _message(check_keys, {"lane": "x", "colour": 1}, {"lane"}, at) == \
        "c.toml: unknown key 'scenario.0.lane.1.colour' (allowed: lane)"
    assert _message(check_keys, {"speed": 1}, {"route", "goal_s"}, "ego") == \
        "unknown key 'ego.speed' (allowed: goal_s, route)"
    assert _message(check_keys, 3, {"a"}, "ego") == "ego must be a table"
    assert _message(require, {"route": []}, ("route", "goal_s"), "ego") == "missing required key 'ego.goal_s'"


def test_numbers_are_finite_and_in_range_and_booleans_are_not_numbers():
    assert number(3, "x", 0.0, open_lo=True) == 3.0 and isinstance(number(3, "x"), float)
    assert _message(number, 0, "odd.d_max", 0.0, open_lo=True) == "odd.d_max must be > 0, got 0"
    assert _message(number, 1.5, "f", 0.0, 1.0) == "f must be >= 0 and <= 1, got 1.5"
    assert _message(number, True, "f", 0.0) == "f must be a finite number >= 0, got True"
    for bad in (math.nan, math.inf):
        assert "must be a finite number" in _message(number, bad, "duration_s", 0.0, open_lo=True)
    assert integer(2, "n", 2) == 2
    assert _message(integer, 1.0, "n", 1) == "n must be an integer >= 1, got 1.0"
    assert interval([1, 2], "r", 0.0) == (1.0, 2.0)
    assert _message(interval, [0.9, 0.1], "r", 0.0) == "r: low 0.9 is above high 0.1"


def test_choices_and_planner_lists():
    assert choice("stopped", "b", Behaviour) is Behaviour("stopped")
    assert "b must be one of constant" in _message(choice, "teleport", "b", Behaviour)
    assert choice_list(["stopped", "stopped"], "bs", Behaviour) == (Behaviour("stopped"),)
    assert planner_list(["naive", "hybrid", "naive"], "f") == (PlannerKind.NAIVE, PlannerKind.HYBRID)
    assert "unknown planner 'fast'" in _message(planner_list, ["fast"], "--planners")
    assert _message(planner_list, [], "f") == "f: planners must be a non-empty list of names, got []"


def test_set_assignments_parse_toml_literals_and_address_list_items():
    raw = {"pursuer": [{"pos_m": 1.0}], "ego": {}}
    for item in ("pursuer.0.pos_m=2.5", "ego.route=[\"E0\"]", "sensor.range_m = 80", "variant=plain text"):
        apply_override(raw, *parse_assignment(item))
    assert raw == {"pursuer": [{"pos_m": 2.5}], "ego": {"route": ["E0"]}, "sensor": {"range_m": 80},
                   "variant": "plain text"}
    assert "index 3 out of range" in _message(apply_override, raw, "pursuer.3.pos_m", 1)
    assert _message(parse_assignment, "duration_s") == "override must be key=value, got 'duration_s'"
    assert _message(apply_override, raw, "ego..x", 1) == "bad override key 'ego..x'"


def test_a_malformed_toml_file_is_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[ego\nroute = []\n")
    assert _message(read_toml, bad).startswith(f"malformed TOML in {bad}: ")
    assert _message(read_toml, tmp_path / "none.toml", "campaign") == f"campaign file not found: {tmp_path / 'none.toml'}"
