"""numba kernels of the planners against their slow references."""

import numpy as np

from occsim.planning import _clearance_kernels as CK
from occsim.road.footprint import overlaps, rectangle_corners


def test_clearance_kernel_agrees_with_the_separating_axis_reference():
    rng = np.random.default_rng(11)
    agree = hits = 0
    for _ in range(3000):
        n = int(rng.integers(0, 4))
        px, py, pyaw = rng.uniform(-8, 8), rng.uniform(-4, 4), rng.uniform(-np.pi, np.pi)
        boxes = rectangle_corners(rng.uniform(-8, 8, n), rng.uniform(-4, 4, n), rng.uniform(-np.pi, np.pi, n),
                                  rng.uniform(3, 12, n), rng.uniform(1.5, 2.6, n)) if n else np.zeros((0, 4, 2))
        ref = bool(overlaps(rectangle_corners(px, py, pyaw, 5.1, 2.4)[0], boxes).any()) if n else False
        got = CK.poses_hit_boxes(np.array([px]), np.array([py]), np.array([pyaw]), 2.55, 1.2,
                                 np.array([0, n], dtype=np.int64), np.ascontiguousarray(boxes))
        agree += got == ref
        hits += ref
    assert agree == 3000 and 300 < hits < 2700


def test_edge_clearance_kernel_agrees_with_its_reference_on_the_overtaking_road():
    from occsim.game.ego import EgoLimits, EgoState
    from occsim.hidden.hidden_set import HiddenSet, VisibleIntervals
    from occsim.game.observed import Observed
    from occsim.perception.occluders import Occluders
    from occsim.planning.clearance import EdgeChecker
    from occsim.planning.context import PlanningContext
    from occsim.planning.base import Observation
    from occsim.road.route import build_route
    from occsim.road.sumo_net import load_network
    from occsim.road.lane_graph import lanes_of_interest
    from occsim.odd import ODD
    from occsim.scenarios.catalogue import networks_dir

    net = load_network(networks_dir() / "overtake" / "overtake.net.xml")
    route = build_route(net, ["E0"])
    graph = lanes_of_interest(net, route)
    ctx = PlanningContext.build(net, route, graph, odd=ODD(), limits=EgoLimits(), horizon_steps=4, step_s=0.5,
                                statics=Occluders.empty(), terrain=None, sensor_height=1.6, sensor_range=200.0)
    rng = np.random.default_rng(5)
    agree = blocked = 0
    for trial in range(400):
        n = int(rng.integers(1, 4))
        lanes = rng.integers(0, len(graph), n)
        obs = Observed.on_lanes(graph, [f"v{i}" for i in range(n)], lanes, rng.uniform(50, 200, n),
                                rng.uniform(0, 20, n), np.full(n, 12.0), np.full(n, 2.5))
        ego = EgoState(s=float(rng.uniform(60, 160)), l=float(rng.choice([0.0, 1.0, 3.5])),
                       v_lon=float(rng.uniform(0, 20)), v_lat=float(rng.choice([-1.0, 0.0, 1.0])), t=0.0)
        hidden = HiddenSet.initial(graph, VisibleIntervals.nothing(graph), 0.0, ODD())
        view = Observation(t=0.0, ego=ego, speed_limit=20.0, obstacles=obs, adversaries=(), hidden=hidden, detected=obs)
        ec = EdgeChecker(ctx, view)
        for a in ctx.actions[rng.choice(len(ctx.actions), 5, replace=False)]:
            start = EgoState(s=ego.s, l=ego.l, v_lon=ego.v_lon, v_lat=ego.v_lat, t=0.5 * int(rng.integers(0, 3)))
            got, ref = ec.clear(start, a, start), ec.clear_reference(start, a, start)
            agree += got == ref
            blocked += not ref
    assert agree == 2000 and 200 < blocked < 1800


