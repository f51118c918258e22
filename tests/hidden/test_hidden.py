"""The hidden set's operations on small cases with known answers, its tightness, and its API."""

import numpy as np
import pytest

from occsim.hidden import kernels as K
from occsim.bench.hidden import builtin_scene
from occsim.hidden.hidden_set import HiddenModel, HiddenSet, VisibleIntervals, lane_speed_caps
from occsim.odd import ODD
from occsim.hidden.speed_bound import max_displacement, speed_bound

ODD0 = ODD()


def make(graph, t, rows):
    """A hidden set from rows (lane id, lo, hi, v_hi, open, [(t_k, a_k), ...])."""
    S = np.zeros((K.NCOL, len(rows)))
    for i, (lid, lo, hi, v, op, anchors) in enumerate(rows):
        S[:K.NANC, i] = graph.index(lid), lo, hi, v, float(op)
        S[K.NANC, i] = len(anchors)
        for m, (tk, ak) in enumerate(anchors):
            S[K.T0 + m, i], S[K.A0 + m, i] = tk, ak
    return HiddenSet(HiddenModel.of(graph, ODD0), t, S)


def rows(h):
    a = h.as_arrays()
    return [(h.model.graph.lane_ids[a.lane[i]], round(float(a.lo[i]), 9), round(float(a.hi[i]), 9),
             round(float(a.v_hi[i]), 9), bool(a.open_rear[i])) for i in range(len(h))]


def iv(*pairs):
    return np.array(pairs, dtype=float).reshape(-1, 2)


def test_initial_set_is_the_unseen_part_without_pieces_too_short_for_a_car(random_world):
    g = random_world.spec({"A": (100.0, [], [])})
    h = HiddenSet.initial(g, {"A": iv((10, 20), (30, 30), (50, 52.5), (55.5, 60))}, 0.0, ODD0)
    # the 3.0 m gap (52.5, 55.5) cannot hold a car of length >= 3 m; the single visible
    # sample at 30 splits the rest
    assert rows(h) == [("A", 0, 10, 12, True), ("A", 20, 30, 12, False), ("A", 30, 50, 12, False),
                       ("A", 60, 100, 12, False)]
    assert [h.anchors(k).tolist() for k in range(4)] == [[], [[0, 20]], [[0, 30]], [[0, 60]]]
    h2 = HiddenSet.initial(g, {"A": iv((0, 52.5), (55.51, 100))}, 0.0, ODD0)
    assert rows(h2) == [("A", 52.5, 55.51, 12, False)]
    assert HiddenSet.initial(g, {"A": iv((-5, 105))}, 0.0, ODD0).total_length() == 0.0


def test_short_pieces_count_together_across_lane_joints(random_world):
    g = random_world.spec({"P": (50.0, ["A"], []), "A": (10.0, [":J"], ["P"]), ":J": (2.0, ["B"], ["A"]),
                           "B": (10.0, [], [":J"])})
    seen = {"P": iv((0, 50)), "A": iv((0, 9))}
    # 1 m + 2 m + 1.5 m joined hold a car; 0.8 m + 2 m do not
    h = HiddenSet.initial(g, {**seen, "B": iv((1.5, 10))}, 0.0, ODD0)
    assert [r[:3] for r in rows(h)] == [("A", 9, 10), (":J", 0, 2), ("B", 0, 1.5)]
    h = HiddenSet.initial(g, {**seen, "A": iv((0, 9.2)), "B": iv((0, 10))}, 0.0, ODD0)
    assert len(h) == 0
    # at the graph's edges the outside continues the piece: a leaving car's rear, an entering car's front
    h = HiddenSet.initial(g, {"P": iv((1, 50)), "A": iv((0, 10)), ":J": iv((0, 2)), "B": iv((0, 9))}, 0.0, ODD0)
    assert rows(h) == [("P", 0, 1, 12, True), ("B", 9, 10, 12, False)]


