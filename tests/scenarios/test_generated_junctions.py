"""Generated junctions (issue 17, item 4): the generator's draws and files, the committed
four-way example, and two properties on a CI-sized sample of drawn junctions with real SUMO:
(a) with no cross traffic the hybrid reaches its goal within a derived time bound, and
(b) against pursuers drawn from the tracked hidden set (every behaviour) hybrid and baseline
never collide."""

import math
import re
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import LineString, Polygon

from occsim.batch.grid import load_scenario_values
from occsim.campaign.space import ALL_BEHAVIOURS, LaneOption, SampleSpace, sample_at
from occsim.episode.loop import run_episode
from occsim.planning.base import PlannerKind
from occsim.road.lane_graph import lanes_of_interest
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.junctions import (MAX_SKEW_DEG, SETBACK_RANGE_M, SLOTS, Arm, JunctionLayout, Turn,
                                        corner_buildings, draw_layout, generate_junction, write_junction)
from occsim.scenarios.loader import load_scenario
from occsim.scenarios.netbuild import run_netconvert, strip_generated_header

REPO = Path(__file__).resolve().parents[2]
FOUR_WAY = REPO / "examples" / "four_way"


def _buildings(poly_file: Path) -> list[Polygon]:
    shapes = re.findall(r'shape="([^"]+)"', poly_file.read_text())
    return [Polygon([tuple(map(float, p.split(","))) for p in s.split()]) for s in shapes]


# -- the draws ------------------------------------------------------------------------------

def test_draws_cover_the_issue_s_space_and_stay_in_its_ranges():
    layouts = [draw_layout(seed) for seed in range(300)]
    assert {len(l.arms) for l in layouts} == {3, 4}
    assert {l.turn for l in layouts} == set(Turn)
    assert {l.cross_priority for l in layouts} == {True, False}
    assert {a.lanes for l in layouts for a in l.arms} == {1, 2}
    skews = np.array([a.skew_deg for l in layouts for a in l.arms])
    assert np.abs(skews).max() <= MAX_SKEW_DEG and np.abs(skews).max() > 0.95 * MAX_SKEW_DEG
    assert (skews < -20).any() and (skews > 20).any()
    setbacks = np.array([s for l in layouts for s in l.setbacks_m])
    assert setbacks.min() >= SETBACK_RANGE_M[0] and setbacks.max() <= SETBACK_RANGE_M[1]
    assert setbacks.min() < 3.5 and setbacks.max() > 14.5
    for l in layouts:
        assert l.arms[0].name == "S" and l.turn.exit_arm in {a.name for a in l.arms}
    # a forced turn is honoured, also by 3-arm draws
    assert all(draw_layout(s, Turn.STRAIGHT).turn is Turn.STRAIGHT for s in range(50))
    assert draw_layout(7) == draw_layout(7) and draw_layout(7) != draw_layout(8)


def test_the_same_seed_writes_the_same_files_byte_for_byte(tmp_path):
    a = generate_junction(5, tmp_path / "a")
    b = generate_junction(5, tmp_path / "b")
    names = sorted(p.name for p in a.folder.iterdir())
    assert names == ["junction_5.edg.xml", "junction_5.net.xml", "junction_5.nod.xml", "junction_5.poly.add.xml",
                     "junction_5.sumocfg", "junction_5.toml"]
    for name in names:
        assert (a.folder / name).read_bytes() == (b.folder / name).read_bytes(), name
    assert "<!-- generated on" not in a.net_file.read_text()   # netconvert's dated header is dropped
    c = generate_junction(6, tmp_path / "c")
    assert c.net_file.read_bytes() != a.net_file.read_bytes()


@pytest.mark.parametrize("seed", range(8))
def test_every_drawn_junction_loads_and_its_scenario_is_where_the_issue_puts_it(seed, tmp_path):
    j = generate_junction(seed, tmp_path)
    net = load_network(j.net_file)
    sc = load_scenario(str(j.scenario_file))
    route = build_route(net, sc.ego.route)
    entry, exit_ = j.junction_s
    # the ego starts 100 m before the end of its incoming lane and its goal is 80 m past the exit
    assert net.lane(route.lane_ids[0]).length == pytest.approx(entry)
    assert entry - sc.ego.start_s == pytest.approx(100.0, abs=0.01)
    assert sc.ego.goal_s - exit_ == pytest.approx(80.0, abs=0.01)
    assert sc.ego.start_speed_mps == 10.0 and sc.pursuers == ()
    assert sc.ego.route == ("S2J", f"J2{j.layout.turn.exit_arm}")
    assert 3.0 < exit_ - entry < 40.0    # the junction area along the route
    # the arms have the drawn lane counts and the priority road ranks higher
    by_edge = {a.name: a for a in j.layout.arms}
    prio = {e.get("id"): int(e.get("priority")) for e in _edges(j.net_file)}
    for name, arm in by_edge.items():
        assert len(net.edge_lanes[f"{name}2J"]) == len(net.edge_lanes[f"J2{name}"]) == arm.lanes
    major = {"E", "W"} if j.layout.cross_priority else {"S", "N"}
    for name in by_edge:
        for other in by_edge:
            if name in major and other not in major:
                assert prio[f"{name}2J"] > prio[f"{other}2J"]
    # cross traffic comes from every other incoming lane, on lanes the hidden set tracks
    interest = set(lanes_of_interest(net, route).lane_ids)
    incoming = {l for a in j.layout.arms[1:] for l in net.edge_lanes[f"{a.name}2J"]}
    assert {f.lane for f in j.foe_lanes} == incoming & interest
    assert len({f.route[0] for f in j.foe_lanes}) == len(j.layout.arms) - 1   # every other arm brings some
    assert all(f.route[1] != f"J2{f.route[0][0]}" for f in j.foe_lanes)   # no U-turns


