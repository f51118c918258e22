"""The numba kernels of the hidden set agree with their plain-Python references."""

import numpy as np

from occsim.hidden import kernels as K
from occsim.hidden.hidden_set import HiddenSet, VisibleIntervals


def same_state(A, B):
    assert A.shape == B.shape, (A[:4], B[:4])
    np.testing.assert_allclose(A[:K.T0], B[:K.T0], rtol=1e-10, atol=1e-10)
    for i in range(A.shape[1]):
        n = int(A[K.NANC, i])
        np.testing.assert_allclose(A[K.T0:K.T0 + n, i], B[K.T0:K.T0 + n, i], rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(A[K.A0:K.A0 + n, i], B[K.A0:K.A0 + n, i], rtol=1e-10, atol=1e-10)


def test_step_kernel_agrees_with_the_reference_tracker(random_world, soundness, reference):
    compared, with_anchors, full_anchor_sets = 0, 0, 0
    for seed in range(12):
        rng = np.random.default_rng(100 + seed)
        graph = random_world.ring() if seed == 11 else random_world.graph(rng)
        model = soundness.model(graph, soundness.odd)
        ref = reference(model)
        dt = (0.1, 0.25, 0.5)[seed % 3]
        for kind in ("chaos", "drift", "mask"):
            history = random_world.history(rng, graph, 30, kind)
            h = HiddenSet.initial(graph, history[0], 0.0, soundness.odd)
            r = ref.initial(history[0], 0.0)
            for k, vis in enumerate(history[1:], start=1):
                blind = k % 6 == 0  # propagation without observation (the FRS mode) too
                h = h.propagate(dt) if blind else h.step(dt, vis)
                r = ref.step(r, k * dt, dt, None if blind else vis)
                same_state(h.state, ref.to_state(r))
                compared += 1
                with_anchors += int(np.any(h.state[K.NANC] > 0))
                full_anchor_sets += int(np.any(h.state[K.NANC] == K.MAXA))
    assert compared == 12 * 3 * 29
    assert with_anchors > compared // 2 and full_anchor_sets > 20  # the anchor logic was exercised


def test_intervals_from_mask_agree_with_a_plain_loop():
    rng = np.random.default_rng(5)
    for _ in range(50):
        n_lanes = int(rng.integers(1, 6))
        lane = np.sort(rng.integers(0, n_lanes, int(rng.integers(0, 300))))
        s = np.concatenate([np.arange(np.sum(lane == j)) * 0.5 for j in range(n_lanes)])
        mask = rng.random(len(lane)) < rng.uniform(0.1, 0.9)
        got = VisibleIntervals.from_mask(lane, s, mask, n_lanes)
        for j in range(n_lanes):
            sj, mj = s[lane == j], mask[lane == j]
            runs, start = [], None
            for i in range(len(sj)):
                if mj[i] and start is None:
                    start = sj[i]
                if mj[i] and (i + 1 == len(sj) or not mj[i + 1]):
                    runs.append((start, sj[i]))
                    start = None
            np.testing.assert_array_equal(got.of_lane(j), np.array(runs).reshape(-1, 2))


def test_pack_intervals_sorts_and_fuses_like_sorted_union(random_world):
    rng = np.random.default_rng(6)
    graph = random_world.graph(rng)
    for _ in range(50):
        raw = {lid: np.sort(rng.uniform(-5, 80, (int(rng.integers(0, 6)), 2)), axis=1) for lid in graph.lane_ids}
        got = VisibleIntervals.from_mapping(graph, raw)
        for j, lid in enumerate(graph.lane_ids):
            fused = []
            for a, b in sorted(map(tuple, raw[lid])):
                if fused and a <= fused[-1][1]:
                    fused[-1][1] = max(fused[-1][1], b)
                else:
                    fused.append([a, b])
            np.testing.assert_array_equal(got.of_lane(j), np.array(fused).reshape(-1, 2))
