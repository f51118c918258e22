"""The danger kernel against its plain-Python reference, and the box test's meaning."""

import numpy as np

from _game_fixtures import context
from occsim.game.danger import Shield, box_danger, rollout_occupancy
from occsim.game.danger_reference import box_danger_reference
from occsim.game.ego import EgoState
from occsim.game.observed import Observed

L_MIN = 3.0


def _states(rng, scene, n):
    ctx = context(scene)
    for _ in range(n):
        if scene == "overtake":
            ego = EgoState(float(rng.uniform(100, 1500)), float(rng.choice([0.0, 3.5, 1.5])), float(rng.uniform(4, 20)),
                           float(rng.choice([0.0, -1.0, 1.0])))
            obs = Observed.on_lanes(ctx.graph, ["t"], [ctx.graph.index("E0_0")], [ego.s + rng.uniform(-20, 30)],
                                    [12.0], [12.0], [2.5]) if rng.random() < 0.5 else None
        else:
            ego = EgoState(float(rng.uniform(20, ctx.route.length - 60)), 0.0, float(rng.uniform(0, ctx.v_cap)))
            obs = None
        yield ctx, ego, obs


def _random_lane(rng, ctx, occ, m):
    """Mostly a lane the rollout touches (where the interesting cases are), else any."""
    touched = [k for k in range(len(ctx.graph)) if (occ.lo[m, k] <= occ.hi[m, k]).any()]
    if touched and rng.random() < 0.7:
        return int(rng.choice(touched))
    return int(rng.integers(len(ctx.graph)))


def _random_box(rng, ctx, k, occ, m):
    length = float(ctx.graph.length[k])
    hit = np.nonzero(occ.lo[m, k] <= occ.hi[m, k])[0]
    if len(hit) and rng.random() < 0.7:
        centre = float(occ.lo[m, k, rng.choice(hit)]) - rng.uniform(0, 60)
    else:
        centre = rng.uniform(-30, length)
    w = rng.choice([0.0, rng.uniform(0, 3), rng.uniform(0, 40)])
    v0 = rng.uniform(0, ctx.lane_vmax[k])
    dv = rng.choice([0.0, rng.uniform(0, ctx.lane_vmax[k] - v0)])
    return centre, centre + w, v0, v0 + dv


def _random_shield(rng, ctx, k, box):
    """Half the time an observed vehicle just behind the box (front up to 3 m behind its
    rearmost state, any legal speed), as the kernels' shield_of would find it."""
    if rng.random() < 0.5:
        return None
    return Shield(front=box[0] - float(rng.uniform(0, 3)), speed=float(rng.uniform(0, ctx.lane_vmax[k])),
                  lane_end=float(ctx.graph.length[k]))


def test_kernel_agrees_with_reference():
    """Same verdict on >= 3000 random (ego state, rollout, lane, box, shield, bound) cases in
    all scenes; the shield changes the verdict in some of them, and so does the follower flag
    (a third of the boxes are bound: docs/DESIGN.md §1.2, duty history). A bound box is tested
    as an unbound one by every rollout along which the ego is not certainly present in the
    box's own-direction lane at some step or in its final pose."""
    rng = np.random.default_rng(21)
    flags = np.random.default_rng(23)   # its own stream: the boxes drawn stay those of rng 21
    n = n_danger = n_shielded = n_bound_freed = n_bound_as_unbound = 0
    for scene in ("summit", "junction", "overtake"):
        for ctx, ego, obs in _states(rng, scene, 30):
            ro, occ = rollout_occupancy(ego, obs, ctx)
            for m in np.nonzero(ro.feasible)[0]:
                for _ in range(25):
                    k = _random_lane(rng, ctx, occ, m)
                    box = _random_box(rng, ctx, k, occ, m)
                    shield = _random_shield(rng, ctx, k, box)
                    bound = bool(flags.random() < 1 / 3)
                    fast = box_danger(ctx, m, k, *box, L_MIN, shield, bound)
                    ref = box_danger_reference(ctx, occ, m, k, *box, L_MIN, shield, bound)
                    assert fast == ref, (scene, ego, m, k, box, shield, bound)
                    n += 1
                    n_danger += fast
                    if shield is not None and not fast:
                        n_shielded += box_danger(ctx, m, k, *box, L_MIN)
                    if bound and not fast:
                        n_bound_freed += box_danger(ctx, m, k, *box, L_MIN, shield)
                    held = ctx.lane_slot[k] >= 0 and bool(occ.present[m, k, :int(occ.n_steps[m])].all())
                    if bound and not held:
                        assert fast == box_danger(ctx, m, k, *box, L_MIN, shield), (scene, ego, m, k, box)
                        n_bound_as_unbound += 1
    assert n >= 3000 and n_danger >= 150 and n - n_danger >= 150, n_danger
    assert n_shielded >= 5, n_shielded  # (tests/game/test_shield.py samples where it matters)
    assert n_bound_freed >= 20 and n_bound_as_unbound >= 200, (n_bound_freed, n_bound_as_unbound)


def test_box_is_dangerous_when_any_state_inside_is():
    """A box's verdict covers its states: if a point state inside is dangerous, so is the box;
    and splitting never turns a safe box dangerous."""
    rng = np.random.default_rng(22)
    n_boxes = 0
    for scene in ("summit", "junction", "overtake"):
        for ctx, ego, obs in _states(rng, scene, 15):
            ro, occ = rollout_occupancy(ego, obs, ctx)
            for m in np.nonzero(ro.feasible)[0]:
                for _ in range(10):
                    k = _random_lane(rng, ctx, occ, m)
                    p0, p1, v0, v1 = _random_box(rng, ctx, k, occ, m)
                    shield = _random_shield(rng, ctx, k, (p0, p1, v0, v1))
                    whole = box_danger(ctx, m, k, p0, p1, v0, v1, L_MIN, shield)
                    pts = [(rng.uniform(p0, p1), rng.uniform(v0, v1)) for _ in range(12)] + [(p0, v0), (p1, v1)]
                    if any(box_danger(ctx, m, k, p, p, v, v, L_MIN, shield) for p, v in pts):
                        assert whole
                    if not whole:
                        pm, vm = 0.5 * (p0 + p1), 0.5 * (v0 + v1)
                        for sub in ((p0, pm, v0, vm), (pm, p1, vm, v1), (p0, p1, v0, vm)):
                            assert not box_danger(ctx, m, k, *sub, L_MIN, shield)
                    n_boxes += 1
    assert n_boxes > 500
