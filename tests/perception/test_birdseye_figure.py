"""The bird's-eye helper draws every layer it is given, with the right geometry."""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from shapely.geometry import Point

from occsim.reporting.birdseye import draw_birdseye, lane_ribbon
from occsim.perception.fov import fov_polygon
from occsim.perception.occluders import Occluders, vehicle_corners
from occsim.perception.sumo_polys import read_polygons
from occsim.perception.visibility import LaneSamples, Sensor, lane_visibility
from occsim.scenarios.catalogue import networks_dir


NETS = networks_dir()


def test_junction_snapshot_layers(junction_net, tmp_path):
    buildings = read_polygons(NETS / "t_junction" / "t_junction.poly.add.xml")
    occ = Occluders.from_polygons(list(buildings.values())).with_vehicles([-26.0, -41.0], [-4.25, -4.25], 0.0, 12.0, 2.5)
    sensor = Sensor(1.75, -25.0, 0.0, 1.6, 100.0)
    fov = fov_polygon(sensor, occ)
    lanes = ["W2J_0", "S2J_0", "J2W_0"]
    vis = lane_visibility(sensor, occ, LaneSamples.from_network(junction_net, lanes))
    drawn_hidden = []
    fig = Figure(figsize=(5, 5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    out = draw_birdseye(ax, junction_net, occ, fov, ego=vehicle_corners(1.75, -25.0, np.pi / 2, 4.5, 1.8)[0],
                        lanes=lanes, visibility=vis, hidden=lambda a: drawn_hidden.append(a) or [],
                        danger=Point(0, 0).buffer(5.0), view=(0.0, -10.0, 60.0))
    fig.savefig(tmp_path / "birdseye.png")
    assert len(out["road"]) == len(junction_net.lanes) and len(out["lanes_of_interest"]) == 3
    assert len(out["static"]) == 3 and len(out["vehicle"]) == 2 and len(out["ego"]) == 1
    assert drawn_hidden == [ax] and len(out["danger"]) == 1
    # the FOV patch encloses the polygon's area; the sample dots split as the masks do
    verts = out["fov"][0].get_path().vertices
    x, y = verts[:, 0], verts[:, 1]
    assert abs(0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) - fov.area) < 1e-6 * fov.area
    counts = sorted(len(s.get_offsets()) for s in out["samples"])
    want = sorted(int(n) for n in (np.sum(vis.visible & ~vis.occupied), np.sum(~vis.visible & ~vis.occupied),
                                   np.sum(vis.occupied)) if n)
    assert counts == want
    assert ax.get_xlim() == (-60.0, 60.0) and (tmp_path / "birdseye.png").stat().st_size > 0


def test_lane_ribbon_is_the_lane_surface(overtake_net):
    lane = overtake_net.lane("E0_0")
    rib = lane_ribbon(lane)
    xs, ys = rib[:, 0], rib[:, 1]
    assert xs.min() == 0.0 and xs.max() == 2000.0 and ys.min() == -3.5 and ys.max() == 0.0
