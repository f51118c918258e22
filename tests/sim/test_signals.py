"""Traffic signals: the ego obeys its light in every planner (a red or yellow light is a stop
line, as a wall in the obstacles and a stop-ability bound on every plan state). Rules (pure),
the route's stop lines, and real SUMO on a netconvert network with a committed-in-test signal
programme and on SUMO's own ``cross`` demo from the installed wheel."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

from occsim.game.ego import EgoLimits
from occsim.game.signals import STOP_ROOM_M, WALL_LENGTH_M, SignalObeyer
from occsim.road.signals import RouteSignal, route_signals

PLANNERS = ("hybrid", "baseline", "naive")
LIMITS = EgoLimits()


def _obeyer(s_line=100.0):
    return SignalObeyer((RouteSignal("J", 0, "a_0", s_line),), LIMITS)


def test_yellow_stops_the_ego_only_where_a_comfortable_stop_is_left():
    v = 14.0
    room = v * v / (2 * 4.0) + WALL_LENGTH_M + STOP_ROOM_M   # half the strongest braking
    far, near = _obeyer(), _obeyer()
    assert far.stop_lines({"J": "y"}, 100.0 - room - 0.1, v)          # it can stop comfortably
    assert not near.stop_lines({"J": "y"}, 100.0 - room + 0.5, v)     # it goes on: committed
    # committed, it stays so when the light turns red behind the yellow
    assert not near.stop_lines({"J": "r"}, 100.0 - room + 1.9, v)


def test_red_stops_the_ego_wherever_its_strongest_braking_still_can():
    v = 14.0
    room = v * v / (2 * 8.0) + WALL_LENGTH_M + STOP_ROOM_M
    assert _obeyer().stop_lines({"J": "r"}, 100.0 - room - 0.01, v)
    assert not _obeyer().stop_lines({"J": "r"}, 100.0 - room + 0.01, v)
    for state in "us":
        assert _obeyer().stop_lines({"J": state}, 50.0, v)
    for state in "gGoO":
        assert not _obeyer().stop_lines({"J": state}, 50.0, v)
    assert not _obeyer().stop_lines({}, 50.0, v)  # a light that is not reported


def test_a_wall_standing_for_a_yellow_is_kept_by_the_strongest_braking():
    v = 14.0
    ob = _obeyer()
    s = 100.0 - (v * v / 8.0 + WALL_LENGTH_M + STOP_ROOM_M) - 0.01
    assert ob.stop_lines({"J": "y"}, s, v)
    # a tick later, not yet braking (a plan may brake harder later): no longer a comfortable
    # stop, still a possible one: the wall stays
    s2, v2 = s + v * 0.1, v
    assert v2 * v2 / 8.0 > 100.0 - s2 - WALL_LENGTH_M - STOP_ROOM_M
    assert ob.stop_lines({"J": "y"}, s2, v2)
    assert not _obeyer().stop_lines({"J": "y"}, s2, v2)  # where a fresh yellow would commit it
    # green releases it
    assert not ob.stop_lines({"J": "G"}, s2 + 1.0, v2)


def test_red_entries_count_crossings_of_the_line_on_red_only():
    ob = _obeyer()
    ob.stop_lines({"J": "G"}, 95.0, 10.0)
    ob.stop_lines({"J": "r"}, 101.0, 10.0)   # crossed while red
    ob.stop_lines({"J": "r"}, 102.0, 10.0)   # already past
    assert ob.red_entries == 1
    ob2 = _obeyer()
    ob2.stop_lines({"J": "y"}, 95.0, 14.0)
    ob2.stop_lines({"J": "y"}, 101.0, 14.0)  # on yellow: not a red entry
    assert ob2.red_entries == 0


# -- a signalised crossroads built by netconvert, with its programme written by the test --------

def _crossroads(tmp: Path) -> Path:
    from occsim.scenarios.sumo_home import sumo_binary

    (tmp / "x.nod.xml").write_text(
        '<nodes><node id="W" x="-200" y="0"/><node id="E" x="200" y="0"/><node id="S" x="0" y="-200"/>'
        '<node id="N" x="0" y="200"/><node id="C" x="0" y="0" type="traffic_light"/></nodes>')
    edges = "".join(f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="13.9"/>'
                    for a, b in [("W", "C"), ("C", "E"), ("E", "C"), ("C", "W"), ("S", "C"), ("C", "N"),
                                 ("N", "C"), ("C", "S")])
    (tmp / "x.edg.xml").write_text(f"<edges>{edges}</edges>")
    subprocess.run([sumo_binary("netconvert"), "-n", "x.nod.xml", "-e", "x.edg.xml", "-o", "x.net.xml",
                    "--no-turnarounds", "true"], cwd=tmp, check=True, capture_output=True)
    return tmp / "x.net.xml"


def _scenario(tmp: Path, phases: list[tuple[float, str]], start_s: float, speed: float, duration: float):
    """A scenario on the crossroads going W -> E, whose light runs ``phases`` of (duration,
    state of the ego's link; every other link shows red)."""
    from occsim.road.route import build_route
    from occsim.road.sumo_net import load_network
    from occsim.scenarios.loader import load_scenario

    net_file = _crossroads(tmp)
    net = load_network(net_file)
    route = build_route(net, ["WC", "CE"])
    (sig,) = route_signals(net, route)
    n_links = 1 + max(i for _, i in net.signal_links.values())
    body = ""
    for dur, ch in phases:
        state = ["r"] * n_links
        state[sig.link_index] = ch
        body += f'<phase duration="{dur}" state="{"".join(state)}"/>'
    (tmp / "prog.add.xml").write_text(f'<additional><tlLogic id="{sig.tls_id}" type="static" programID="test" '
                                      f'offset="0">{body}</tlLogic></additional>')
    (tmp / "sc.toml").write_text(
        f'network = "{net_file}"\nadditional = ["prog.add.xml"]\nduration_s = {duration}\n'
        f'[ego]\nroute = ["WC", "CE"]\nstart_s = {start_s}\nstart_speed_mps = {speed}\ngoal_s = 330.0\n')
    return load_scenario(str(tmp / "sc.toml")), sig


def _crossing(trace, s_line: float):
    """(time, signal state) at the tick where the ego's front first passes the line (None
    if it never does), from the trace alone."""
    front = trace["s"].to_numpy() + LIMITS.length / 2
    past = np.flatnonzero(front > s_line)
    if not len(past):
        return None
    k = past[0]
    return float(trace["t"].iloc[k]), trace["signal"].iloc[k - 1]


@pytest.mark.parametrize("planner", PLANNERS)
def test_every_planner_waits_out_the_red_and_goes_on_green(tmp_path, planner):
    from occsim.episode.loop import run_episode

    sc, sig = _scenario(tmp_path, [(8.0, "r"), (60.0, "G")], start_s=130.0, speed=10.0, duration=30.0)
    res = run_episode(sc, planner)
    tr, s = res.trace, res.summary
    assert (tr["signal"].iloc[:70] == "r").all() and (tr["signal"].iloc[90:] != "r").all()
    crossing = _crossing(tr, sig.s_line)
    assert crossing is not None and crossing[0] >= 8.0 and crossing[1] == "G"
    # it would have reached the line at 10 m/s in 5 s: it slowed down for the red
    assert tr.loc[tr["t"] <= 8.0, "v_lon"].min() < 5.0
    assert s["signal_red_entries"] == 0 and s["goal_reached"] and not s["collided"]


def test_a_yellow_too_close_to_stop_comfortably_is_driven_through(tmp_path):
    from occsim.episode.loop import run_episode

    # yellow at 1 s: the ego is then ~33 m before the line at 13 m/s, where stopping would
    # need more than 2.5 m/s^2 over the room left but less than 4: it stops
    sc, sig = _scenario(tmp_path, [(1.0, "G"), (3.0, "y"), (60.0, "r")], start_s=150.0, speed=13.0,
                        duration=12.0)
    res = run_episode(sc, "hybrid")
    assert _crossing(res.trace, sig.s_line) is None and res.summary["signal_red_entries"] == 0
    # starting 20 m nearer, the yellow finds it where only hard braking would stop it: it goes on
    sc, sig = _scenario(tmp_path, [(1.0, "G"), (3.0, "y"), (60.0, "r")], start_s=170.0, speed=13.0,
                        duration=12.0)
    res = run_episode(sc, "hybrid")
    crossing = _crossing(res.trace, sig.s_line)
    assert crossing is not None and crossing[1] == "y" and res.summary["signal_red_entries"] == 0


# -- SUMO's own signalised demo, from the installed wheel ----------------------------------------

def _cross_demo() -> Path:
    import sumo

    f = Path(sumo.SUMO_HOME) / "tools" / "game" / "cross.sumocfg"
    if not f.exists():
        pytest.skip("this eclipse-sumo wheel ships no tools/game/cross demo")
    return f


def test_the_cross_demo_s_route_stops_at_link_7():
    from occsim.road.route import build_route
    from occsim.road.sumo_net import load_network

    net = load_network(_cross_demo().parent / "cross" / "cross.net.xml")
    assert len(net.signal_links) == 12
    route = build_route(net, ["1si", "2o", "2fo"])
    (sig,) = route_signals(net, route)
    assert (sig.tls_id, sig.link_index, sig.lane_id) == ("0", 7, "1si_1")
    assert sig.s_line == pytest.approx(net.lane("1si_1").length)


@pytest.mark.parametrize("planner", PLANNERS)
def test_on_the_cross_demo_no_planner_enters_on_red(tmp_path, planner):
    """The demo's programme keeps the ego's link (7) red for good after its first phases; its
    own flows run (it used to be crossed at 13 m/s by every planner)."""
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    f = tmp_path / "cross_user.toml"
    f.write_text(f'network = "{_cross_demo()}"\nduration_s = 30\n[ego]\nroute = ["1si", "2o", "2fo"]\n'
                 'start_s = 40.0\nstart_speed_mps = 12.0\ngoal_s = 280.0\n')
    sc = load_scenario(str(f))
    res = run_episode(sc, planner)
    tr = res.trace
    s_line = float(tr["s"].max())  # bound checked below against the network's line
    from occsim.road.sumo_net import load_network
    line = load_network(sc.net_file).lane("1si_1").length
    assert (tr["signal"] == "r").all()
    assert s_line + LIMITS.length / 2 <= line - WALL_LENGTH_M  # never past the wall, let alone the line
    assert tr["v_lon"].iloc[-1] < 0.1 and line - (s_line + LIMITS.length / 2) < 6.0  # waiting at the line
    assert res.summary["signal_red_entries"] == 0 and not res.summary["collided"]
    assert res.trace["n_observed"].max() > 0  # the demo's own traffic is there



def test_hidden_vehicles_are_assumed_to_run_red_lights():
    from occsim.odd import ODD

    # the other model is refused (a one-line input error: tests/scenarios/test_loader.py)
    assert ODD().hidden_obey_signals is False


def test_a_plan_state_passes_the_stop_line_bound_exactly_when_full_braking_stops_it_in_time():
    """The bound every plan state must meet at a red light, at its closed-form boundary: the
    front plus the full-braking distance v^2 / (2 |a_lon_min|) reaches stop_s. A bound that
    credits even 5 % more braking accepts the states just outside."""
    from occsim.game.ego import EgoState
    from occsim.planning.clearance import stops_before

    stop_s = 200.0
    for v in (2.0, 8.0, 14.0, 20.0):
        s_edge = stop_s - LIMITS.length / 2 - v * v / (-2.0 * LIMITS.a_lon_min)
        assert stops_before(EgoState(s=s_edge - 0.01, l=0.0, v_lon=v), stop_s, LIMITS)
        # 5 % more braking would stop it short: still refused
        outside = s_edge + 0.05 * v * v / (-2.0 * LIMITS.a_lon_min) * 0.9
        assert not stops_before(EgoState(s=outside, l=0.0, v_lon=v), stop_s, LIMITS)
    assert stops_before(EgoState(s=1e6, l=0.0, v_lon=30.0), float("inf"), LIMITS)
