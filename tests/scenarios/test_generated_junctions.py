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


@pytest.mark.xfail(strict=True, reason="with the default sensor at the footprint centre the ego, at its creep "
                                       "stop line, is still behind the corner buildings' line and sees about "
                                       "40 m of the cross road: crossing from rest is not provable against a "
                                       "13.9 m/s car, so it waits at the line (README, Blind junctions)")
def test_four_way_example_hybrid_reaches_the_goal_within_30_s():
    """Issue 17's "must show": no vehicle coming, the hybrid reaches the goal 80 m past the
    junction within 30 s, without a collision, on the junction as described (default sensor)."""
    sc = load_scenario_values(str(FOUR_WAY / "four_way.toml"), (("duration_s", 30.0),))
    assert sc.sensor.offset_m == 0.0
    summary = run_episode(sc, PlannerKind.HYBRID).summary
    assert summary["goal_reached"] and not summary["collided"]
    assert summary["time_to_goal_s"] <= 30.0


def test_four_way_with_a_front_bumper_sensor_the_hybrid_crosses_within_30_s():
    """The same junction with the sensor at the front bumper: the creep line is past the
    buildings' line for the sensor, and the hybrid crosses without stopping."""
    sc = load_scenario_values(str(FOUR_WAY / "four_way.toml"), (("duration_s", 30.0), ("sensor.offset_m", 2.25)))
    summary = run_episode(sc, PlannerKind.HYBRID).summary
    assert summary["goal_reached"] and not summary["collided"]
    assert summary["time_to_goal_s"] <= 30.0 and summary["max_standstill_s"] == 0.0


def test_four_way_with_the_sensor_at_the_centre_the_hybrid_creeps_up_to_its_creep_line():
    """With the sensor at the footprint centre no crossing is provable from the creep line (the
    README's measured reason), but the hybrid must still get there: it once stood 7.5 m short
    of it, because plans that waited and then accelerated were worth more than creeping (their
    final speed, credited past the horizon) and were replanned before they ever moved."""
    from occsim.game.context import GameContext

    sc = load_scenario_values(str(FOUR_WAY / "four_way.toml"), (("duration_s", 20.0),))
    res = run_episode(sc, PlannerKind.HYBRID)
    net = load_network(sc.net_file)
    ctx = GameContext.build(net, build_route(net, sc.ego.route))
    i, _, _ = ctx.grid.cell(sc.ego.start_s, 0.0)
    line = float(ctx.safe.creep_end[i])          # the last centre position clear of every foe lane
    entry = float(build_route(net, sc.ego.route).lane_start_s[1])
    assert entry - 3.0 < line < entry               # short of the junction area's edge by the right turn's bulge
    s_end = float(res.trace["s"].iloc[-1])
    assert not res.summary["collided"] and res.trace["v_lon"].iloc[-1] < 0.1
    assert line - 1.5 <= s_end <= line


# -- the two properties, with real SUMO --------------------------------------------------------
# CI-sized: the ego starts 40 m before its incoming lane's end at 10 m/s and its goal is 20 m
# past the exit (the generated scenarios' 100 m / 80 m only lengthen the straight parts).
APPROACH_M, AFTER_M = 40.0, 20.0
EGO_LENGTH_M = 4.5
V_CREEP, BRAKE, ACCEL = 1.0, 2.0, 2.0     # [m/s], [m/s^2], [m/s^2]


def time_bound(d_approach: float, l_zone: float, d_after: float, v0: float, v_lim: float) -> float:
    """Time [s] to the goal of an ego that is slow but never waits (every distance of the
    ego's footprint centre along its route):

    1. approach: holds its start speed ``v0``, then brakes gently (BRAKE = 2 m/s^2, a quarter
       of its limit) to the creep speed V_CREEP = 1 m/s just as its front reaches the junction
       area: ``(d_approach - (v0^2 - V_CREEP^2) / (2 BRAKE)) / v0 + (v0 - V_CREEP) / BRAKE``;
    2. creep: crosses the whole conflict zone at V_CREEP, from its front entering the junction
       area to its rear leaving it, ``l_zone`` = the junction length along the route plus the
       ego's length: ``l_zone / V_CREEP``;
    3. leave: accelerates at ACCEL = 2 m/s^2 (half its limit) from V_CREEP to the speed limit
       ``v_lim`` and holds it over the remaining ``d_after`` (or reaches the goal while still
       accelerating).

    Every phase is slower than the lattice's moves need to be (it brakes at up to 8 and
    accelerates at up to 4 m/s^2, and creeping only has to reach the first foe lane), so a
    planner that stops for a hidden vehicle that never comes, looks, and goes, is inside it.
    An ego that waits at the junction for ever is not."""
    t = (d_approach - (v0 ** 2 - V_CREEP ** 2) / (2 * BRAKE)) / v0 + (v0 - V_CREEP) / BRAKE + l_zone / V_CREEP
    d_acc = (v_lim ** 2 - V_CREEP ** 2) / (2 * ACCEL)
    if d_after <= d_acc:
        return t + (math.sqrt(V_CREEP ** 2 + 2 * ACCEL * d_after) - V_CREEP) / ACCEL
    return t + (v_lim - V_CREEP) / ACCEL + (d_after - d_acc) / v_lim


