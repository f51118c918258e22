"""The built-in urban grid (issue 20, item 2) and its scenario families, with real SUMO.

The network is built by netconvert from the committed plain-XML sources in
``sumo_nets/urban_grid/``; its buildings are ``urban_grid.poly.add.xml``. The episodes run once
per session and the tests read the summaries a user reads in ``summary.json``.
"""

import math
import xml.etree.ElementTree as ET
from functools import lru_cache

import numpy as np
import pytest
import shapely

from occsim.episode.loop import run_episode
from occsim.game.safe_set import own_junctions
from occsim.planning.base import PlannerKind
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.catalogue import builtin_network, networks_dir
from occsim.scenarios.loader import load_scenario
from occsim.scenarios.netbuild import build_network, sources_dir, strip_generated_header

NET_DIR = networks_dir() / "urban_grid"
FAMILIES = ["urban_cross", "urban_turn"]


@lru_cache(maxsize=None)
def net():
    return load_network(NET_DIR / "urban_grid.net.xml")


def buildings() -> list[shapely.Polygon]:
    root = ET.parse(NET_DIR / "urban_grid.poly.add.xml").getroot()
    out = []
    for poly in root.iter("poly"):
        assert poly.get("type") == "building"
        pts = [tuple(float(v) for v in p.split(",")) for p in poly.get("shape").split()]
        out.append(shapely.Polygon(pts))
    return out


@lru_cache(maxsize=None)
def episode(scenario: str, planner: str, seed: int = 0):
    return run_episode(load_scenario(scenario), PlannerKind(planner), seed=seed).summary


def test_the_packaged_net_is_a_fresh_netconvert_build_of_the_committed_sources(tmp_path):
    src = sources_dir() / "urban_grid"
    assert sorted(p.name for p in src.iterdir()) == ["urban_grid.edg.xml", "urban_grid.nod.xml"]
    fresh = build_network("urban_grid", out_dir=tmp_path)
    packaged = NET_DIR / "urban_grid.net.xml"
    assert strip_generated_header(fresh.read_text()) == strip_generated_header(packaged.read_text())
    cfg_net, additional = builtin_network("urban_grid")
    assert cfg_net == packaged.resolve() and additional == ((NET_DIR / "urban_grid.poly.add.xml").resolve(),)


def test_a_grid_of_16_junctions_with_priority_and_right_before_left_and_no_signals():
    root = ET.parse(NET_DIR / "urban_grid.net.xml").getroot()
    types = {j.get("id"): j.get("type") for j in root.iter("junction") if j.get("type") != "internal"}
    assert len(types) == 16
    assert sum(t == "priority" for t in types.values()) == 10
    assert sum(t == "right_before_left" for t in types.values()) == 6
    assert not any("traffic_light" in t for t in types.values())
    assert not list(root.iter("tlLogic"))
    # the stated major road: at the priority junction B1 the row-1 approaches have the right
    # of way over column B's (netconvert's foe matrix: a row-1 link yields to nothing)
    edges = [e for e in root.iter("edge") if e.get("function") != "internal"]
    assert len(edges) == 48 and all(len(e.findall("lane")) == 1 for e in edges)   # 24 streets, two-way
    prio = {e.get("id"): int(e.get("priority")) for e in edges}
    assert prio["A1B1"] == prio["C1B1"] == 3 and prio["A0B0"] == 2 and prio["B0B1"] == prio["A2B2"] == 1
    b1 = next(j for j in root.iter("junction") if j.get("id") == "B1")
    # a link's index is the number of its first internal lane (:B1_<index>_0)
    link = {(c.get("from"), c.get("to")): int(c.get("via").split("_")[1]) for c in root.iter("connection")
            if (c.get("via") or "").startswith(":B1_")}
    response = {int(r.get("index")): r.get("response") for r in b1.findall("request")}
    straight_major = [link[k] for k in (("A1B1", "B1C1"), ("C1B1", "B1A1"))]
    straight_minor = [link[k] for k in (("B0B1", "B1B2"), ("B2B1", "B1B0"))]
    # row 1's straight links yield to nothing; column B's yield to row 1
    assert all(set(response[i]) == {"0"} for i in straight_major)
    assert all("1" in response[i] for i in straight_minor)