def test_propagation_grows_the_front_by_the_reach_and_keeps_the_rear(random_world):
    g = random_world.spec({"P": (50.0, ["A"], []), "A": (200.0, [], ["P"])})
    h = make(g, 0.0, [("A", 50, 60, 5.0, False, [(-1.0, 40.0)]), ("A", 100, 110, 11.0, False, [])])
    h1 = h.propagate(1.0)
    assert h1.t == 1.0
    # P is a source: cars may have entered it at the cap
    assert rows(h1) == [("P", 0, 12, 12, True), ("A", 50, 67, 9, False), ("A", 100, 121.875, 12, False)]
    np.testing.assert_allclose(max_displacement(11.0, 1.0, 4.0, 12.0), 11.875)
    # 20 m of room over 2 s limits the speed to 20/2 + 4*2/2 = 14 m/s; growth limits it to 9
    assert h1.anchors(1).tolist() == [[-1.0, 40.0]]
    h2 = h.propagate(3.0)  # growth reaches the cap; ~47 m of room in 4 s would allow 19.7 m/s
    D, T = h2.as_arrays().hi[1] - 40 - 3, 4.0
    np.testing.assert_allclose(h2.as_arrays().v_hi[1], min(12.0, speed_bound(D, T, 4.0)))


def test_overflow_flows_into_every_successor_with_shifted_anchors(random_world):
    g = random_world.spec({"P": (50.0, ["A"], []), "A": (20.0, [":b", ":c"], ["P"]), ":b": (5.0, ["D"], ["A"]),
                           ":c": (30.0, [], ["A"]), "D": (30.0, [], [":b"])})
    h = make(g, 0.0, [("A", 10, 19, 10.0, False, [(0.0, 8.0)])]).propagate(1.0)
    # reach 19 + (10*0.5 + 4*0.5**2/2 + 12*0.5) = 30.5 (the cap 12 is hit after 0.5 s): A to
    # its end, all of :b, 5.5 m of D, 10.5 m of :c; on A, 9 m of room since t=0 allow 9 + 2 m/s
    assert [r[:4] for r in rows(h)] == [("P", 0, 12, 12), ("A", 10, 20, 11), (":b", 0, 5, 12),
                                        (":c", 0, 10.5, 12), ("D", 0, 5.5, 12)]
    assert [h.anchors(k).tolist() for k in range(1, 5)] == [[[0, 8]], [[0, -12]], [[0, -12]], [[0, -17]]]


def test_cars_enter_at_sources_while_unobserved(random_world):
    g = random_world.spec({"A": (100.0, ["B"], []), "B": (100.0, [], ["A"])})
    h = HiddenSet.initial(g, {"A": iv((0, 100)), "B": iv((0, 100))}, 0.0, ODD0)
    assert len(h) == 0
    h = h.propagate(0.5)
    assert rows(h) == [("A", 0, 6, 12, True)]
    h = h.observe({"A": iv((0, 0))})   # the very start seen: whoever is inside came in before
    assert rows(h) == [("A", 0, 6, 12, False)] and h.anchors(0).tolist() == [[0.5, 0.0]]
    h = h.propagate(0.5)
    assert rows(h) == [("A", 0, 12, 12, True)] and h.anchors(0).tolist() == []


def test_fused_shadows_keep_the_rearmost_known_positions(random_world):
    g = random_world.spec({"P": (50.0, ["A"], []), "A": (200.0, [], ["P"])})
    h = make(g, 2.0, [("A", 50, 60, 0.0, False, [(0.0, 40.0), (1.0, 45.0)]),
                      ("A", 60.5, 70, 12.0, False, [(0.0, 58.0), (0.5, 59.0), (1.5, 60.5)])])
    h = h.propagate(0.5)  # the rear shadow's front reaches the other
    assert [r[:3] for r in rows(h)][1:] == [("A", 50, 76)]
    # at t=0 both were behind 40, at 0.5 and 1.0 behind 40 and 45, at 1.5 behind 45
    assert h.anchors(1).tolist() == [[0.0, 40.0], [1.0, 45.0]]