def test_edges_keep_clear_of_an_observed_leader_anywhere_its_braking_bound_allows():
    """A truck 6 m ahead of the ego (bumper to bumper), both at 15 m/s: holding speed for an edge is clear of the
    truck's constant-speed prediction, but not of the truck braking at d_obs = 4 m/s^2 (it
    drops back 0.5 * 4 * t^2, 8 m by t = 2 s); with d_obs = 0 the edge is clear. The edge
    boxes cover every braking profile up to d_obs (checked against brute force)."""
    from occsim.game.ego import EgoLimits, EgoState
    from occsim.game.observed import Observed
    from occsim.hidden.hidden_set import HiddenSet, VisibleIntervals
    from occsim.odd import ODD
    from occsim.perception.occluders import Occluders
    from occsim.planning.base import Observation
    from occsim.planning.clearance import EdgeChecker
    from occsim.planning.context import PlanningContext
    from occsim.road.lane_graph import lanes_of_interest
    from occsim.road.route import build_route
    from occsim.road.sumo_net import load_network
    from occsim.scenarios.catalogue import networks_dir

    net = load_network(networks_dir() / "overtake" / "overtake.net.xml")
    route = build_route(net, ["E0"])
    graph = lanes_of_interest(net, route)
    ego = EgoState(s=100.0, l=0.0, v_lon=15.0, v_lat=0.0, t=0.0)
    lane = graph.index(route.lane_ids[0])
    truck = Observed.on_lanes(graph, ["truck"], [lane], [100.0 + 2.25 + 6.0 + 6.0], [15.0], [12.0], [2.5])
    hold = np.array([0.0, 0.0])
    clear = {}
    for d_obs in (0.0, 4.0):
        odd = ODD(d_obs=d_obs)
        ctx = PlanningContext.build(net, route, graph, odd=odd, limits=EgoLimits(), horizon_steps=4, step_s=0.5,
                                    statics=Occluders.empty(), terrain=None, sensor_height=1.6, sensor_range=200.0)
        view = Observation(t=0.0, ego=ego, speed_limit=20.0, obstacles=truck, adversaries=(),
                           hidden=HiddenSet.initial(graph, VisibleIntervals.nothing(graph), 0.0, odd), detected=truck)
        ec = EdgeChecker(ctx, view)
        # the edge starting 1.5 s after the observation (its last 0.5 s reach t = 2 s)
        start = EgoState(s=ego.s + 15.0 * 1.5, l=0.0, v_lon=15.0, v_lat=0.0, t=1.5)
        clear[d_obs] = (ec.clear(start, hold, start), ec.clear_reference(start, hold, start))
        # brute force: every profile braking at d_obs for a while, then holding its speed
        x, y, length = truck.straight_reach(np.array([[1.7]]), d_obs)
        for t_brake in np.linspace(0.0, 1.7, 18):
            v1 = max(15.0 - d_obs * t_brake, 0.0)
            tb = min(t_brake, 15.0 / d_obs) if d_obs else t_brake
            run = 15.0 * tb - 0.5 * d_obs * tb * tb + v1 * (1.7 - t_brake)
            front, rear = truck.x[0] + run + 6.0, truck.x[0] + run - 6.0
            assert x[0, 0] - length[0, 0] / 2 - 1e-9 <= rear and front <= x[0, 0] + length[0, 0] / 2 + 1e-9
    assert clear[0.0] == (True, True) and clear[4.0] == (False, False), clear


def _junction_context():
    """A planning context on the junction route: three lanes (approach, junction-internal,
    main road)."""
    from occsim.game.ego import EgoLimits
    from occsim.road.lane_graph import lanes_of_interest
    from occsim.odd import ODD
    from occsim.perception.occluders import Occluders
    from occsim.planning.context import PlanningContext
    from occsim.road.route import build_route
    from occsim.road.sumo_net import load_network
    from occsim.scenarios.catalogue import networks_dir

    net = load_network(networks_dir() / "t_junction" / "t_junction.net.xml")
    route = build_route(net, ["S2J", "J2W"])
    ctx = PlanningContext.build(net, route, lanes_of_interest(net, route), odd=ODD(), limits=EgoLimits(),
                                horizon_steps=4, step_s=0.5, statics=Occluders.empty(), terrain=None,
                                sensor_height=1.6, sensor_range=100.0)
    assert len(route.lane_ids) == 3
    return ctx


def _boundary_heavy_s(rng, ctx, n):
    """Arc lengths along (and a little beyond) the route, a third exactly on lane starts."""
    s = rng.uniform(-5.0, ctx.route.length + 5.0, n)
    s[: n // 3] = rng.choice(np.asarray(ctx.route.lane_start_s), n // 3)
    return s


def test_vectorised_speed_limits_agree_with_the_scalar_lookup():
    import dataclasses

    ctx = _junction_context()
    # the built-in limits are all 15 m/s: distinct ones make a wrong lookup visible
    ctx = dataclasses.replace(ctx, limit_values=np.array([15.0, 8.0, 12.0]))
    s = _boundary_heavy_s(np.random.default_rng(9), ctx, 3000)
    got = ctx.speed_limits(s)
    assert np.array_equal(got, [ctx.speed_limit(float(x)) for x in s])
    assert set(got.tolist()) == {15.0, 8.0, 12.0}


def test_lane_penalty_kernel_is_bit_identical_to_its_numpy_reference_across_route_lanes():
    """On the junction route's three lanes, at the lane boundaries and between them."""
    from occsim.planning.clearance import lane_penalties, lane_penalties_reference

    ctx = _junction_context()
    # the built-in lanes are all 3.5 m wide: give them different widths so that a wrong lane
    # lookup changes the costs
    ctx.__dict__["route_lane_widths"] = np.array([3.0, 4.5, 3.5])
    rng = np.random.default_rng(8)
    n_over = 0
    for _ in range(300):
        n = int(rng.integers(1, 40))
        s = _boundary_heavy_s(rng, ctx, n)
        l = rng.uniform(-2.0, 4.0, n)
        a_lon, a_lat = rng.uniform(-8, 4, n), rng.uniform(-3, 3, n)
        got, ref = lane_penalties(ctx, s, l, a_lon, a_lat), lane_penalties_reference(ctx, s, l, a_lon, a_lat)
        assert np.array_equal(got, ref)
        n_over += int((ref - 0.05 * np.abs(a_lat) - 0.02 * np.abs(a_lon) - 0.05 * np.abs(l) > 0.1).sum())
    assert n_over > 100   # the over-the-centre-line term occurs
