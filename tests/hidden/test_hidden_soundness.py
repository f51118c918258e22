"""Soundness of the hidden set: an admissible hidden vehicle that was never seen is never
outside it (each body part inside a shadow of its lane, its speed at most the bound of the
shadow holding its front), over random lane graphs with random occlusion histories and over
FOV sequences of the built-in scenes; and the same check catches a too-tight tracker."""

import numpy as np
import pytest

from occsim.hidden import speed_bound as sb
from occsim.bench.hidden import builtin_scene

KINDS = ("chaos", "drift", "mask")


def tally(results):
    return {k: sum(r[k] for r in results) for k in results[0]}


def test_no_escapes_over_random_graphs_and_occlusion_histories(random_world, soundness):
    results = []
    for seed in range(16):
        rng = np.random.default_rng(seed)
        graph = random_world.ring() if seed % 8 == 7 else random_world.graph(rng)
        model = soundness.model(graph, soundness.odd)
        dt = (0.1, 0.25, 0.5)[seed % 3]
        for kind in KINDS:
            history = random_world.history(rng, graph, 40, kind)
            results.append(soundness.run(model, history, dt, 2800, seed, *soundness.kernel(model)))
    total = tally(results)
    assert total["escapes"] == 0, total
    assert total["vehicles"] >= 100_000, total
    assert total["never_seen"] >= 5_000, total  # plenty stay hidden through a whole history


@pytest.fixture(scope="module")
def scenes():
    return [builtin_scene(name, dt=dt) for name in ("summit", "junction", "overtake") for dt in (0.1, 0.5)]


def test_no_escapes_through_builtin_fov_sequences(scenes, soundness):
    results = []
    for k, scene in enumerate(scenes):
        model = soundness.model(scene.graph, soundness.odd)
        results.append(soundness.run(model, scene.visible, scene.dt, 19_000, k, *soundness.kernel(model)))
    total = tally(results)
    assert total["escapes"] == 0, total
    assert total["vehicles"] >= 100_000, total
    assert total["never_seen"] >= 30_000, total


def _average_speed(D, T, a_max, v_cap=np.inf):
    # the classic mistake: a hidden car is no faster than its average speed since last seen
    T = np.asarray(T, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = np.where(T > 0, np.maximum(D, 0.0) / np.where(T > 0, T, 1.0), np.inf)
    return np.minimum(v, v_cap)


def _ninety_percent(bound):
    return lambda D, T, a_max, v_cap=np.inf: 0.9 * bound(D, T, a_max, v_cap)


@pytest.mark.parametrize("mutant", [_average_speed, _ninety_percent(sb.speed_bound)], ids=["average", "90pct"])
def test_the_check_catches_a_too_tight_speed_bound(mutant, random_world, soundness, monkeypatch):
    graph, history = random_world.gap(25.0, 60)
    model = soundness.model(graph, soundness.odd)
    sound = soundness.run(model, history, 0.1, 3000, 1, *soundness.reference(model))
    rng = np.random.default_rng(3)
    drift_graph = random_world.graph(rng)
    drift_model = soundness.model(drift_graph, soundness.odd)
    drift = random_world.history(rng, drift_graph, 40, "drift")
    sound_drift = soundness.run(drift_model, drift, 0.25, 3000, 3, *soundness.reference(drift_model))
    monkeypatch.setattr(sb, "speed_bound", mutant)
    broken = soundness.run(model, history, 0.1, 3000, 1, *soundness.reference(model))
    broken_drift = soundness.run(drift_model, drift, 0.25, 3000, 3, *soundness.reference(drift_model))
    assert sound["escapes"] == 0 and sound_drift["escapes"] == 0
    assert broken["escapes"] + broken_drift["escapes"] >= 10, (broken, broken_drift)