def test_the_time_bound_by_hand():
    # 30 m approach at 10 m/s: 24.75 m of it braking to 1 m/s (4.5 s), 5.25 m at 10 m/s;
    # 10 m zone at 1 m/s; 47.98 m accelerating to 13.89 m/s (6.445 s) and 52.02 m at 13.89 m/s
    expected = 0.525 + 4.5 + 10.0 + 6.445 + 52.0195 / 13.89
    assert time_bound(30.0, 10.0, 100.0, 10.0, 13.89) == pytest.approx(expected, abs=1e-3)
    # goal reached while accelerating: 4 m from 1 m/s at 2 m/s^2 takes 1.56 s
    assert time_bound(30.0, 10.0, 4.0, 10.0, 13.89) == pytest.approx(0.525 + 4.5 + 10.0 + 1.5616, abs=1e-3)


@pytest.fixture(scope="module")
def junctions(tmp_path_factory):
    """seed -> (generated junction, its short test scenario's overrides, the time bound)."""
    out = {}
    root = tmp_path_factory.mktemp("junctions")
    for seed in (0, 1, 2, 6, 13):
        j = generate_junction(seed, root / str(seed))
        entry, exit_ = j.junction_s
        start, goal = entry - APPROACH_M, exit_ + AFTER_M
        bound = time_bound(entry - EGO_LENGTH_M / 2 - start, exit_ - entry + EGO_LENGTH_M,
                           goal - (exit_ + EGO_LENGTH_M / 2), 10.0, j.layout.speed_mps)
        out[seed] = (j, (("ego.start_s", start), ("ego.goal_s", goal)), bound)
    return out


@pytest.mark.parametrize("seed", [
    0,    # 3 arms, left turn, the cross road has priority: goal at 9.3 s (bound 40.3 s)
    1,    # 4 arms, right turn, the ego's road has priority: goal at 7.8 s (bound 27.4 s)
    13,   # 4 arms, straight, the ego's road has priority: goal at 6.8 s (bound 36.2 s)
    2,    # 3 arms, left turn, 3 m setback: froze before the junction until Ω by conflict areas
    6,    # 4 arms of 2 lanes, straight: froze before the junction until Ω by conflict areas
])
def test_with_no_cross_traffic_the_hybrid_reaches_its_goal_within_the_derived_bound(junctions, seed):
    """Property (a); the bound is :func:`time_bound`'s, per junction."""
    j, overrides, bound = junctions[seed]
    sc = load_scenario_values(str(j.scenario_file), (*overrides, ("duration_s", float(math.ceil(bound)))))
    assert sc.pursuers == () and sc.flows == ()
    summary = run_episode(sc, PlannerKind.HYBRID).summary
    assert not summary["collided"]
    assert summary["goal_reached"], (f"{j.layout.describe()}: progress {summary['progress_m']:.1f} m of "
                                      f"{sc.ego.goal_s - sc.ego.start_s:.1f} in {summary['sim_time_s']:.1f} s")
    assert summary["time_to_goal_s"] <= bound


#: Pursuer samples per junction of property (b): every behaviour on each, lanes and the rest drawn.
SAFETY_SEEDS = (0, 6)


@pytest.fixture(scope="module")
def safety_runs(junctions):
    """(junction seed, sample, planner, summary) of every episode of property (b)."""
    out = []
    for seed in SAFETY_SEEDS:
        j, overrides, _ = junctions[seed]
        space = SampleSpace(scenario=str(j.scenario_file), lanes=tuple(LaneOption(f.lane, f.route, (0.6, 1.0))
                                                                       for f in j.foe_lanes),
                            spawn_time_s=(0.0, 4.0), speed_frac=(0.3, 1.0), trigger_s=(0.0, 3.0), duration_s=10.0,
                            fixed=overrides)
        rng = np.random.default_rng([seed, 17])
        for behaviour in ALL_BEHAVIOURS:
            sample = sample_at(space, int(rng.integers(len(space.lanes))), behaviour, rng.uniform(size=4),
                               int(rng.integers(2**31 - 1)), f"junction_{seed}#{behaviour.value}")
            sc = load_scenario_values(space.scenario, sample.overrides())
            for planner in (PlannerKind.HYBRID, PlannerKind.BASELINE):
                out.append((seed, sample, planner, run_episode(sc, planner, seed=sample.seed).summary))
    return out


def test_against_pursuers_drawn_from_the_hidden_set_hybrid_and_baseline_never_collide(safety_runs):
    """Property (b): pursuers drawn from the tracked hidden set (the campaign's sampler, spawn
    state ``pos_frac``/``speed_frac`` of the set at spawn time), every behaviour on every
    junction, near the junction while the ego arrives."""
    assert len(safety_runs) == len(SAFETY_SEEDS) * len(ALL_BEHAVIOURS) * 2
    assert {(seed, s.behaviour) for seed, s, _, _ in safety_runs} == \
        {(seed, b) for seed in SAFETY_SEEDS for b in ALL_BEHAVIOURS}
    for seed, sample, planner, summary in safety_runs:
        where = f"{planner.value} on junction {seed}, {sample.sample_id} ({sample.lane}, {sample.route})"
        assert summary["pursuers_spawned"] == 1 and summary["pursuer_admissible"] is True, where
        assert not summary["collided"] and summary["n_collisions"] == 0, where
    # the pursuers do come near: most pass within sensor range, some close to the ego
    gaps = np.array([s["min_gap_to_pursuer_m"] for *_, s in safety_runs], dtype=float)
    assert np.isfinite(gaps).mean() >= 0.8 and np.nanmin(gaps) < 10.0

