"""Terrain occlusion: the blind summit's closed-form sight distance, soundness against a dense
sampling of the road surface, and the representation itself."""

from __future__ import annotations

import numpy as np
import pytest

from occsim.perception.occluders import Occluders
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import LaneSamples, Sensor, lane_visibility, visible_points

CREST = 329.16
RUN = 79.16  # horizontal run of the 10 m rise
GRADE = 10.0 / RUN


def profile(x):
    x = np.asarray(x, dtype=float)
    return np.clip(10.0 - GRADE * np.abs(x - CREST), 0.0, None)


def sight_distance_beyond_crest(x_e, eye=1.6, target=1.0) -> float:
    """Closed form: the last target on the down-slope whose sight line passes above the crest.
    With L = crest - x_e, the line from (x_e, z_e + eye) to (crest + d, 10 - GRADE d + target)
    clears the crest iff d (10 - z_e - eye + GRADE L) < target L."""
    z_eye = profile(x_e) + eye
    L = CREST - x_e
    return target * L / (10.0 - z_eye + GRADE * L)


def clears_crest(x_e, x_t, eye=1.6, target=1.0) -> np.ndarray:
    """Closed form per target beyond the crest: its sight line passes strictly above the crest
    (the only convex kink between an eye before the crest and a target after it)."""
    z_eye = profile(x_e) + eye
    z_t = profile(x_t) + target
    return z_eye + (z_t - z_eye) * (CREST - x_e) / (x_t - x_e) > 10.0


@pytest.mark.parametrize("x_e", [240.0, 260.0, 280.0, 300.0, 315.0])
@pytest.mark.parametrize("lane", ["E0_0", "-E0_0"])
def test_summit_sight_distance_matches_closed_form(summit_net, x_e, lane):
    samples = LaneSamples.from_network(summit_net, [lane])
    terrain = Terrain.from_network(summit_net)
    sensor = Sensor(x_e, -1.75, float(profile(x_e)), 1.6, 100.0)
    vis = lane_visibility(sensor, Occluders.empty(), samples, terrain, h_min=1.0)
    x = samples.xyz[:, 0]
    mask = vis.visible
    d_star = sight_distance_beyond_crest(x_e)
    assert 0 < d_star < RUN
    beyond = x > CREST
    measured = x[mask & beyond].max() - CREST
    assert measured <= d_star < measured + samples.spacing
    # everything from the ego to the crest is seen, nothing further down the far side
    ahead = (x >= x_e) & (x <= CREST)
    assert mask[ahead].all()
    assert not mask[beyond & (x > CREST + d_star) & (np.abs(x - x_e) <= 100.0)].any()
    in_range = np.abs(x - x_e) <= 100.0
    np.testing.assert_array_equal(mask[beyond], in_range[beyond] & clears_crest(x_e, x[beyond]))


def test_eye_just_below_crest_height_sees_the_far_flat_again(summit_net):
    """From 7 m before the crest the eye is above the crest's height: the down-slope vanishes
    beyond a few tens of metres but the far flat comes back into view."""
    x_e = 322.0
    samples = LaneSamples.from_network(summit_net, ["E0_0"])
    vis = lane_visibility(Sensor(x_e, -1.75, float(profile(x_e))), Occluders.empty(), samples,
                          Terrain.from_network(summit_net))
    x = samples.xyz[:, 0]
    beyond = (x > CREST) & (x - x_e <= 100.0)
    expected = clears_crest(x_e, x[beyond])
    np.testing.assert_array_equal(vis.visible[beyond], expected)
    assert expected[0] and not expected.all() and expected[-1]  # seen, hidden, seen again


def test_eye_above_the_crest_sees_the_far_side(summit_net):
    x_e = 325.0  # eye at 11.07 m, above the crest
    samples = LaneSamples.from_network(summit_net, ["E0_0"])
    vis = lane_visibility(Sensor(x_e, -1.75, float(profile(x_e))), Occluders.empty(), samples,
                          Terrain.from_network(summit_net))
    x = samples.xyz[:, 0]
    np.testing.assert_array_equal(vis.visible, np.abs(x - x_e) <= 100.0)


def test_terrain_never_reports_a_buried_sight_line_clear(random_scene):
    """Soundness: sample each sight line every 2 cm against the road surface; whenever the
    line is below the surface somewhere the kernel says blocked. Tightness: when the kernel
    says blocked, the sampled line comes within 5 cm of the surface."""
    rng = np.random.default_rng(11)
    n_blocked = n_lines = 0
    for _ in range(30):
        sc = random_scene(rng, 60)
        if sc.terrain.is_flat:
            continue
        vis, _ = visible_points(sc.sensor, Occluders.empty(), sc.points, sc.terrain, 1.0)
        s = np.array([sc.sensor.x, sc.sensor.y])
        for p, v in zip(sc.points, vis):
            d = np.hypot(*(p[:2] - s))
            if d > sc.sensor.range or d == 0:
                continue
            t = np.linspace(0.0, 1.0, max(int(d / 0.02), 2))
            line_z = sc.sensor.eye_z + t * (p[2] + 1.0 - sc.sensor.eye_z)
            ground = sc.terrain.height_at(s + t[:, None] * (p[:2] - s))
            margin = np.where(np.isfinite(ground), line_z - ground, np.inf)
            n_lines += 1
            if margin.min() < -1e-9:
                assert not v
            if not v:
                n_blocked += 1
                assert margin.min() < 0.05
    assert n_lines > 500 and n_blocked > 50


def test_ribbon_representation(summit_net, overtake_net):
    assert Terrain.from_network(overtake_net).is_flat  # no elevation: nothing to occlude
    t = Terrain.from_network(summit_net)
    assert len(t) == 8  # two lanes x four straight segments, no bends
    z = t.height_at(np.array([[CREST, -1.75], [290.0, 1.0], [100.0, -3.0], [300.0, 5.0]]))
    np.testing.assert_allclose(z[:3], [10.0, GRADE * 40.0, 0.0], atol=1e-9)
    assert np.isnan(z[3])  # off the road


def test_bends_have_no_gaps():
    """A left bend leaves a wedge between consecutive ribbon quads on its outer side; a level
    triangle at the bend's height closes it, so the surface is defined and continuous there."""
    line = np.array([[0.0, 0.0, 5.0], [20.0, 0.0, 5.0], [20.0 + 20 * np.cos(0.6), 20 * np.sin(0.6), 7.0]])
    t = Terrain.from_centrelines([line], [4.0])
    assert len(t) == 3
    gap = np.array([[20.5, -1.5], [20.2, -1.9]])  # past the first quad, right of the second
    np.testing.assert_allclose(t.height_at(gap), 5.0)
    # the surface is continuous across the pieces: heights just either side of each seam
    for p in ([19.999, -1.0], [20.001, -1.0]):
        assert t.height_at(np.array([p]))[0] == pytest.approx(5.0, abs=1e-3)
    inner = np.array([20.0, 0.0]) + np.array([np.cos(0.6), np.sin(0.6)]) * 10.0
    assert t.height_at(inner[None])[0] == pytest.approx(6.0)