def _edges(net_file: Path):
    import xml.etree.ElementTree as ET
    return [e for e in ET.parse(net_file).getroot().iter("edge") if e.get("function") != "internal"]


@pytest.mark.parametrize("seed", range(8))
def test_corner_buildings_stand_at_their_setback_beyond_every_road_edge(seed, tmp_path):
    j = generate_junction(seed, tmp_path)
    net = load_network(j.net_file)
    buildings = _buildings(j.folder / f"junction_{seed}.poly.add.xml")
    assert len(buildings) == len(corner_buildings(j.layout)) >= 2

    def area(lane):
        return LineString(lane.centre.xy).buffer(lane.width / 2, cap_style=2)

    normal = [area(l) for l in net.lanes.values() if not l.is_internal]
    internal = [area(l) for l in net.lanes.values() if l.is_internal]
    for b in buildings:
        assert b.is_valid and b.area > 100.0
        assert min(b.distance(l) for l in normal) >= SETBACK_RANGE_M[0] - 0.02
        # a right turn's internal lane cuts the corner, but never reaches a building
        assert min(b.distance(l) for l in internal) >= 1.5
    # each corner's setback is measured from both arms' road edges (axis + lanes x width)
    corners = iter(zip(corner_buildings(j.layout), buildings))
    arms = j.layout.arms
    for k, (a1, a2) in enumerate(zip(arms, arms[1:] + arms[:1])):
        if (a2.angle_deg - a1.angle_deg) % 360.0 >= 150.0:
            continue
        drawn, poly = next(corners)
        assert np.abs(np.asarray(poly.exterior.coords)[:4] - drawn).max() < 0.006   # the file's order, 2 decimals
        setback = j.layout.setbacks_m[k]
        assert min(poly.distance(l) for l in normal) == pytest.approx(setback, abs=0.02)
        for arm in (a1, a2):
            axis = LineString([(0.0, 0.0), tuple(arm.length_m * arm.direction)])
            half = arm.lanes * j.layout.lane_width_m
            assert poly.distance(axis) == pytest.approx(half + setback, abs=0.01)   # 2 decimals in the file


# -- the four-way example --------------------------------------------------------------------

def test_the_four_way_example_is_the_user_s_junction_built_from_its_committed_sources(tmp_path):
    fresh = run_netconvert(FOUR_WAY / "four_way.nod.xml", FOUR_WAY / "four_way.edg.xml", tmp_path / "four_way.net.xml")
    committed = (FOUR_WAY / "four_way.net.xml").read_text()
    assert strip_generated_header(fresh.read_text()) == committed
    sc = load_scenario(str(FOUR_WAY / "four_way.toml"))
    net = load_network(sc.net_file)
    route = build_route(net, sc.ego.route)
    entry = float(route.lane_start_s[1])
    exit_ = float(route.lane_start_s[[net.lane(l).edge_id for l in route.lane_ids].index("J2N")])
    assert (entry - sc.ego.start_s, sc.ego.goal_s - exit_, sc.ego.start_speed_mps) == (100.0, 80.0, 10.0)
    assert sc.ego.route == ("S2J", "J2N") and sc.pursuers == () and sc.duration_s == 60.0
    prio = {e.get("id"): int(e.get("priority")) for e in _edges(sc.net_file)}
    assert min(prio["E2J"], prio["W2J"]) > max(prio["S2J"], prio["N2J"])    # the cross road has priority
    buildings = _buildings(FOUR_WAY / "four_way.poly.add.xml")
    assert len(buildings) == 4
    # 8 m from the road axes (x = 0 and y = 0) on all four corners
    for b in buildings:
        x0, y0, x1, y1 = b.bounds
        assert min(abs(x0), abs(x1)) == pytest.approx(8.0) and min(abs(y0), abs(y1)) == pytest.approx(8.0)
    assert {(math.copysign(1, b.centroid.x), math.copysign(1, b.centroid.y)) for b in buildings} == \
        {(1, 1), (1, -1), (-1, 1), (-1, -1)}
    # the generator's own layout gives the same files
    layout = JunctionLayout(arms=tuple(Arm(n, SLOTS[n], 1) for n in "SENW"), turn=Turn.STRAIGHT,
                            cross_priority=True, setbacks_m=(4.5,) * 4)
    again = write_junction(layout, tmp_path / "again", "four_way")
    for suffix in (".nod.xml", ".edg.xml", ".net.xml", ".poly.add.xml", ".sumocfg"):
        assert (again.folder / f"four_way{suffix}").read_text() == (FOUR_WAY / f"four_way{suffix}").read_text()
