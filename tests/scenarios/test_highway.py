"""The built-in multi-lane highway (issue 20): its network, the routes and the game's tables on
it, and its scenario families with real SUMO."""

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from occsim.episode.loop import run_episode
from occsim.errors import OccsimInputError
from occsim.game.conflicts import foe_lanes, own_lane_slots
from occsim.game.context import GameContext
from occsim.planning.base import PlannerKind
from occsim.road.lane_graph import lanes_of_interest
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.catalogue import builtin_network, networks_dir
from occsim.scenarios.loader import load_scenario
from occsim.scenarios.netbuild import build_network, run_netconvert, sources_dir, strip_generated_header

MERGE_ROUTE = ("R2M", "M2A", "A2D", "D2E")


@lru_cache(maxsize=1)
def _net():
    return load_network(builtin_network("highway")[0])


@lru_cache(maxsize=None)
def episode(scenario: str, planner: str, seed: int = 0):
    return run_episode(load_scenario(scenario), PlannerKind(planner), seed=seed)


def test_the_highway_is_rebuilt_from_its_committed_sources(tmp_path):
    fresh = build_network("highway", out_dir=tmp_path)
    packaged = networks_dir() / "highway" / "highway.net.xml"
    assert strip_generated_header(fresh.read_text()) == strip_generated_header(packaged.read_text())
    assert (sources_dir() / "highway" / "highway.con.xml").exists()


def test_three_motorway_lanes_an_on_ramp_with_an_acceleration_lane_and_an_off_ramp():
    net = _net()
    for edge in ("W2M", "A2D", "D2E"):
        lanes = [net.lane(l) for l in net.edge_lanes[edge]]
        assert len(lanes) == 3 and all(l.allows_cars and l.speed_limit == 30.0 for l in lanes)
        assert [l.opposite for l in lanes] == [None] * 3          # one carriageway
    assert len(net.edge_lanes["M2A"]) == 4                          # the acceleration lane is lane 0
    assert net.lane("R2M_0").speed_limit == 20.0 and net.lane("D2X_0").speed_limit == 20.0
    # on-ramp -> acceleration lane -> the taper into the right lane; the right lane -> off-ramp
    assert net.connecting_lane("R2M_0", "M2A") == [":M_3_0", "M2A_0"]
    assert net.connecting_lane("M2A_0", "A2D") == [":A_0_0", "A2D_0"]
    assert net.connecting_lane("M2A_1", "A2D") == [":A_0_1", "A2D_0"]
    assert net.connecting_lane("A2D_0", "D2X")[-1] == "D2X_0"
    assert net.connecting_lane("A2D_1", "D2X") == []
    taper = net.lane(":A_0_0")
    assert taper.length == pytest.approx(100.06, abs=0.05)
    assert taper.centre.position(0.0)[1] == pytest.approx(-12.25) and taper.centre.position(taper.length)[1] == pytest.approx(-8.75)


def test_the_merge_route_is_one_continuous_chain_through_the_taper():
    net = _net()
    route = build_route(net, MERGE_ROUTE)
    assert route.lane_ids == ("R2M_0", ":M_3_0", "M2A_0", ":A_0_0", "A2D_0", ":D_1_0", "D2E_0")
    ends = [net.lane(a).centre.position(net.lane(a).length) for a in route.lane_ids[:-1]]
    starts = [net.lane(b).centre.position(0.0) for b in route.lane_ids[1:]]
    assert max(np.hypot(*(e - s)) for e, s in zip(ends, starts)) < 1e-6
    # a truck's route from the motorway's right lane stays in it (it used to be re-rooted onto the
    # acceleration lane, the lowest lane that leads on, which left a 3.5 m jump in the path)
    assert build_route(net, ("W2M", "M2A", "A2D")).lane_ids == ("W2M_0", ":M_0_0", "M2A_1", ":A_0_1", "A2D_0")


