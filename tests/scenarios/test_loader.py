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
    (["odd.hidden_obey_signals=true"], "odd.hidden_obey_signals = true is not supported"),
    (["odd.hidden_obey_signals=1"], "odd.hidden_obey_signals must be true or false, got 1"),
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


# ---- bad input, widened (issue 23): every user mistake a one-line OccsimInputError ---------------

def _one_line(spec, overrides=()) -> str:
    with pytest.raises(OccsimInputError) as err:
        load_scenario(spec, list(overrides))
    message = str(err.value)
    assert "\n" not in message and message
    return message


@pytest.mark.parametrize("overrides, message", [
    (['ego.route=["S2J", "J2S"]'], "ego.route: route edge 'J2S' is not reachable from edge 'S2J'"),
    (['ego.route=["J2W", "S2J"]'], "ego.route: route edge 'S2J' is not reachable from edge 'J2W'"),
    (['pursuer.0.route=["W2J", "J2W"]'], "pursuer.0.route: route edge 'J2W' is not reachable from edge 'W2J'"),
    (["ego.start_s=5000", "ego.goal_s=6000"], "ego.start_s = 5000.0 is beyond the route's end (299.92 m)"),
    (["ego.start_s=120", "ego.goal_s=160"],
     "ego.start_s = 120.0 puts the ego's front (122.25 m) past its first route lane 'S2J_0' (92.50 m)"),
    (["ego.goal_s=10"], "ego.goal_s (10.0) must be beyond ego.start_s (32.5)"),
    (["ego.goal_s=32.5"], "ego.goal_s (32.5) must be beyond ego.start_s (32.5)"),
])
def test_routes_and_ego_positions_that_cannot_be_driven(overrides, message):
    assert message in _one_line("junction_pass", overrides)


def test_the_ego_may_start_with_its_front_just_short_of_the_first_lanes_end():
    # S2J_0 is 92.50 m long and the ego 4.5 m: a centre at 90.24 m keeps its front on it
    assert load_scenario("junction_pass", ["ego.start_s=90.24"]).ego.start_s == 90.24
    assert "past its first route lane" in _one_line("junction_pass", ["ego.start_s=90.26"])


ON_EGO_LANE = ['pursuer.0.route=["S2J", "J2W"]', 'pursuer.0.lane="S2J_0"']


@pytest.mark.parametrize("pos_m, inside", [(33.0, True), (39.2, True), (30.5, True), (39.3, False), (30.2, False)])
def test_a_pursuer_inside_the_ego_at_spawn_is_refused(pos_m, inside):
    # the ego's centre at 32.5 m, 4.5 m long: it covers 30.25-34.75 m; the pursuer (front at
    # pos_m, 4.5 m long) covers pos_m - 4.5 .. pos_m
    overrides = ON_EGO_LANE + [f"pursuer.0.pos_m={pos_m}"]
    if inside:
        assert _one_line("junction_pass", overrides) == (
            f"pursuer.0 (front at {pos_m} m on lane 'S2J_0') is inside the ego's footprint at t = 0 "
            "(the ego's centre at ego.start_s = 32.5 m)")
    else:
        assert load_scenario("junction_pass", overrides).pursuers[0].pos_m == pos_m


def test_only_pursuers_present_at_t0_and_scripted_vehicles_are_checked_against_the_ego():
    later = load_scenario("junction_pass", ON_EGO_LANE + ["pursuer.0.pos_m=33", "pursuer.0.spawn_time_s=2"])
    assert later.pursuers[0].spawn_time_s == 2.0  # by then the ego has moved on
    drawn = load_scenario("junction_pass", ON_EGO_LANE + ["pursuer.0.pos_frac=0.5"])
    assert drawn.pursuers[0].pos_frac == 0.5  # drawn from the hidden set: never where the ego is
    # the overtaking truck (12 m, front at 124.25 m on E0) and an ego moved under it
    start = load_scenario("overtake_complete").ego.start_s
    assert start < 124.25 - 12 - 2.25
    assert _one_line("overtake_complete", ["ego.start_s=118", "pursuer=[]"]).startswith(
        "vehicle.0 (front at 124.25 m on lane 'E0_0') is inside the ego's footprint at t = 0")


def _net_copy(tmp_path, text: str) -> str:
    path = tmp_path / "broken.net.xml"
    path.write_text(text)
    return f'network="{path}"'


def _t_junction_text() -> str:
    from occsim.scenarios.catalogue import networks_dir
    return (networks_dir() / "t_junction" / "t_junction.net.xml").read_text()


