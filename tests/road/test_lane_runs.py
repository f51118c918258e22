"""Runs of lanes: SUMO lanes joined end to end with no branch and no merge, one lane for the
follower duty (docs/DESIGN.md §1.2), on SUMO's ramp demo and on a road split at plain nodes."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

from occsim.road.sumo_net import load_network
from occsim.scenarios.sumo_home import sumo_binary
from occsim.sim.pursuers import RUN_LOOKAHEAD_M, follower_view, run_follower_view
from occsim.sim.snapshot import EgoPose


def _ramp():
    import sumo

    path = Path(sumo.SUMO_HOME) / "tools" / "game" / "ramp" / "ramp.net.xml"
    if not path.exists():
        pytest.skip("this eclipse-sumo wheel ships no tools/game/ramp demo")
    return load_network(path)


@pytest.fixture(scope="module")
def split_road(tmp_path_factory):
    """A road A-B-C-D split into three edges at plain nodes, bending at each (so that no lane's
    straight extension reaches the next edge), and a side road joining at C (a merge into C2D):
    A2B -> B2C is a run, B2C -> C2D is not."""
    d = tmp_path_factory.mktemp("split")
    (d / "n.nod.xml").write_text('<nodes><node id="A" x="0" y="0"/><node id="B" x="200" y="0"/>'
                                 '<node id="C" x="280" y="60"/><node id="D" x="280" y="260"/>'
                                 '<node id="S" x="480" y="60"/></nodes>')
    (d / "n.edg.xml").write_text('<edges><edge id="A2B" from="A" to="B" speed="20"/>'
                                 '<edge id="B2C" from="B" to="C" speed="20"/>'
                                 '<edge id="C2D" from="C" to="D" speed="20"/>'
                                 '<edge id="S2C" from="S" to="C" speed="20"/></edges>')
    subprocess.run([sumo_binary("netconvert"), "-n", "n.nod.xml", "-e", "n.edg.xml", "-o", "n.net.xml",
                    "--no-turnarounds"], cwd=d, check=True, capture_output=True)
    return load_network(d / "n.net.xml")


def test_a_road_split_at_a_plain_node_is_one_run_up_to_a_merge(split_road):
    net = split_road
    # the node's internal lane is part of the run
    link = net.lane("A2B_0").successors
    assert len(link) == 1 and net.run_successor("A2B_0") == link[0]
    assert net.run_successor(link[0]) == "B2C_0"
    assert net.run_predecessor("B2C_0") == link[0]
    head, back = net.run_head("B2C_0")
    assert head == "A2B_0" and back == pytest.approx(net.lane("A2B_0").length + net.lane(link[0]).length)
    # C2D has two predecessors (the side road merges): a new run starts there
    assert len(net.lane("C2D_0").predecessors) == 2
    lane = net.lane("B2C_0").successors[0]
    while net.run_successor(lane) is not None:      # through the junction's internal lanes
        lane = net.run_successor(lane)
    assert net.lane(lane).is_internal and net.lane(lane).successors == ("C2D_0",)
    assert net.run_head("C2D_0") == ("C2D_0", 0.0)


def test_the_ramp_demo_s_first_runs():
    net = _ramp()
    assert net.run_head("gneE17_0")[0] == "gneE15_0"
    assert net.run_head(":gneJ14_0_0")[0] == "gneE15_0"
    assert net.run_head("gneE18_0") == ("gneE18_0", 0.0)        # two ramps merge into it
    assert net.run_successor("gneE18_0") is None                 # and it branches at gneJ6
    assert net.run_head("gneE7_0")[0] == ":gneJ6_1_0"


def _ego_at(lane, s, speed=5.0):
    x, y = lane.centre.position(np.array([s]))[0]
    return EgoPose(x=float(x), y=float(y), z=0.0, yaw=float(lane.centre.heading(s)), speed=speed, lane=lane.id)


def test_a_pursuer_sees_the_ego_ahead_along_its_run_with_the_gap_through_the_joints(split_road):
    net = split_road
    a2b, internal, b2c = net.lane("A2B_0"), net.lane(net.lane("A2B_0").successors[0]), net.lane("B2C_0")
    ego = _ego_at(b2c, 30.0)
    # on its own lane the pursuer does not see it; along the run it does
    assert follower_view(a2b, 150.0, ego, 4.5, 1.8) is None
    view = run_follower_view(net, "A2B_0", 150.0, ego, 4.5, 1.8)
    assert view is not None
    expected = (a2b.length - 150.0) + internal.length + 30.0 - 4.5 / 2
    assert view.gap == pytest.approx(expected, abs=0.1)
    assert view.ego_speed == pytest.approx(5.0, abs=0.01)


def test_on_the_ramp_a_pursuer_sees_the_ego_across_the_zero_length_joint():
    """gneE15 -> :gneJ16_0 (a zero-length internal lane) -> gneE17 -> :gneJ14_0 is one run: a
    pursuer on gneE15 sees the ego on :gneJ14_0, with the gap along the run."""
    net = _ramp()
    ego = _ego_at(net.lane(":gneJ14_0_0"), 6.0)
    view = run_follower_view(net, "gneE15_0", 200.0, ego, 4.5, 1.8)
    assert view is not None and 0.0 < view.gap < RUN_LOOKAHEAD_M
    assert view.gap == pytest.approx(net.lane("gneE15_0").length - 200.0 + net.lane(":gneJ16_0_0").length
                                     + net.lane("gneE17_0").length + 6.0 - 4.5 / 2, abs=0.3)


def test_the_view_ends_where_the_run_does(split_road):
    """Past a merge the ego is on a new run: a vehicle still before the merge is not bound by
    the rule (its lane's straight extension does not count as the lane either)."""
    net = split_road
    assert run_follower_view(net, "B2C_0", 50.0, _ego_at(net.lane("C2D_0"), 20.0), 4.5, 1.8) is None
    ramp = _ramp()
    ego = _ego_at(ramp.lane("gneE18_0"), 20.0)
    assert run_follower_view(ramp, ":gneJ14_0_0", 4.0, ego, 4.5, 1.8) is None
    # one on the same run as the ego is
    assert run_follower_view(net, "A2B_0", 150.0, _ego_at(net.lane("B2C_0"), 30.0), 4.5, 1.8) is not None


def test_omega_starts_where_an_unbound_entrant_can_stop_behind_the_ego_and_runs_on_through_a_run():
    """Closed form on the ramp demo: gneE18 starts a run (two ramps merge into it), so a
    stopped ego is in Ω only once its rear is as far in as a car entering at the top speed can
    stop: one follower delay at full acceleration, then full braking. Along a run the
    requirement is counted from the run's head, so a stop just past the gneE15 -> gneE17 joint
    is in Ω at once."""
    from occsim.game.context import GameContext
    from occsim.game.ego import EgoState
    from occsim.game.safe_set import inv_safe_state
    from occsim.road.route import build_route

    net = _ramp()
    route = build_route(net, ["gneE15", "gneE17", "gneE18", "gneE13", "gneE14", "gneE7"])
    ctx = GameContext.build(net, route)
    odd, delay, half = ctx.odd, ctx.danger.follower_delay, ctx.limits.length / 2
    start = route.path_s("gneE18_0", 0.0)
    lane = net.lane("gneE18_0")
    v = max([lane.speed_limit] + [net.lane(p).speed_limit for p in lane.predecessors]) + odd.v_tol
    v1 = v + odd.a_max * delay
    stop = start + v * delay + 0.5 * odd.a_max * delay ** 2 + v1 * v1 / (2 * odd.d_max)
    s = np.arange(start, start + 40.0, 0.05)
    inside = [inv_safe_state(EgoState(float(x), 0.0, 0.0), None, ctx) for x in s]
    assert any(inside)
    first_rear = float(s[inside.index(True)]) - half
    assert first_rear >= stop                     # sound: the entrant stops behind the ego
    assert first_rear <= stop + 2.5               # and tight: table cells and a 0.5 m margin
    # just past the run's joint: no entry requirement there (gneE15 is 231 m behind)
    joint = route.path_s("gneE17_0", 0.0)
    assert inv_safe_state(EgoState(joint + half + 1.0, 0.0, 0.0), None, ctx)
