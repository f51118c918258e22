"""The follower-flag kernel (``game/kernels/binding.py``) against its plain twin
(``follower_binding.bound_row_reference``): the same BOUND row, bit for bit, on random hidden
sets and ego poses of every scene, with and without an edge's intermediate poses."""

import numpy as np
import pytest

from _game_fixtures import context
from occsim.game.ego import EgoState
from occsim.game.follower_binding import bound_row, bound_row_reference
from occsim.hidden import kernels as K
from occsim.hidden.hidden_set import HiddenModel, HiddenSet
from occsim.planning.lattice import lat_step, lon_step

TICK = 0.1
N_BETWEEN = 4   # a 0.5 s planning edge


def _random_set(ctx, rng, ego_s):
    """Shadows on own-direction lanes mostly (the duty's), a few elsewhere, with fronts
    scattered around the ego's position, random speed bounds and flags."""
    graph = ctx.graph
    own = np.nonzero(ctx.lane_slot >= 0)[0]
    n = int(rng.integers(0, 7))
    S = np.zeros((K.NCOL, n))
    for i in range(n):
        k = int(rng.choice(own)) if rng.random() < 0.85 else int(rng.integers(0, len(graph)))
        length = float(graph.lanes[k].length)
        hi = float(np.clip(rng.uniform(0.0, length) if rng.random() < 0.5 else ego_s - rng.uniform(0.0, 60.0),
                           0.0, length))
        lo = max(0.0, hi - rng.uniform(0.0, 80.0))
        S[K.LANE, i], S[K.LO, i], S[K.HI, i] = k, lo, hi
        S[K.VHI, i] = rng.uniform(0.0, 35.0)
        S[K.BOUND, i] = K.BOUND_YES if rng.random() < 0.5 else K.BOUND_NO
    return HiddenSet(HiddenModel.of(graph, ctx.odd), 0.0, S)


def _edge_poses(start, a_lon, a_lat):
    out = []
    for q in range(1, N_BETWEEN + 1):
        s1, v1 = lon_step(start.s, start.v_lon, a_lon, q * TICK)
        l1, vl1 = lat_step(start.l, start.v_lat, a_lat, q * TICK)
        out.append((s1, l1, v1, vl1))
    return out


@pytest.mark.parametrize("scene", ["summit", "junction", "overtake", "ramp"])
def test_kernel_gives_the_reference_row_exactly(scene):
    ctx = context(scene)
    rng = np.random.default_rng(7)
    length = float(ctx.route.length)
    bound = changed_by_edge = 0
    for _ in range(1500):
        s = rng.uniform(0.0, length)
        start = EgoState(s=s, l=rng.normal(0.0, 0.6), v_lon=max(0.0, rng.uniform(-2.0, 30.0)),
                         v_lat=rng.normal(0.0, 0.5) if rng.random() < 0.5 else 0.0)
        a_lon, a_lat = float(rng.choice([-8.0, -4.0, -2.0, 0.0, 2.0, 4.0])), float(rng.choice([-1.0, 0.0, 1.0]))
        s1, v1 = lon_step(start.s, start.v_lon, a_lon, 5 * TICK)
        l1, vl1 = lat_step(start.l, start.v_lat, a_lat, 5 * TICK)
        end = EgoState(s=s1, l=l1, v_lon=v1, v_lat=vl1)
        hidden = _random_set(ctx, rng, end.s)
        poses = _edge_poses(start, a_lon, a_lat)
        fast = bound_row(hidden, end, ctx, (start, a_lon, a_lat, N_BETWEEN, TICK))
        ref = bound_row_reference(hidden, end, ctx, poses)
        assert fast.dtype == ref.dtype and fast.tobytes() == ref.tobytes(), (start, a_lon, a_lat)
        # without the edge (the tracker's update at a pose)
        assert bound_row(hidden, end, ctx).tobytes() == bound_row_reference(hidden, end, ctx).tobytes()
        bound += int((fast == K.BOUND_YES).sum())
        changed_by_edge += int(not np.array_equal(ref, bound_row_reference(hidden, end, ctx)))
    # the cases exercise the rule: flags set, and flags dropped by the edge's poses
    assert bound > 50
    if scene != "ramp":   # the ramp's random edges rarely leave a bound lane mid-edge
        assert changed_by_edge > 0


def test_kernel_drops_all_flags_when_followers_brake_harder_than_the_ego():
    """d_max above the ego's braking: the duty could not protect it, no shadow is bound."""
    from occsim.odd import ODD

    ctx = context("summit")
    hidden = HiddenSet(HiddenModel.of(ctx.graph, ODD(d_max=9.0)), 0.0, np.zeros((K.NCOL, 0)))
    S = np.zeros((K.NCOL, 1))
    S[K.LANE, 0], S[K.LO, 0], S[K.HI, 0], S[K.VHI, 0] = ctx.graph.index("E0_0"), 100.0, 200.0, 5.0
    ego = EgoState(s=300.0, l=0.0, v_lon=0.0, v_lat=0.0)
    strict = HiddenSet(HiddenModel.of(ctx.graph, ctx.odd), 0.0, S)
    hard = HiddenSet(hidden.model, 0.0, S)
    assert bound_row(strict, ego, ctx)[0] == K.BOUND_YES
    assert bound_row(hard, ego, ctx)[0] == K.BOUND_NO
    assert bound_row_reference(hard, ego, ctx)[0] == K.BOUND_NO