def test_every_lane_the_ego_may_move_into_is_a_lane_of_interest():
    """The left lane is 7 m from the right lane's centre, beyond the corridor (1.6 lane widths)
    that used to decide alone; the game's lateral targets reach it, so its hidden cars count."""
    net = _net()
    passing = set(lanes_of_interest(net, build_route(net, ("A2D", "D2E"))).lane_ids)
    assert {"A2D_0", "A2D_1", "A2D_2", "D2E_2", ":D_1_2"} <= passing
    assert {"M2A_3", ":A_0_3"} <= passing                 # the left lane's 200 m upstream
    merge = set(lanes_of_interest(net, build_route(net, MERGE_ROUTE)).lane_ids)
    assert {"M2A_3", "A2D_2", "D2E_2", "W2M_2"} <= merge
    # on an undivided road nothing changes: the corridor already held the oncoming lane
    overtake = load_network(builtin_network("overtake")[0])
    assert sorted(lanes_of_interest(overtake, build_route(overtake, ("E0",))).lane_ids) == ["-E0_0", "E0_0"]


def test_an_ego_route_that_must_change_lanes_on_an_edge_is_refused(tmp_path):
    """The same network with the acceleration lane ending dead (no connection into the right
    lane): the ego would have to change lanes on M2A, which one chain of lanes cannot say."""
    src = sources_dir() / "highway"
    con = tmp_path / "dead_end.con.xml"
    con.write_text((src / "highway.con.xml").read_text().replace(
        '<connection from="M2A" to="A2D" fromLane="0" toLane="0"/>', ""))
    net = load_network(run_netconvert(src / "highway.nod.xml", src / "highway.edg.xml", tmp_path / "h.net.xml", con))
    assert net.connecting_lane("M2A_0", "A2D") == []
    with pytest.raises(ValueError, match="only by changing lanes on it .*'M2A_0'.*'M2A_1'"):
        build_route(net, MERGE_ROUTE)
    # a SUMO-driven vehicle's route only needs to be connected
    assert build_route(net, MERGE_ROUTE, lane_changes=True).lane_ids[:3] == ("R2M_0", ":M_3_0", "M2A_1")
    # in a scenario file: a one-line input error naming the key; a truck on the same route is fine
    toml = tmp_path / "merge.toml"
    body = (f'network = "{tmp_path / "h.net.xml"}"\nduration_s = 5\n'
            '[[vehicle]]\nroute = ["R2M", "M2A", "A2D"]\npos_m = 50.0\nspeed_mps = 10.0\n'
            '[ego]\nroute = [{route}]\nstart_s = 20.0\nstart_speed_mps = 10.0\ngoal_s = 100.0\n')
    toml.write_text(body.format(route='"R2M", "M2A", "A2D"'))
    with pytest.raises(OccsimInputError, match=r"^ego\.route: route edge 'A2D' is reachable from edge 'M2A' only by changing lanes"):
        load_scenario(toml)
    toml.write_text(body.format(route='"R2M", "M2A"'))
    assert load_scenario(toml).vehicles[0].route == ("R2M", "M2A", "A2D")


def test_the_right_lane_is_a_foe_where_the_acceleration_lane_merges_into_it():
    net = _net()
    merge = GameContext.build(net, build_route(net, MERGE_ROUTE), None)
    foes = set(foe_lanes(net, own_lane_slots(net, merge.cross)))
    assert ":A_0_1" in foes                       # it leads into A2D_0, a route lane
    assert not foes & {":A_0_2", ":A_0_3", "M2A_1", "A2D_1", "A2D_0", ":A_0_0"}
    # where no lane merges into the route (passing on A2D, D2E) no own lane is a foe
    passing = GameContext.build(net, build_route(net, ("A2D", "D2E")), None)
    own = own_lane_slots(net, passing.cross)
    assert len(own) == 9 and not set(foe_lanes(net, own)) & set(own)
    # so Ω has no stop on the route lane in the taper (s = 504.8-604.8) where the ego's footprint
    # overlaps the right lane
    g, st = merge.grid, merge.safe
    j0 = int(np.floor(-g.l0 / g.dl))
    rows = [int((s - g.s0) / g.ds) for s in np.arange(530.0, 604.0, 2.0)]
    assert not st.valid[rows, j0].any()
    assert st.valid[int((480.0 - g.s0) / g.ds), j0] == 1


@pytest.mark.parametrize("scenario", ["highway_merge", "highway_pass"])
@pytest.mark.parametrize("planner", ["hybrid", "baseline"])
def test_safe_planners_never_collide_on_the_highway(scenario, planner):
    s = episode(scenario, planner).summary
    assert not s["collided"] and s["sumo_collisions"] == 0, s["collision_with"]
    assert s["pursuer_admissible"] and s["obs_decel_violations"] == 0


