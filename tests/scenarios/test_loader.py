import pytest

from occsim.errors import OccsimInputError
from occsim.scenarios.catalogue import builtin_names
from occsim.scenarios.loader import load_scenario
from occsim.scenarios.validation import parse_value
from occsim.scenarios.model import Behaviour

BUILTINS = ["summit", "summit_obstacle", "junction_pass", "junction_yield", "overtake_complete", "overtake_abort"]


def test_every_paper_scenario_has_a_traffic_variant():
    names = set(builtin_names())
    for n in BUILTINS:
        assert n in names and f"{n}_traffic" in names


def test_extends_inherits_and_replaces_lists():
    base, early = load_scenario("junction_pass"), load_scenario("junction_yield")
    assert early.ego == base.ego and early.sensor == base.sensor and early.net_file == base.net_file
    # a list not given again is inherited whole (the same trucks), one given replaces it
    assert early.parked == base.parked and len(early.parked) == 2
    assert len(early.pursuers) == 1 and early.pursuers[0].pos_m != base.pursuers[0].pos_m
    assert early.name == "junction_yield" and early.variant == "pursuer appears early"
    traffic = load_scenario("junction_yield_traffic")
    assert traffic.pursuers == early.pursuers and len(traffic.flows) == 3


def test_overrides_address_list_items_and_nested_tables():
    sc = load_scenario("overtake_abort", ["pursuer.0.spawn_time_s=3.5", "sensor.range_m=150",
                                          "pursuer.0.behaviour=\"max_speed\"", "traffic.density_scale=2"])
    assert sc.pursuers[0].spawn_time_s == 3.5 and sc.sensor.range_m == 150.0
    assert sc.pursuers[0].behaviour is Behaviour.MAX_SPEED
    assert parse_value("[1, 2]") == [1, 2] and parse_value("abc") == "abc"


@pytest.mark.parametrize("overrides, message", [
    (["ego.speed=3"], "unknown key 'ego.speed'"),
    (["ego.start_speed_mps=-1"], "ego.start_speed_mps must be >= 0"),
    (["ego.route=[\"S2J\", \"NOPE\"]"], "route edge 'NOPE' is not in the network"),
    (["network=\"missing.net.xml\""], "network file not found"),
    (["pursuer.3.pos_m=1"], "index 3 out of range"),
    (["pursuer.0.lane=\"E2J_0\""], "not on its first route edge"),
    (["pursuer.0.behaviour=\"teleport\""], "behaviour must be one of"),
    (["ego.goal_s=5000"], "beyond the route's end"),
    (["odd.d_max=0"], "odd.d_max must be > 0"),
    (["odd.d_obs=9"], "odd.d_obs must be between 0 and odd.d_max (8), got 9"),
    (["odd.d_obs=-1"], "odd.d_obs must be >= 0"),
    (["odd.d_max=3", "odd.d_obs=3.5"], "odd.d_obs must be between 0 and odd.d_max (3), got 3.5"),
    (["parked=[{lane=\"W2J_0\", pos_m=500.0}]"], "beyond the end of lane"),
])
def test_bad_values_give_one_line_errors_naming_the_key(overrides, message):
    with pytest.raises(OccsimInputError) as err:
        load_scenario("junction_pass", overrides)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_the_observed_braking_bound_defaults_to_4_or_d_max_if_lower():
    assert load_scenario("junction_pass", ()).odd.d_obs == 4.0
    assert load_scenario("junction_pass", ("odd.d_max=3",)).odd.d_obs == 3.0
    assert load_scenario("junction_pass", ("odd.d_obs=0",)).odd.d_obs == 0.0


def test_a_user_scenario_file_against_a_sumocfg(tmp_path):
    from occsim.scenarios.catalogue import networks_dir
    cfg = networks_dir() / "t_junction" / "t_junction.sumocfg"
    f = tmp_path / "mine.toml"
    f.write_text(f'network = "{cfg}"\nduration_s = 5\n[ego]\nroute = ["E2J", "J2W"]\nstart_s = 20\n'
                 'start_speed_mps = 5\ngoal_s = 250\n')
    sc = load_scenario(str(f))
    assert sc.name == "mine" and sc.net_file.name == "t_junction.net.xml"
    assert [p.name for p in sc.additional_files] == ["t_junction.poly.add.xml"]
