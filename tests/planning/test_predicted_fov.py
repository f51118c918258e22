"""The predicted field of view's fast path (one kernel call from the node's pose to the
cleared intervals) against its reference path (numpy pose, ``lane_visibility``'s masks,
``VisibleIntervals.from_mask``), exactly, on every built-in scenario's network."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from occsim.game.ego import EgoLimits
from occsim.game.observed import Observed
from occsim.perception.occluders import Occluders
from occsim.perception.sumo_polys import read_polygons
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import Sensor, lane_visibility
from occsim.planning.context import PlanningContext
from occsim.road.lane_graph import lanes_of_interest
from occsim.road.route import build_route
from occsim.scenarios.catalogue import builtin_names
from occsim.scenarios.loader import load_scenario
from occsim.scenarios.network_check import cached_network

# the predicted FOV reads neither the game's tables nor the lateral band: a stub stands in
# for the GameContext, which takes seconds to build per network
_NO_GAME = SimpleNamespace(cross=SimpleNamespace(road_lo=np.zeros(1), road_hi=np.zeros(1)),
                           grid=SimpleNamespace(s0=0.0, ds=1.0))


def _contexts():
    """One planning context per distinct (network, route, additional files, sensor, ODD)
    of the built-in scenarios, as the episode builds it (statics from the additional
    files' polygons, terrain on networks with elevation)."""
    seen = {}
    for name in builtin_names():
        sc = load_scenario(name, ())
        key = (sc.net_file, tuple(sc.ego.route), sc.additional_files, sc.sensor, sc.odd)
        seen.setdefault(key, name)
    out = []
    for (net_file, edges, additional, sensor, odd), name in seen.items():
        net = cached_network(net_file)
        route = build_route(net, edges)
        polys = [p for f in additional for p in read_polygons(f, types=None).values()]
        ctx = PlanningContext.build(
            net, route, lanes_of_interest(net, route), odd=odd, limits=EgoLimits(), horizon_steps=4, step_s=0.5,
            statics=Occluders.from_polygons(polys) if polys else Occluders.empty(),
            terrain=Terrain.from_network(net) if net.has_elevation else None, sensor_height=sensor.height_m,
            sensor_range=sensor.range_m, game=_NO_GAME, sensor_offset=sensor.offset_m)
        out.append((name, ctx))
    return out


@pytest.fixture(scope="module")
def contexts():
    return _contexts()


def _vehicles(rng, ctx, n):
    """``n`` observed vehicles around the route (some off it, some a stop line's wall that
    blocks nothing), moving along their headings."""
    s = rng.uniform(-10, ctx.route.length + 10, n)
    l = rng.choice([0.0, 3.2, -3.2, 7.0], n) + rng.normal(0, 0.5, n)
    xy = np.array([ctx.route.path.point(float(a), float(b)) for a, b in zip(s, l)]).reshape(-1, 2)
    yaw = ctx.route.path.heading(s) + rng.choice([0.0, np.pi], n) + rng.normal(0, 0.2, n)
    return Observed(ids=tuple(f"v{i}" for i in range(n)), lane=np.full(n, -1), lane_s=np.zeros(n),
                    speed=rng.uniform(0, 20, n), length=rng.uniform(3.5, 14, n), width=rng.uniform(1.6, 2.6, n),
                    x=xy[:, 0], y=xy[:, 1], yaw=yaw, occludes=rng.random(n) < 0.85)


def _same(a, b) -> bool:
    return all(x.dtype == y.dtype and x.shape == y.shape and np.array_equal(x, y)
               for x, y in ((a.off, b.off), (a.lo, b.lo), (a.hi, b.hi)))


def test_predicted_cleared_is_its_reference_bit_for_bit_on_every_builtin_network(contexts):
    rng = np.random.default_rng(21)
    nets = set()
    trials = runs = occupied_only = changed_by_vehicles = 0
    for name, base in contexts:
        nets.add(base.net)
        # the scenario's own sensor, and one mounted 2.3 m ahead (the path-heading branch)
        for ctx in (base, dataclasses.replace(base, sensor_offset=2.3)):
            path = ctx.route.path
            for trial in range(60):
                s = float(rng.choice(path.s)) if trial % 10 == 0 else float(rng.uniform(-5, path.length + 5))
                l = float(rng.choice([0.0, 3.2, rng.uniform(-4, 8)]))
                tau = float(rng.uniform(0, 6))
                none = Observed.empty()
                obs = _vehicles(rng, ctx, int(rng.integers(1, 12))) if trial % 3 else none
                fast = ctx.predicted_cleared(s, l, tau, obs)
                ref = ctx.predicted_cleared_reference(s, l, tau, obs)
                assert _same(fast, ref), (name, s, l, tau)
                # with the depth's occluders handed in, as the hybrid's search does
                occ = ctx.predicted_occluders(tau, obs)
                ref_occ = ctx.predicted_occluders_reference(tau, obs)
                for f in ("xy", "offsets", "is_vehicle", "is_convex", "bbox"):
                    assert np.array_equal(getattr(occ, f), getattr(ref_occ, f)), (name, f)
                assert _same(ctx.predicted_cleared(s, l, tau, obs, occ), ref)
                trials += 1
                runs += len(fast.lo)
                if len(obs):
                    changed_by_vehicles += not _same(fast, ctx.predicted_cleared(s, l, tau, none))
                    x, y, z = ctx.sensor_pose(s, l)
                    vis = lane_visibility(Sensor(x, y, z, ctx.sensor_height, ctx.sensor_range), occ, ctx.samples,
                                          ctx.terrain, ctx.odd.h_min)
                    occupied_only += bool(np.any(vis.occupied & ~vis.visible))
    assert len(nets) == len({sc.net_file for sc in (load_scenario(n, ()) for n in builtin_names())})
    assert trials == 120 * len(contexts) and runs > 10 * trials
    # the vehicles matter: they hide lanes, and their bodies clear what the sensor cannot see
    assert changed_by_vehicles > 0.25 * trials and occupied_only > 0.2 * trials, (changed_by_vehicles, occupied_only)


def test_predicted_cleared_checks_the_pose_as_the_sensor_does(contexts):
    _, ctx = contexts[0]
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError, match="finite"):
            ctx.predicted_cleared(0.0, bad, 0.0, Observed.empty())
        with pytest.raises(ValueError, match="finite"):
            ctx.predicted_cleared_reference(0.0, bad, 0.0, Observed.empty())
