"""Figures and the animation are written as valid images with visible content."""

import numpy as np
import pandas as pd
from PIL import Image

from occsim.reporting.animation import AnimationSpec, animate, building_polygons
from occsim.reporting.figures import sweep_figure, velocity_progress_figure
from occsim.scenarios.loader import load_scenario
from occsim.scenarios.network_check import cached_network


def _trace(n, v0, a, collide_at=None):
    t = np.arange(n) * 0.1
    v = v0 + a * t
    s = 10 + v0 * t + a * t ** 2 / 2
    collided = np.zeros(n, dtype=bool)
    if collide_at is not None:
        collided[collide_at:] = True
    return pd.DataFrame({"t": t, "s": s, "v_lon": v, "v_lat": 0.0, "collided": collided})


def _distinct_colours(path) -> int:
    with Image.open(path) as im:
        return len(np.unique(np.asarray(im.convert("RGB")).reshape(-1, 3), axis=0))


def test_velocity_and_sweep_figures_are_valid_pngs(tmp_path):
    traces = {"hybrid": _trace(100, 10.0, 1.0), "baseline": _trace(100, 10.0, -0.5), "naive": _trace(80, 12, 0, 50)}
    path = velocity_progress_figure(traces, "summit", tmp_path / "v.png")
    with Image.open(path) as im:
        assert im.format == "PNG" and im.size == (600, 360)
    assert _distinct_colours(path) > 20  # lines, text and legend, not a blank canvas
    runs = pd.DataFrame({"status": "ok", "scenario": "summit_traffic", "planner": ["naive"] * 4 + ["hybrid"] * 4,
                         "param.traffic.density_scale": [0.5, 0.5, 2.0, 2.0] * 2,
                         "progress_m": [100.0, 90.0, 80.0, 60.0, 120.0, 110.0, 100.0, 95.0],
                         "collided": [False, True, True, True, False, False, False, False]})
    path = sweep_figure(runs, "traffic.density_scale", tmp_path / "sweep.png")
    with Image.open(path) as im:
        assert im.format == "PNG" and im.size == (900, 280)  # one scenario: a row of two panels
    assert _distinct_colours(path) > 20


def test_episode_animation_is_a_multi_frame_gif_that_follows_the_ego(tmp_path):
    sc = load_scenario("junction_pass")
    net = cached_network(sc.net_file)
    lane = net.lane("S2J_0")  # the ego's approach to the junction
    t = np.arange(0, 2.01, 0.1)
    s = 20 + 10 * t
    xy = lane.centre.position(s)
    yaw = np.full(len(t), float(lane.centre.heading(s[0])))
    trace = pd.DataFrame({"t": t, "x": xy[:, 0], "y": xy[:, 1], "yaw": yaw, "v_lon": 10.0, "v_lat": 0.0,
                          "mode": "open_loop", "collided": t >= 1.95})
    ahead = lane.centre.position(s + 15)
    scene = pd.DataFrame({"t": t, "id": "pursuer0", "kind": "pursuer", "x": ahead[:, 0], "y": ahead[:, 1],
                          "yaw": yaw, "length": 4.5, "width": 1.8, "speed": 10.0})
    buildings = building_polygons(sc.additional_files)
    assert len(buildings) == 3
    path = animate(trace, scene, net, tmp_path / "ep.gif", buildings, title="junction", sensor_range_m=100.0,
                   spec=AnimationSpec(frame_dt_s=0.5, size_in=3.0))
    with Image.open(path) as im:
        assert im.format == "GIF" and im.size == (300, 300)
        assert im.n_frames == 5  # 0.0, 0.5, ..., 2.0 s
        frames = []
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB")).astype(int))
    # the view follows the ego: its colour sits at the centre of the axes in every frame
    centre = (int(300 * (1 - 0.02 - 0.9 / 2)), 150)
    for frame in frames:
        assert np.abs(frame[centre] - [0xFF, 0x00, 0xAA]).max() < 40
    assert not np.array_equal(frames[0], frames[-1])
    assert _distinct_colours(path) > 20
    # long episodes are sampled more sparsely rather than making huge GIFs
    short = animate(trace, scene, net, tmp_path / "short.gif", spec=AnimationSpec(max_frames=3, size_in=2.0))
    with Image.open(short) as im:
        assert im.n_frames == 3 and im.size == (200, 200)