def test_speed_bound_behind_a_short_occlusion_is_below_the_limit(random_world):
    for gap, limit in ((25.0, 15.0), (25.0, 20.0), (10.0, 15.0)):
        g, history = random_world.gap(gap, 61, limit)
        h = HiddenSet.initial(g, history[0], 0.0, ODD0)
        v = []
        for vis in history[1:]:
            h = h.step(0.1, vis)
            assert rows(h)[0][:3] == ("A", 100, 100 + gap)
            v.append(h.as_arrays().v_hi[0])
        t = 0.1 * np.arange(1, 61)
        np.testing.assert_allclose(v, np.minimum(limit, speed_bound(gap - 3.0, t, 4.0)), rtol=1e-9)
        assert v[-1] == pytest.approx(np.sqrt(2 * 4.0 * (gap - 3.0))) and v[-1] < limit - 1.5


def frs_contains(tracked: HiddenSet, frs: HiddenSet, tol=1e-9) -> bool:
    T, F = tracked.state, frs.state
    for i in range(T.shape[1]):
        cover = (F[K.LANE] == T[K.LANE, i]) & (F[K.LO] <= T[K.LO, i] + tol) & (F[K.HI] >= T[K.HI, i] - tol)
        if not cover.any() or T[K.VHI, i] > F[K.VHI, np.flatnonzero(cover)[0]] + tol:
            return False
    return True


def _worlds(random_world, seeds, ticks):
    """(graph, visibility history, dt): the three built-in scenes, then random worlds."""
    worlds = [(s.graph, s.visible, s.dt) for s in (builtin_scene(n, dt=0.5) for n in ("summit", "junction", "overtake"))]
    for i, seed in enumerate(seeds):
        rng = np.random.default_rng(seed)
        g = random_world.graph(rng)
        worlds.append((g, random_world.history(rng, g, ticks, ("chaos", "drift", "mask")[i % 3]), 0.25))
    return worlds


def test_tracked_set_is_never_larger_than_the_no_observation_frs(random_world):
    worlds = _worlds(random_world, range(200, 215), 40)
    ticks, strictly_smaller, lower_speed = 0, 0, 0
    for g, history, dt in worlds:
        h = frs = HiddenSet.initial(g, history[0], 0.0, ODD0)
        for vis in history[1:]:
            grown = frs.propagate(dt)
            assert grown.total_length() >= frs.total_length() - 1e-9  # the FRS only grows
            h, frs = h.step(dt, vis), grown
            assert frs_contains(h, frs)
            ticks += 1
            strictly_smaller += h.total_length() < frs.total_length() - 1.0
            lower_speed += np.any(h.as_arrays().v_hi < 0.99 * h.model.cap[h.as_arrays().lane])
    assert strictly_smaller > 0.9 * ticks and lower_speed > 0.3 * ticks


def test_hidden_length_shrinks_as_the_ego_edges_out():
    scene = builtin_scene("overtake", dt=0.5)
    lane = scene.graph.index("-E0_0")

    def oncoming_ahead(h, k):  # hidden oncoming lane within 190 m ahead of the ego
        x = 100.0 + 12.0 * 0.5 * k
        a = h.as_arrays()
        m = a.lane == lane
        return float(np.sum(np.clip(np.minimum(a.hi[m], 2000 - x) - np.maximum(a.lo[m], 2000 - x - 190), 0, None)))

    h = HiddenSet.initial(scene.graph, scene.visible[0], 0.0, ODD0)
    ahead, total = [oncoming_ahead(h, 0)], [h.total_length()]
    for k, vis in enumerate(scene.visible[1:], start=1):
        h = h.step(scene.dt, vis)
        ahead.append(oncoming_ahead(h, k))
        total.append(h.total_length())
    assert ahead[0] > 150.0 and ahead[6] == 0.0 and np.all(np.diff(ahead) <= 1e-9)
    assert total[-1] < total[0] - 500.0
    junction = builtin_scene("junction", dt=0.5)
    h = HiddenSet.initial(junction.graph, junction.visible[0], 0.0, ODD0)
    first = h.total_length()
    for vis in junction.visible[1:]:
        h = h.step(junction.dt, vis)
    assert h.total_length() < first - 40.0