def test_every_block_has_buildings_set_back_from_every_kerb():
    polys = buildings()
    # every one of the 3 x 3 blocks holds at least one building
    for bx in range(3):
        for by in range(3):
            block = shapely.box(100 * bx, 100 * by, 100 * (bx + 1), 100 * (by + 1))
            assert any(block.contains(p) for p in polys), (bx, by)
    # distance from each building to the edge of every lane (normal and junction-internal)
    gaps = []
    for lane in net().lanes.values():
        line = shapely.LineString(np.asarray(lane.centre.xy))
        gaps.append(min(p.distance(line) for p in polys) - lane.width / 2)
    assert min(gaps) > 3.0            # measured 3.07 m (a right turn's internal lane at B3)
    # and the setback varies: the closest building to each street axis is 3-8 m from its kerb
    axis_gaps = []
    for k in range(4):
        for line in (shapely.LineString([(100 * k, 0), (100 * k, 300)]), shapely.LineString([(0, 100 * k), (300, 100 * k)])):
            axis_gaps += [p.distance(line) - 3.5 for p in polys if p.distance(line) < 20]
    assert 3.0 <= min(axis_gaps) < 3.6 and 7.0 < max(axis_gaps) <= 8.0


@pytest.mark.parametrize("name", FAMILIES)
def test_ego_routes_cross_three_junctions_and_turn(name):
    sc = load_scenario(name)
    route = build_route(net(), sc.ego.route)
    internal = [l for l in route.lane_ids if net().lane(l).is_internal]
    junctions = {l[1:].rsplit("_", 2)[0] for l in internal}
    assert len(junctions) >= 3
    headings = []
    for lid in route.lane_ids:
        if not net().lane(lid).is_internal:
            xy = np.asarray(net().lane(lid).centre.xy)
            headings.append(math.degrees(math.atan2(*(xy[-1] - xy[0])[::-1])))
    turns = [abs((b - a + 180) % 360 - 180) for a, b in zip(headings, headings[1:])]
    assert any(abs(t - 90) < 1 for t in turns), turns
    # the route's junction areas all count as the ego's road surface in Ω: internal lanes of
    # different vertex counts (a turn's arc, a straight) once made this a ValueError
    assert len(own_junctions(net(), internal)) == len(junctions)
    # parked vehicles stand along some kerbs, and the traffic variant has flows in several
    # directions, the ego's own lanes included
    assert len(sc.parked) >= 3
    traffic = load_scenario(f"{name}_traffic")
    assert len(traffic.flows) >= 5 and any(f.route == sc.ego.route for f in traffic.flows)


def test_naive_collides_with_the_hidden_car_at_the_right_before_left_junction():
    s = episode("urban_cross", "naive")
    assert s["collided"] and s["collision_with"] == "pursuer0" and s["pursuer_admissible"]
    assert 13.0 < s["first_collision_time_s"] < 15.0


@pytest.mark.parametrize("planner", ["hybrid", "baseline"])
def test_safe_planners_do_not_collide_on_the_hidden_car_family(planner):
    s = episode("urban_cross", planner)
    assert not s["collided"] and s["sumo_collisions"] == 0 and s["pursuers_spawned"] == 1


def test_hybrid_crosses_both_right_before_left_junctions_after_the_hidden_car():
    s = episode("urban_cross", "hybrid")
    # C2 (the hidden car's junction) is 180 m along the route from the start; the hybrid is
    # past it, and it let the pursuer go first (never closer than 10 m)
    assert s["progress_m"] > 200.0 and s["min_gap_to_pursuer_m"] > 10.0


@pytest.mark.xfail(strict=True, reason=(
    "measured: the hybrid stops at D2's creep line (centre at 288.5 m east, 4 m short of the "
    "junction area) and waits there to the end: with the sensor at the footprint centre, block C1's "
    "building 3.5 m from the kerb leaves 11 m of the lane from D1 and 35 m of the lane from D3 in "
    "view, too little to prove the left turn from rest against a 13.9 m/s car (as at the four-way "
    "example); the search spends its 100 PlanSafe checks near the root (79 rejected, 7 expansions) "
    "and 400 checks do not help; with a front-bumper sensor it reaches the goal (test below)"))
def test_hybrid_reaches_the_goal_of_the_hidden_car_family():
    assert episode("urban_cross", "hybrid")["goal_reached"]


@pytest.mark.parametrize("planner", ["hybrid", "baseline", "naive"])
def test_the_turn_family_runs_without_collision_and_the_safe_planners_wait(planner):
    s = episode("urban_turn", planner)
    assert not s["collided"] and s["pursuers_spawned"] == 1
    if planner == "naive":
        # measured: it brakes for the car as it appears and misses it by under a metre
        assert s["goal_reached"] and s["min_gap_to_pursuer_m"] < 1.0
    elif planner == "hybrid":
        # it lets the car pass, then stands at B2's creep line (centre 188 m north, 4.5 m short
        # of the junction area): 160.5 m from its start of the 310 m to the goal
        assert 150.0 < s["progress_m"] < 170.0 and s["min_gap_to_pursuer_m"] > 5.0
    else:
        assert s["progress_m"] < 65.0     # before B1, the first junction


