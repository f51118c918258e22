"""Degenerate geometry SUMO accepts: zero-length internal lanes (all shape points equal), as in
the ``ramp`` demo shipped in the eclipse-sumo wheel."""

import math
from pathlib import Path

import numpy as np
import pytest


def _ramp_dir() -> Path:
    import sumo

    d = Path(sumo.SUMO_HOME) / "tools" / "game"
    if not (d / "ramp.sumocfg").exists():
        pytest.skip("this eclipse-sumo wheel ships no tools/game/ramp demo")
    return d


def test_a_zero_length_internal_lane_becomes_a_short_piece_continuing_its_predecessor():
    import sumolib

    from occsim.road.sumo_net import DEGENERATE_PIECE_M, load_network

    path = _ramp_dir() / "ramp" / "ramp.net.xml"
    raw = sumolib.net.readNet(str(path), withInternal=True)
    degenerate = {ln.getID(): ln.getLength() for e in raw.getEdges(withInternal=True) for ln in e.getLanes()
                  if len({tuple(p) for p in ln.getShape()}) == 1}
    net = load_network(path)
    assert len(degenerate) >= 3
    for lid, length in degenerate.items():
        ln = net.lane(lid)
        # 1 cm, not its declared length: the lanes before and after meet at its point on the road
        assert ln.length == pytest.approx(DEGENERATE_PIECE_M, abs=1e-9) and length > ln.length
        pred = net.lane(ln.predecessors[0]).centre
        # it starts where its predecessor ends, heading the same way
        assert np.hypot(*(ln.centre.position(0.0) - pred.position(pred.length))) < 0.5
        d = float(ln.centre.heading(0.0) - pred.heading(pred.length))
        assert abs(math.atan2(math.sin(d), math.cos(d))) < 1e-6


def test_the_ramp_demo_runs_end_to_end_from_its_sumocfg(tmp_path):
    """A user scenario against SUMO's own ramp.sumocfg (its 2,500 veh/h demand included) runs;
    the ego drives through a zero-length internal lane onto the off-ramp."""
    from occsim.episode.loop import run_episode
    from occsim.planning.base import PlannerKind
    from occsim.scenarios.loader import load_scenario

    f = tmp_path / "ramp_user.toml"
    f.write_text(f'network = "{_ramp_dir() / "ramp.sumocfg"}"\nduration_s = 8\n[ego]\nroute = ["gneE2", "offramp"]\n'
                 'start_s = 300.0\nstart_speed_mps = 15.0\ngoal_s = 420.0\n')
    sc = load_scenario(str(f))
    assert [p.name for p in sc.route_files] == ["ramp.rou.xml"]
    res = run_episode(sc, PlannerKind("naive"))
    assert res.summary["goal_reached"] and not res.summary["collided"]
    assert res.trace["n_observed"].max() > 0  # its traffic is there and seen


def test_a_sidewalk_as_lane_0_is_neither_the_ego_s_lane_nor_a_hidden_car_s(tmp_path):
    """An edge whose lane 0 is a sidewalk (as OSM imports have): the route, the ego's insertion
    and the lanes of interest use only lanes that allow cars; the episode runs (it used to end
    in SUMO's "Invalid departLane definition for vehicle 'ego'")."""
    import subprocess

    from occsim.episode.loop import run_episode
    from occsim.planning.base import PlannerKind
    from occsim.road.lane_graph import lanes_of_interest
    from occsim.road.route import build_route
    from occsim.road.sumo_net import load_network
    from occsim.scenarios.loader import load_scenario
    from occsim.scenarios.sumo_home import sumo_binary

    (tmp_path / "n.nod.xml").write_text('<nodes><node id="A" x="0" y="0"/><node id="B" x="300" y="0"/></nodes>')
    (tmp_path / "n.edg.xml").write_text('<edges><edge id="AB" from="A" to="B" numLanes="2" speed="13.9">'
                                        '<lane index="0" allow="pedestrian" width="2.0"/></edge></edges>')
    subprocess.run([sumo_binary("netconvert"), "-n", "n.nod.xml", "-e", "n.edg.xml", "-o", "n.net.xml"],
                   cwd=tmp_path, check=True, capture_output=True)
    net = load_network(tmp_path / "n.net.xml")
    lanes = net.edge_lanes["AB"]
    assert len(lanes) == 2 and not net.lane(lanes[0]).allows_cars and net.lane(lanes[1]).allows_cars
    route = build_route(net, ["AB"])
    assert route.lane_ids == (lanes[1],)
    assert lanes[0] not in lanes_of_interest(net, route).lane_ids
    (tmp_path / "s.toml").write_text('network = "n.net.xml"\nduration_s = 3\n[ego]\nroute = ["AB"]\n'
                                     'start_s = 20.0\nstart_speed_mps = 10.0\ngoal_s = 250.0\n')
    res = run_episode(load_scenario(str(tmp_path / "s.toml")), PlannerKind("naive"))
    assert not res.summary["collided"] and res.summary["progress_m"] > 20.0


# The demo's on-ramp reaches the motorway through short edges that SUMO splits at plain nodes
# (gneE15 231 m, gneE17 25 m, gneE18 80 m, gneE13 17 m, gneE14 23 m), then an acceleration lane
# (gneE7_0, 111 m, no successor: the ego must change into gneE7_1 on it). gneE15 -> gneE17 is one
# run of lanes, so a follower there stays bound across the joint (RoadNetwork.run_successor), and
# the hybrid now drives on past it: 96 m in 30 s on the bare net, 103 m with the demo's traffic
# (it was 61 m, stopping 20 m before gneE15's end, while the rule restarted at every SUMO lane).
# It stops short of gneJ14 (route s = 246-254 m), where a second on-ramp (gneE4 -> gneE16, which
# the motorway's off-ramp also feeds) merges into gneE18: a merge ends the run, so whatever comes
# into gneE18 from either branch, the ego's own follower included, enters unbound, and Ω holds no
# stop from the merge area (254 m) to its entry distance (282 m). Crossing those 28 m from rest,
# every state is caught by some hidden vehicle: the follower entering gneE18, or the other ramp's
# stream; a pursuer's speed cap along a lane path is the fastest lane of the whole path (33.3 m/s
# on gneE13 further on), so such an entrant may come at up to 30 m/s. Tried in scratch copies,
# neither carrying a bound follower's record over the merge nor capping an entrant's speed by the
# lanes it has driven so far moved the stop (96 m with either). The naive planner merges.
@pytest.mark.xfail(strict=True, reason="measured: it stops before gneJ14, where a second on-ramp merges and "
                   "Ω has no stop for the next 28 m (103 m of 310 in 30 s)")
def test_on_the_ramp_demo_the_hybrid_merges_onto_the_motorway(tmp_path):
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    f = tmp_path / "ramp_merge.toml"
    f.write_text(f'network = "{_ramp_dir() / "ramp.sumocfg"}"\nduration_s = 30\n[ego]\n'
                 'route = ["gneE15", "gneE17", "gneE18", "gneE13", "gneE14", "gneE7"]\n'
                 'start_s = 150.0\nstart_speed_mps = 13.0\ngoal_s = 460.0\n')
    res = run_episode(load_scenario(str(f)), "hybrid")
    assert not res.summary["collided"]
    assert res.summary["goal_reached"]   # 65 m into the acceleration lane gneE7_0 ...
    assert res.trace["l"].max() > 2.5    # ... and out of it, into the motorway's right lane