def test_sets_are_immutable_and_copies_are_free(random_world):
    rng = np.random.default_rng(7)
    g = random_world.graph(rng)
    history = random_world.history(rng, g, 5, "drift")
    h = HiddenSet.initial(g, history[0], 0.0, ODD0)
    before = h.state.copy()
    c = h.copy()
    assert c.state is h.state and c.t == h.t and not h.state.flags.writeable
    a, b = h.step(0.5, history[1]), c.step(0.5, history[1])
    np.testing.assert_array_equal(a.state, b.state)
    np.testing.assert_array_equal(h.state, before)
    with pytest.raises(ValueError):
        h.state[1, 0] = 5.0


def test_arrays_reach_intervals_and_total_length(random_world):
    g = random_world.spec({"A": (100.0, ["B"], []), "B": (40.0, [], ["A"])})
    h = make(g, 0.0, [("A", 0, 10, 12.0, True, []), ("A", 50, 90, 3.0, False, [(0.0, 45.0)])])
    a = h.as_arrays()
    assert a.lane.dtype == np.int64 and a.open_rear.dtype == bool
    assert a.lane.tolist() == [0, 0] and a.open_rear.tolist() == [True, False]
    assert h.total_length() == 50.0
    assert h.reach_interval(1, 2.0) == (50.0, 90.0 + 3 * 2 + 0.5 * 4 * 4)
    lo, hi = h.reach_intervals(2.0)
    np.testing.assert_allclose(hi, [10 + 24, 104])
    np.testing.assert_allclose(lo, [0, 50])
    assert h.reach_interval(0, 0.0) == (0.0, 10.0)


def test_occupancy_polygons_are_the_lane_ribbons():
    scene = builtin_scene("junction", dt=0.5, duration=1.0)
    h = HiddenSet.initial(scene.graph, VisibleIntervals.nothing(scene.graph), 0.0, ODD0)
    polys = h.occupancy_polygons()
    assert len(polys) == len(h) == len(scene.graph)
    for poly, ln in zip(polys, scene.graph.lanes):
        assert poly.is_valid
        assert poly.area == pytest.approx(ln.length * ln.width, rel=0.02)


def test_internal_lanes_take_the_limit_of_the_roads_they_join():
    scene = builtin_scene("junction", dt=0.5, duration=1.0)
    g = scene.graph
    sumo = {lid: g.speed_limit[g.index(lid)] for lid in (":J_2_0", ":J_3_0")}
    assert sumo[":J_2_0"] < 7.0 and sumo[":J_3_0"] < 9.0  # SUMO's turning speeds
    np.testing.assert_allclose(lane_speed_caps(g, ODD0), 15.0)
    np.testing.assert_allclose(lane_speed_caps(g, ODD(v_tol=2.0)), 17.0)


def test_bad_input_fails_loudly(random_world):
    g = random_world.spec({"A": (100.0, [], [])})
    h = HiddenSet.initial(g, {}, 0.0, ODD0)
    for bad in (iv((5, 1)), iv((0, np.nan)), np.zeros((2, 3))):
        with pytest.raises(ValueError, match="visible intervals"):
            h.observe({"A": bad})
    with pytest.raises(ValueError, match="propagate first"):
        h.observe({}, t=1.0)
    with pytest.raises(ValueError, match=">= 0"):
        h.propagate(-0.1)
    other = random_world.spec({"A": (10.0, ["B"], []), "B": (10.0, [], ["A"])})
    with pytest.raises(ValueError, match="another lane graph"):
        h.observe(VisibleIntervals.nothing(other))


def test_observe_then_step_is_observe_then_step_exactly(random_world):
    worlds = _worlds(random_world, range(700, 706), 30)
    n = 0
    for g, history, dt in worlds:
        h = HiddenSet.initial(g, history[0], 0.0, ODD0)
        for now, nxt in zip(history[1:], history[2:]):
            fused = h.observe_then_step(now, dt, nxt)
            two = h.observe(now).step(dt, nxt)
            assert fused.t == two.t and np.array_equal(fused.state, two.state)
            h = h.step(dt, now)
            n += 1
    assert n > 100
