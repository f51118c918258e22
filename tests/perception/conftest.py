"""Shared builders for the perception tests: built-in networks and random scenes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from occsim.perception.occluders import Occluders
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import Sensor
from occsim.road.sumo_net import load_network
from occsim.scenarios.catalogue import networks_dir

NETS = networks_dir()


@pytest.fixture(scope="session")
def summit_net():
    return load_network(NETS / "blind_summit" / "blind_summit.net.xml")


@pytest.fixture(scope="session")
def overtake_net():
    return load_network(NETS / "overtake" / "overtake.net.xml")


@pytest.fixture(scope="session")
def junction_net():
    return load_network(NETS / "t_junction" / "t_junction.net.xml")


@dataclass
class RandomScene:
    sensor: Sensor
    occluders: Occluders
    terrain: Terrain
    points: np.ndarray  # (M, 3)


def star_polygon(rng, centre, r_lo, r_hi, k) -> np.ndarray:
    """A simple polygon (vertices at increasing angles around ``centre``), often non-convex."""
    from shapely.geometry import Polygon

    while True:
        ang = np.sort(rng.uniform(0, 2 * np.pi, k))
        rad = rng.uniform(r_lo, r_hi, k)
        poly = centre + np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
        if Polygon(poly).is_valid and Polygon(poly).area > 1.0:
            return poly


def random_hill(rng) -> tuple[np.ndarray, float]:
    """A ribbon centreline (N, 3) rising and falling by several metres, and its width."""
    n = rng.integers(3, 7)
    start = rng.uniform(-60, 60, 2)
    heading = rng.uniform(0, 2 * np.pi)
    pts = [start]
    for _ in range(n - 1):
        heading += rng.normal(0, 0.4)
        pts.append(pts[-1] + rng.uniform(10, 40) * np.array([np.cos(heading), np.sin(heading)]))
    z = rng.uniform(-2, 10, n)
    return np.column_stack([np.array(pts), z]), float(rng.uniform(3, 8))


def make_random_scene(rng, n_points: int) -> RandomScene:
    """Vehicles, convex and non-convex buildings, and (usually) hills; the points mix uniform
    ones, road points on the hills, points inside vehicles and points hugging corners."""
    polys = [star_polygon(rng, rng.uniform(-50, 50, 2), 2, 12, rng.integers(3, 9))
             for _ in range(rng.integers(0, 4))]
    occ = Occluders.from_polygons(polys)
    nv = rng.integers(0, 9)
    veh = np.column_stack([rng.uniform(-60, 60, (nv, 2)), rng.uniform(-np.pi, np.pi, nv),
                           rng.uniform(3, 12, nv), rng.uniform(1.6, 2.6, nv)])
    occ = occ.with_vehicles(*veh.T)
    hills = [random_hill(rng) for _ in range(rng.integers(0, 3) if rng.random() < 0.85 else 0)]
    terrain = Terrain.from_centrelines([h[0] for h in hills], [h[1] for h in hills]) if hills else Terrain.flat()
    sxy = rng.uniform(-30, 30, 2)
    if hills and rng.random() < 0.5:  # stand on a hill
        c = hills[0][0]
        sxy = c[0, :2] + rng.uniform(0.1, 0.9) * (c[1, :2] - c[0, :2])
    z_s = terrain.height_at(sxy[None])[0] if not terrain.is_flat else np.nan
    sensor = Sensor(float(sxy[0]), float(sxy[1]), float(z_s) if np.isfinite(z_s) else 0.0,
                    float(rng.uniform(1.0, 2.5)), float(rng.uniform(30, 90)))
    pts = [rng.uniform(-70, 70, (n_points // 2, 2))]
    for c, _ in hills:
        k = rng.integers(0, len(c) - 1, n_points // 8)
        t = rng.random(len(k))[:, None]
        pts.append(c[k, :2] + t * (c[k + 1, :2] - c[k, :2]))
    if nv:
        j = rng.integers(0, nv, n_points // 8)
        pts.append(veh[j, :2] + rng.normal(0, 1.0, (len(j), 2)))
    if len(occ):
        corners = occ.xy[rng.integers(0, len(occ.xy), n_points // 8)]
        pts.append(corners + rng.normal(0, 1e-3, corners.shape))
    have = sum(len(p) for p in pts)
    if have < n_points:
        pts.append(rng.uniform(-70, 70, (n_points - have, 2)))
    xy = np.vstack(pts)[:n_points]
    z = terrain.height_at(xy) if not terrain.is_flat else np.full(len(xy), np.nan)
    z = np.where(np.isfinite(z), z, rng.uniform(0, 3, len(xy)))
    return RandomScene(sensor, occ, terrain, np.column_stack([xy, z]))


@pytest.fixture
def random_scene():
    return make_random_scene
