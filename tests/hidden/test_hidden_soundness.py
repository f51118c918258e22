"""Soundness of the hidden set: an admissible hidden vehicle that was never seen is never
outside it (each body part inside a shadow of its lane, its speed at most the bound of the
shadow holding its front), over random lane graphs with random occlusion histories and over
FOV sequences of the built-in scenes; and the same check catches a too-tight tracker.

The first two tests run the chunks of ``occsim soundness`` (``occsim.bench.hidden_soundness``)
in this process: the same worlds and fleets as the first chunks of the 10^6 run."""

import numpy as np
import pytest

from occsim.bench.hidden_soundness import Chunk, run, run_chunk
from occsim.hidden import speed_bound as sb
from occsim.hidden.hidden_set import VisibleIntervals
from occsim.hidden.soundness import SoundnessTally


def test_no_escapes_over_random_graphs_and_occlusion_histories():
    result = run(100_000, seed=0, sources=("random",))
    t = result.sources["random"].tally
    assert t.escapes == 0, t
    assert t.hidden >= 100_000, t
    assert t.worlds >= 48, t  # rings, every history kind and tick length, many graphs
    assert t.never_seen >= 5_000, t  # plenty stay hidden through a whole history
    # the fleet probes the boundary itself: fronts within a millimetre of a shadow's front
    # end, rears at its rear end, speeds at the history-based bound
    assert 0.0 <= t.closest_front_m < 1e-3 and t.near_front >= 1_000, t
    assert 0.0 <= t.closest_rear_m < 1e-3, t
    assert 0.0 <= t.closest_speed_mps < 0.1, t


def test_no_escapes_through_builtin_fov_sequences():
    result = run(100_000, seed=0, sources=("summit", "junction", "overtake"))
    total = result.total
    assert total.escapes == 0, total
    assert total.hidden >= 100_000, total
    assert total.never_seen >= 30_000, total
    for name, s in result.sources.items():
        assert s.tally.hidden >= 33_000 and s.chunks >= 2, (name, s)  # both tick lengths
        assert 0.0 <= s.tally.closest_front_m < 1e-2, (name, s)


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
    sound = soundness.check(model, history, 0.1, 3000, 1, soundness.reference(model))
    rng = np.random.default_rng(3)
    drift_graph = random_world.graph(rng)
    drift_model = soundness.model(drift_graph, soundness.odd)
    drift = random_world.history(rng, drift_graph, 40, "drift")
    sound_drift = soundness.check(drift_model, drift, 0.25, 3000, 3, soundness.reference(drift_model))
    monkeypatch.setattr(sb, "speed_bound", mutant)
    broken = soundness.check(model, history, 0.1, 3000, 1, soundness.reference(model))
    broken_drift = soundness.check(drift_model, drift, 0.25, 3000, 3, soundness.reference(drift_model))
    assert sound.escapes == 0 and sound_drift.escapes == 0
    assert broken.escapes + broken_drift.escapes >= 10, (broken, broken_drift)


@pytest.mark.parametrize("mutant", [_average_speed, _ninety_percent(sb.speed_bound)], ids=["average", "90pct"])
def test_the_runs_own_chunks_catch_a_too_tight_speed_bound(mutant, soundness, monkeypatch):
    # the first six random-world chunks of `occsim soundness`, tracked by the reference (whose
    # speed bound can be swapped): sound as written, escapes with the mutant
    chunks = [Chunk("random", i, 0) for i in range(6)]
    sound = SoundnessTally.total([run_chunk(c, tracker=soundness.reference) for c in chunks])
    monkeypatch.setattr(sb, "speed_bound", mutant)
    broken = SoundnessTally.total([run_chunk(c, tracker=soundness.reference) for c in chunks])
    assert sound.escapes == 0 and sound.hidden == broken.hidden >= 9_000, sound
    assert broken.escapes >= 5 and broken.speed_escapes >= 5, broken


def test_a_world_seen_whole_at_the_start_is_tried_by_vehicles_entering_it(random_world, soundness):
    # nothing is hidden at t = 0, so every vehicle of the fleet drives in from the source
    graph = random_world.spec({"A": (120.0, ["B"], []), "B": (80.0, [], ["A"])})
    all_seen = VisibleIntervals.from_mapping(graph, {"A": np.array([[0.0, 120.0]]), "B": np.array([[0.0, 80.0]])})
    near = VisibleIntervals.from_mapping(graph, {"A": np.array([[50.0, 90.0]])})
    model = soundness.model(graph, soundness.odd)
    t = soundness.check(model, [all_seen] + [near] * 30, 0.2, 2000, 5, soundness.kernel(model))
    assert t.escapes == 0 and t.hidden >= 500 and t.checks >= 5_000, t
