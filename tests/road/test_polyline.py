import numpy as np
import pytest

from occsim.road.polyline import Polyline
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.catalogue import networks_dir


def _net(name):
    return load_network(networks_dir() / name / f"{name}.net.xml")


def test_arc_length_and_positions_on_a_right_angle():
    pl = Polyline.from_points(np.array([[0, 0], [10, 0], [10, 5]]))
    assert pl.length == pytest.approx(15.0)
    np.testing.assert_allclose(pl.position(np.array([0, 5, 10, 12.5]), 0.0), [[0, 0], [5, 0], [10, 0], [10, 2.5]])
    np.testing.assert_allclose(pl.position(5.0, 2.0), [5, 2])      # left of travel is +y on the first leg
    np.testing.assert_allclose(pl.heading(np.array([1.0, 14.0])), [0.0, np.pi / 2])


def test_frenet_round_trip_within_a_millimetre_on_random_curved_paths():
    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(50):
        # smooth random paths: heading turns by at most 30 degrees per vertex
        heading = np.cumsum(rng.uniform(-np.radians(30), np.radians(30), 12))
        steps = rng.uniform(5, 20, 12)[:, None] * np.column_stack([np.cos(heading), np.sin(heading)])
        pl = Polyline.from_points(np.vstack([[0, 0], np.cumsum(steps, axis=0)]))
        s = rng.uniform(0, pl.length, 400)
        l = rng.uniform(-3, 3, 400)
        # (s, l) is a chart only away from the vertices' corner wedges, whose size is
        # |l| tan(turn / 2) <= |l| tan(15 deg); keep clear of them
        clear = np.min(np.abs(s[:, None] - pl.s[None, :]), axis=1) > np.abs(l) * 0.3 + 1e-3
        s2, l2 = pl.project(pl.position(s, l))
        assert np.max(np.abs(s2 - s)[clear]) < 1e-3
        assert np.max(np.abs(l2 - l)[clear]) < 1e-3
        checked += int(clear.sum())
    assert checked > 15000


def test_frenet_round_trip_of_s_and_l_on_the_built_in_routes():
    for net_name, edges in [("blind_summit", ["E0"]), ("overtake", ["E0"]), ("t_junction", ["S2J", "J2W"])]:
        net = _net(net_name)
        route = build_route(net, edges)
        s = np.linspace(1, route.length - 1, 500)
        for l in (-1.5, 0.0, 1.75, 3.5):
            s2, l2 = route.path.project(route.path.position(s, np.full_like(s, l)))
            # away from the junction corners, (s, l) itself comes back exactly
            straight = (s < 90) | (s > 110) if net_name == "t_junction" else np.ones_like(s, bool)
            assert np.max(np.abs(s2 - s)[straight]) < 1e-3
            assert np.max(np.abs(l2 - l)[straight]) < 1e-3


def test_summit_elevation_profile_is_7_2_degrees_for_10_m():
    lane = _net("blind_summit").lane("E0_0")
    s = np.array([100.0, 250.0, 290.0, 329.16, 368.0, 408.32, 500.0])
    z = lane.centre.elevation(s)
    slope = np.degrees(np.arctan(10.0 / 79.16))
    assert slope == pytest.approx(7.2, abs=0.01)
    np.testing.assert_allclose(z, [0, 0, 40 * np.tan(np.radians(slope)), 10.0, (408.32 - 368) * 10 / 79.16, 0, 0], atol=1e-6)
    # SUMO positions are 3-D arc lengths: the slope legs are longer than their run
    assert lane.centre.to_3d_length(658.32) == pytest.approx(500 + 2 * np.hypot(79.16, 10.0), abs=1e-6)


def test_route_through_the_junction_chains_the_internal_lane():
    net = _net("t_junction")
    route = build_route(net, ["S2J", "J2W"])
    assert route.lane_ids == ("S2J_0", ":J_3_0", "J2W_0")
    assert route.lane_at(92.0)[0] == "S2J_0" and route.lane_at(100.0)[0] == ":J_3_0"
    assert route.length == pytest.approx(92.5 + net.lane(":J_3_0").length + 192.5, abs=1e-6)
    with pytest.raises(ValueError, match="not reachable"):
        build_route(net, ["S2J", "E2J"])


def test_scalar_point_is_position_bit_for_bit():
    """The search's scalar fast path gives exactly the vectorised floats (plans must not
    depend on which one a caller uses), beyond the ends too."""
    rng = np.random.default_rng(0)
    p = Polyline.from_points(np.cumsum(rng.normal(size=(50, 2)), axis=0))
    for _ in range(5000):
        s, l = float(rng.uniform(-5, p.length + 5)), float(rng.uniform(-4, 4))
        x, y = p.position(s, l)
        assert p.point(s, l) == (float(x), float(y))


def test_scalar_heading_and_elevation_are_the_numpy_floats_bit_for_bit():
    """``heading_at`` / ``elevation_at`` (the predicted FOV's per-node sensor pose) give
    exactly ``heading`` / ``elevation``: random arc lengths, every vertex, exactly on and
    beyond both ends, on a random 3-D polyline and on every built-in route."""
    from occsim.scenarios.catalogue import builtin_names
    from occsim.scenarios.loader import load_scenario
    from occsim.scenarios.network_check import cached_network

    rng = np.random.default_rng(1)
    xy = np.cumsum(rng.normal(size=(60, 2)), axis=0)
    lines = [Polyline.from_points(np.column_stack([xy, rng.uniform(-3, 12, 60)]))]
    for key in sorted({(str(sc.net_file), tuple(sc.ego.route)) for sc in
                       (load_scenario(n, ()) for n in builtin_names())}):
        lines.append(build_route(cached_network(key[0]), key[1]).path)
    hilly = checked = 0
    for p in lines:
        s = np.concatenate([rng.uniform(-5, p.length + 5, 3000), p.s, [0.0, p.length, -1e-12, p.length + 1e-9],
                            np.nextafter(p.s, np.inf), np.nextafter(p.s, -np.inf)])
        for v in s.tolist():
            assert p.heading_at(v) == float(p.heading(v))
            assert p.elevation_at(v) == float(p.elevation(v))
            checked += 1
        hilly += bool(np.ptp(p.z) > 1.0)
    assert p.elevation_at(float("nan")) != p.elevation_at(float("nan"))  # nan, as np.interp
    assert len(lines) >= 8 and hilly >= 2 and checked > 24000