@pytest.mark.parametrize("corrupt, message", [
    (lambda t: t[: len(t) // 2], "malformed XML at line "),
    (lambda t: "", "malformed XML at line 1, column 0 (no element found)"),
    (lambda t: "not xml at all", "malformed XML at line 1, column 0 (syntax error)"),
    (lambda t: "<additional/>", "it has no lanes (not a SUMO .net.xml?)"),
    (lambda t: t.replace('length="', 'length="x', 1), "not a SUMO network (ValueError: could not convert"),
    (lambda t: t.replace('<net version="', '<net versio="', 1), "not a SUMO network (KeyError: 'version')"),
])
def test_a_corrupt_network_file_is_one_line_naming_it(tmp_path, corrupt, message):
    setting = _net_copy(tmp_path, corrupt(_t_junction_text()))
    got = _one_line("junction_pass", [setting])
    assert got.startswith(f"cannot read network {tmp_path / 'broken.net.xml'}: ") and message in got


def _user_scenario(tmp_path, network: str, additional: list[str] = ()) -> str:
    f = tmp_path / "mine.toml"
    listed = ", ".join(f'"{a}"' for a in additional)
    f.write_text(f'network = "{network}"\nadditional = [{listed}]\nduration_s = 5\n[ego]\nroute = ["S2J", "J2W"]\n'
                 'start_s = 32.5\nstart_speed_mps = 5\ngoal_s = 165\n')
    return str(f)


def _sumocfg(tmp_path, net: str, additional: str | None = None) -> str:
    cfg = tmp_path / "mine.sumocfg"
    extra = f'<additional-files value="{additional}"/>' if additional else ""
    cfg.write_text(f'<configuration><input><net-file value="{net}"/>{extra}</input></configuration>')
    return str(cfg)


def test_a_sumocfg_naming_a_missing_or_no_net_file_or_itself_malformed(tmp_path):
    from occsim.scenarios.catalogue import networks_dir
    net = networks_dir() / "t_junction" / "t_junction.net.xml"
    cfg = _sumocfg(tmp_path, "gone.net.xml")
    assert _one_line(_user_scenario(tmp_path, cfg)) == f"file named in mine.sumocfg not found: {tmp_path / 'gone.net.xml'}"
    cfg = _sumocfg(tmp_path, str(net), "nowhere.poly.xml")
    assert _one_line(_user_scenario(tmp_path, cfg)) == \
        f"file named in mine.sumocfg not found: {tmp_path / 'nowhere.poly.xml'}"
    (tmp_path / "mine.sumocfg").write_text("<configuration><input/></configuration>")
    assert _one_line(_user_scenario(tmp_path, cfg)) == f"{cfg} names no net-file"
    (tmp_path / "mine.sumocfg").write_text("<configuration><input>")
    assert _one_line(_user_scenario(tmp_path, cfg)).startswith(f"cannot read {cfg}: ")


def test_additional_files_loaded_twice_or_defining_an_id_twice_are_refused_before_sumo(tmp_path):
    from occsim.scenarios.catalogue import networks_dir
    folder = networks_dir() / "t_junction"
    cfg, polys = folder / "t_junction.sumocfg", folder / "t_junction.poly.add.xml"
    # the case: the .sumocfg already loads the polygon file the scenario lists
    assert _one_line(_user_scenario(tmp_path, str(cfg), [str(polys)])) == (
        "additional.0: t_junction.poly.add.xml is already loaded by t_junction.sumocfg (SUMO would load "
        "its shapes twice); list it once")
    # the built-in network name loads it too
    assert _one_line(_user_scenario(tmp_path, "t_junction", [str(polys)])).startswith(
        "additional.0: t_junction.poly.add.xml is already loaded by the built-in network 't_junction'")
    # a copy under another name defines the same polygon ids
    copy = tmp_path / "buildings.add.xml"
    copy.write_text(polys.read_text())
    assert _one_line(_user_scenario(tmp_path, str(cfg), [str(copy)])) == (
        "additional.0: poly 'building_sw' of buildings.add.xml is defined also in t_junction.poly.add.xml "
        "(t_junction.sumocfg); SUMO refuses duplicate ids")
    # one id twice in one file; a poly and a poi may share an id, as in SUMO
    copy.write_text('<additional><poly id="a" shape="0,0 1,0 1,1"/><poi id="a" x="0" y="0"/>'
                    '<poly id="a" shape="0,0 2,0 2,2"/></additional>')
    assert _one_line(_user_scenario(tmp_path, str(folder / "t_junction.net.xml"), [str(copy)])) == (
        "additional.0: poly 'a' of buildings.add.xml is defined twice in it; SUMO refuses duplicate ids")
    copy.write_text('<additional><poly id="a" shape="0,0 1,0 1,1"/><poi id="a" x="0" y="0"/></additional>')
    sc = load_scenario(_user_scenario(tmp_path, str(folder / "t_junction.net.xml"), [str(copy)]))
    assert sc.additional_files == (copy,)
    copy.write_text("<additional><poly id=")
    assert _one_line(_user_scenario(tmp_path, str(cfg), [str(copy)])) == \
        "additional.0: cannot read buildings.add.xml: malformed XML at line 1, column 12 (unclosed token)"


def _numeric_keys():
    """Every number of the scenario format, addressed as --set would, with a built-in that
    has the list item it belongs to (so that a new number key is covered without editing)."""
    from occsim.scenarios import loader as L
    tables = [("", L._TOP, "junction_pass"), ("ego.", L._EGO, "junction_pass"), ("sensor.", L._SENSOR, "summit"),
              ("odd.", L._ODD, "summit"), ("planner.", L._PLANNER, "summit"), ("traffic.", L._TRAFFIC, "summit"),
              ("parked.0.", L._PARKED, "junction_pass"), ("vehicle.0.", L._VEHICLE, "overtake_complete"),
              ("pursuer.0.", L._PURSUER, "junction_pass"), ("traffic.flow.0.", L._FLOW, "junction_pass_traffic")]
    return [(spec, prefix + key) for prefix, schema, spec in tables for key, kind in schema.items()
            if kind in (L._NUM, L._INT)]


@pytest.mark.parametrize("spec, key", _numeric_keys())
def test_nan_and_inf_in_any_number_are_refused_naming_the_key(spec, key):
    for literal in ("nan", "inf", "-inf"):
        message = _one_line(spec, [f"{key}={literal}"])
        assert message.startswith(f"{key} must be ") and message.endswith(f"got {float(literal)!r}")


def test_nan_written_in_a_scenario_file_is_refused_like_an_override(tmp_path):
    f = tmp_path / "mine.toml"
    f.write_text('extends = "summit"\n[sensor]\nrange_m = nan\n')
    assert _one_line(str(f)) == "sensor.range_m must be a finite number > 0, got nan"
    f.write_text('extends = "summit"\n[[pursuer]]\nroute = ["E0"]\nlane = "E0_0"\npos_m = 10.0\nspeed_mps = +inf\n')
    assert _one_line(str(f)) == "pursuer.0.speed_mps must be a finite number >= 0, got inf"


@pytest.mark.parametrize("overrides, message", [
    (['additional=["nope.add.xml"]'], "additional file not found: nope.add.xml"),
    (['route_files=["nope.rou.xml"]'], "route_files file not found: nope.rou.xml"),
    (['parked.0.lane="Q_0"'], "parked.0.lane 'Q_0' is not in the network"),
    (['pursuer.0.lane="Q_0"'], "pursuer.0.lane 'Q_0' is not in the network"),
    (["pursuer.0.pos_m=900"], "pursuer.0.pos_m = 900 is beyond the end of lane 'W2J_0' (192.50 m)"),
])
def test_files_lanes_and_positions_that_do_not_exist(overrides, message):
    assert message in _one_line("junction_pass", overrides)


def test_a_network_of_another_kind_and_broken_extends_chains(tmp_path):
    other = tmp_path / "roads.xml"
    other.write_text("<net/>")
    assert _one_line("junction_pass", [f'network="{other}"']) == \
        f"network must be a built-in name, a .net.xml or a .sumocfg: {other}"
    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    a.write_text('extends = "b.toml"\n')
    b.write_text('extends = "a.toml"\n')
    assert _one_line(str(a)).startswith("extends chain too deep at ")
    a.write_text("extends = 3\n")
    assert _one_line(str(a)) == f"extends must be a scenario name or path in {a}"


def test_a_sumocfg_s_route_files_run_as_background_traffic(tmp_path):
    """A .sumocfg's route-files are the scenario's own traffic: loaded (before the scenario's
    own route_files), checked to exist, and their vehicles drive in SUMO."""
    from occsim.episode.loop import run_episode
    from occsim.planning.base import PlannerKind
    from occsim.scenarios.catalogue import networks_dir

    net = networks_dir() / "t_junction" / "t_junction.net.xml"
    (tmp_path / "cars.rou.xml").write_text(
        '<routes><route id="r" edges="W2J J2E"/>'
        '<vehicle id="cfg_car" route="r" depart="0" departPos="10" departSpeed="8"/></routes>')
    cfg = tmp_path / "mine.sumocfg"
    cfg.write_text(f'<configuration><input><net-file value="{net}"/>'
                   '<route-files value="cars.rou.xml"/></input></configuration>')
    sc = load_scenario(_user_scenario(tmp_path, str(cfg)))
    assert sc.route_files == ((tmp_path / "cars.rou.xml").resolve(),)
    scene = run_episode(sc, PlannerKind("naive"), record_scene=True).scene
    car = scene[scene["id"] == "cfg_car"]
    assert len(car) > 20 and car["x"].iloc[-1] > car["x"].iloc[0] + 10.0  # it drove east
    (tmp_path / "cars.rou.xml").unlink()
    assert _one_line(_user_scenario(tmp_path, str(cfg))) == \
        f"file named in mine.sumocfg not found: {(tmp_path / 'cars.rou.xml').resolve()}"