def test_baseline_stops_before_the_first_junction():
    s = episode("urban_cross", "baseline")
    # the first junction B2 starts 65 m from the ego's start
    assert not s["goal_reached"] and s["progress_m"] < 65.0 and s["max_standstill_s"] > 25.0


def test_the_search_stop_line_on_a_foe_lane_is_the_next_junctions_line():
    """``stop_line_room``: on a foe lane the room runs to the next conflict's creep line (inf
    only where none follows), so that a plan ending its horizon on the foe lane pays the
    arrival cost like one that has crossed it; ``creep_room`` (the creep seeds') stays inf."""
    from types import SimpleNamespace

    from occsim.planning.clearance import creep_room, stop_line_room

    inf = math.inf
    # cells of 1 m from s = 0: clear up to 3 m (line 3), a foe lane, clear again to 8 m (line 8),
    # a foe lane, then clear to the grid's end (no line)
    end = np.array([3, 3, 3, inf, inf, 8, 8, 8, inf, inf, inf, inf], dtype=float)
    grid = SimpleNamespace(s0=0.0, ds=1.0, n_s=len(end))
    ctx = SimpleNamespace(game=SimpleNamespace(grid=grid, safe=SimpleNamespace(creep_end=end)))
    state = lambda s: SimpleNamespace(s=s)
    room, creep = stop_line_room(ctx), creep_room(ctx)
    assert room(state(1.0)) == 2.0 and room(state(3.5)) == 4.5 and room(state(6.0)) == 2.0
    assert room(state(9.0)) == inf and room(state(11.5)) == inf and room(state(-1.0)) == inf
    assert creep(state(3.5)) == inf and creep(state(1.0)) == 2.0
    # on the real route: in D2 on the foe lane, the line is ahead at D3's conflict, not inf
    sc = load_scenario("urban_cross")
    from occsim.episode.setup import EpisodeContext

    route = build_route(net(), sc.ego.route)
    ctx = EpisodeContext.build(sc, net(), route, []).planning
    ce = ctx.game.safe.creep_end
    g = ctx.game.grid
    foe = [i for i in range(1, len(ce)) if math.isinf(ce[i]) and not math.isinf(ce[i - 1])]
    assert len(foe) >= 4          # B2, C2 and D2's crossing and merge, at least
    for i in foe:
        s_i = g.s0 + (i + 0.5) * g.ds
        assert math.isinf(creep_room(ctx)(state(s_i)))
        nxt = next((j for j in range(i, len(ce)) if not math.isinf(ce[j])), None)
        if nxt is not None:       # the next conflict's line, from the middle of this foe cell
            assert stop_line_room(ctx)(state(s_i)) == pytest.approx(ce[nxt] - s_i)
    assert sum(not math.isinf(stop_line_room(ctx)(state(g.s0 + (i + 0.5) * g.ds))) for i in foe) >= 3


def test_hybrid_crosses_all_three_junctions_with_a_front_bumper_sensor():
    """With the sensor at the front bumper the hybrid sees past D2's corner buildings, turns
    left there and reaches the goal (measured 31.3 s)."""
    s = run_episode(load_scenario("urban_cross", ["sensor.offset_m=2.25"]), PlannerKind.HYBRID).summary
    assert s["goal_reached"] and not s["collided"] and s["time_to_goal_s"] < 40.0


TURN_AT_D2 = """
name = "turn_at_d2"
network = "urban_grid"
duration_s = 30.0
horizon_steps = 6

[ego]
route = ["C2D2", "{exit}"]
start_s = 20.0
start_speed_mps = 8.0
goal_s = 150.0

[sensor]
offset_m = 2.25
"""


@pytest.mark.parametrize("exit_edge", ["D2D3", "D2D1"])
def test_hybrid_turns_at_a_junction_followed_by_another_conflict(tmp_path, exit_edge):
    """From C2D2, left or right at D2, with D3's (or D1's) conflict ahead on the exit lane.
    Before the search's stop line ran on past a foe lane, the hybrid stopped inside D2 for good
    (measured: 74.5 m and 65.5 m of the 130 m in 30 s): its plan 'wait, then go' ended on the
    foe lane, paid no arrival cost and beat 'go now' by 8 m every replan. Now 13.3 s and 14.8 s."""
    path = tmp_path / "turn_at_d2.toml"
    path.write_text(TURN_AT_D2.replace("{exit}", exit_edge))
    s = run_episode(load_scenario(str(path)), PlannerKind.HYBRID).summary
    assert s["goal_reached"] and not s["collided"] and s["time_to_goal_s"] < 20.0
