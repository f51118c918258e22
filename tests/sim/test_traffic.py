"""Background traffic on the road from the first tick: placement (pure) and real SUMO."""

import numpy as np
import pytest

from occsim.road.route import build_route
from occsim.scenarios.loader import load_scenario
from occsim.scenarios.model import FlowSpec
from occsim.scenarios.network_check import cached_network
from occsim.sim.harness import EGO_ID, Harness
from occsim.sim.snapshot import VehicleKind
from occsim.sim.traffic import (BACKGROUND_LENGTH_M, Occupant, flow_density, initial_vehicles, safe_headway)


def _net(name="overtake"):
    return cached_network(load_scenario("overtake_complete").net_file if name == "overtake" else
                          load_scenario(name).net_file)


def test_a_flow_is_on_the_road_at_its_steady_state_density_unless_told_otherwise():
    assert flow_density(FlowSpec(("E0",), rate_vph=360.0, speed_mps=10.0)) == pytest.approx(10.0)
    assert flow_density(FlowSpec(("E0",), rate_vph=360.0, speed_mps=10.0, density_vpkm=0.0)) == 0.0
    assert flow_density(FlowSpec(("E0",), rate_vph=0.0, speed_mps=10.0, density_vpkm=7.0)) == 7.0


def test_placed_vehicles_match_the_density_and_keep_their_headways():
    net = _net()
    flow = FlowSpec(("E0",), rate_vph=0.0, speed_mps=15.0, density_vpkm=8.0)
    length = net.lane("E0_0").length
    counts = []
    for seed in range(40):
        cars = initial_vehicles((flow,), net, np.random.default_rng(seed))
        counts.append(len(cars))
        pos = np.sort([c.pos_m for c in cars])
        # bumper gaps between consecutive vehicles: at least the headway at their speed
        assert np.all(np.diff(pos) - BACKGROUND_LENGTH_M >= safe_headway(15.0, 15.0) - 1e-9)
        assert all(c.edges == ("E0",) and c.lane_index == 0 and c.speed_mps == 15.0 for c in cars)
    # Poisson draws thinned by the headway rule: fewer than drawn, but most of them
    expected = 8.0 * length / 1000.0
    assert 0.6 * expected < np.mean(counts) <= expected
    assert len(set(counts)) > 3  # seeds change the traffic


def test_placed_vehicles_keep_clear_of_the_ego_both_ways():
    net = _net()
    flow = FlowSpec(("E0",), rate_vph=0.0, speed_mps=20.0, density_vpkm=30.0)
    ego = Occupant("E0_0", 300.0, 304.5, 12.0)
    behind = ahead = 0
    for seed in range(30):
        for c in initial_vehicles((flow,), net, np.random.default_rng(seed), (ego,)):
            if c.pos_m <= ego.rear_m:
                assert ego.rear_m - c.pos_m >= safe_headway(20.0, 12.0)  # a follower can slow to the ego
                behind += 1
            else:
                assert c.pos_m - BACKGROUND_LENGTH_M - ego.front_m >= safe_headway(12.0, 20.0)
                ahead += 1
    assert behind > 30 and ahead > 30
    # where background vehicles brake at most d_obs = 0.5 (the overtaking built-ins), a faster
    # one is placed only where it can slow to the ego's speed that gently
    for seed in range(30):
        for c in initial_vehicles((flow,), net, np.random.default_rng(seed), (ego,), decel=0.5):
            if c.pos_m <= ego.rear_m:
                assert ego.rear_m - c.pos_m >= (20.0 ** 2 - 12.0 ** 2) / (2 * 0.5)


def test_the_traffic_is_in_sumo_at_the_first_snapshot_in_the_ego_s_lane_too():
    """summit_traffic: its flows' vehicles stand on the road, both directions, at t = 0, as
    leaders and followers of the ego in its own lane for some seeds, differently per seed."""
    sc = load_scenario("summit_traffic")
    net = cached_network(sc.net_file)
    route = build_route(net, sc.ego.route)
    layouts, ahead, behind = set(), 0, 0
    for seed in range(4):
        h = Harness(sc, net, route, seed=seed)
        with h:
            snap = h.snapshot()
            o = snap.others
            bg = [k for k in range(len(o)) if o.kind[k] is VehicleKind.BACKGROUND]
            # the placed ones (the flows' own departures at t = 0 come on top)
            assert h.initial_vehicles == sum("_init" in o.ids[k] for k in bg)
            layouts.add(tuple(sorted((round(float(o.x[k])), round(float(o.y[k]))) for k in bg)))
            lanes = {o.ids[k]: h.ls.vehicle.getLaneID(o.ids[k]) for k in bg}
            ego_pos = h.ls.vehicle.getLanePosition(EGO_ID)
            for vid, lane in lanes.items():
                if lane == h.ls.vehicle.getLaneID(EGO_ID):
                    if h.ls.vehicle.getLanePosition(vid) > ego_pos:
                        ahead += 1
                    else:
                        behind += 1
            assert {lanes[v].rsplit("_", 1)[0] for v in lanes} <= {"E0", "-E0"}
    assert len(layouts) == 4 and ahead > 0 and behind > 0, (layouts, ahead, behind)