BASELINE_NO_MERGE = pytest.mark.xfail(strict=True, reason=(
    "measured: the baseline stops at the taper's start (route s = 506 m) and stands there for the last 19 s "
    "of the episode; Ω holds no stop in the taper (the right lane merges into the ego's) nor in the first 61 m "
    "past it (entry distance at 30 m/s)"))


@pytest.mark.parametrize("planner", ["hybrid", "naive", pytest.param("baseline", marks=BASELINE_NO_MERGE)])
def test_the_ego_merges_from_the_ramp_onto_the_motorway(planner):
    tr = episode("highway_merge", planner).trace
    y = tr["y"].to_numpy()
    assert y[0] < -25.0                                   # on the ramp
    # it reaches the motorway's lanes (the right lane's centre is at y = -8.75)
    assert y.max() >= -8.75 - 0.05
    on_motorway = tr["x"].to_numpy() > 900.0
    assert on_motorway.any() and np.all(y[on_motorway] >= -8.75 - 0.05)


@pytest.mark.parametrize("planner", ["hybrid", "naive"])
def test_the_ego_changes_lanes_past_the_trucks_and_back(planner):
    tr = episode("highway_pass", planner).trace
    l = tr["l"].to_numpy()
    assert l.max() >= 3.0                                 # out of the right lane
    assert abs(l[-1]) < 0.1                               # and back in it
    assert tr["x"].to_numpy()[-1] > 1150.0                # past the trucks (their fronts start at 984 and 1016 m, at 24 m/s)


# -- with dense traffic (the smoke subset: the seeds measured) ---------------------------------

@pytest.mark.parametrize("scenario, planner, seed", [("highway_merge_traffic", "hybrid", 0),
                                                     ("highway_merge_traffic", "baseline", 0),
                                                     ("highway_pass_traffic", "hybrid", 0),
                                                     ("highway_pass_traffic", "hybrid", 1),
                                                     ("highway_pass_traffic", "baseline", 1)])
def test_safe_planners_never_collide_in_dense_traffic(scenario, planner, seed):
    s = episode(scenario, planner, seed).summary
    assert s["initial_vehicles"] >= 40                   # 15 per km and lane, from the first tick
    assert not s["collided"] and s["sumo_collisions"] == 0, s["collision_with"]
    assert s["pursuer_admissible"] and s["obs_decel_violations"] == 0


@pytest.mark.xfail(strict=True, reason="since the initial traffic keeps SUMO's minGap (3 m standstill gap, so that "
                   "SUMO inserts a dense queue), seed 1's traffic differs: in seeds 0-5 the naive planner passes the "
                   "stopped car within 0.32-0.86 m and never touches it (measured); it is caught on urban_cross")
def test_the_naive_planner_is_caught_passing_in_dense_traffic():
    s = episode("highway_pass_traffic", "naive", 1).summary
    assert s["collided"] and s["collision_with"] == "pursuer0"
    assert s["pursuer_admissible"] and s["obs_decel_violations"] == 0


def test_dense_traffic_changes_the_hybrid_s_runs():
    # (the passing ego keeps its speed past the off-ramp node since the follower rule holds
    # across the lanes' joints there, so both seeds end near 800 m: 5 m apart, measured)
    for scenario, apart in (("highway_merge_traffic", 10.0), ("highway_pass_traffic", 2.0)):
        a, b = (episode(scenario, "hybrid", seed).summary for seed in (0, 1))
        assert abs(a["progress_m"] - b["progress_m"]) > apart, scenario
    # with traffic the merging ego waits at the ramp's end in seed 1 (150 m against 852 m
    # without); in seed 0 it merges as without, later (measured: the goal in 32.3 s against
    # 32.2 s); the passing one meets traffic that changes its run
    without = episode("highway_merge", "hybrid").summary
    assert episode("highway_merge_traffic", "hybrid", 1).summary["progress_m"] < without["progress_m"] - 100.0
    assert episode("highway_merge_traffic", "hybrid", 0).summary["time_to_goal_s"] != without["time_to_goal_s"]
    # (measured: 799.1 m with 17 ClosedLoop ticks against 797.0 m with 27 without traffic)
    passing = episode("highway_pass_traffic", "hybrid", 0).summary
    alone = episode("highway_pass", "hybrid").summary
    assert abs(passing["progress_m"] - alone["progress_m"]) > 1.0
    assert passing["closed_loop_ticks"] != alone["closed_loop_ticks"]
