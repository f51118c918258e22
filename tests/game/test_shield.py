"""The shield of an observed vehicle, tried by simulation: a hidden car just ahead of a truck
may do anything the ODD allows except be overlapped by the truck's prediction, and a rollout
the danger test clears for it must never be touched."""

import numpy as np

from _game_fixtures import PathBank, bang_bang_strategies, context, random_strategies, simulate_pursuit
from occsim.game.danger import box_danger, rollout_danger, rollout_occupancy
from occsim.game.ego import EgoState
from occsim.game.manoeuvres import RolloutStatus
from occsim.game.observed import Observed

DT_SIM = 0.04
SWITCHES = np.array([0.3, 0.7, 1.2, 2.0, 3.0, 4.5, 6.5])
L_MIN = 3.0


def _cases(rng, ctx, n):
    """(ego, truck, pursuer rear, pursuer speed) with the pursuer somewhere in the 12 m ahead of
    the truck, the ego behind, beside or ahead of the truck, in either lane or between."""
    g = ctx.graph
    k = g.index("E0_0")
    for _ in range(n):
        l = float(rng.choice([0.0, 3.5, rng.uniform(0.3, 3.3)]))
        vl = float(rng.uniform(-1.2, 1.2)) if 0.3 < l < 3.2 else 0.0
        ego = EgoState(float(rng.uniform(100, 1500)), l, float(rng.uniform(6, 20)), vl)
        u = float(rng.choice([12.0, rng.uniform(0, 20)]))
        c = ego.s + float(rng.uniform(-25, 25))
        truck = Observed.on_lanes(g, ["truck"], [k], [c], [u], [12.0], [2.5])
        rear = c + 6.0 + float(rng.uniform(0, 12))
        yield ego, truck, k, rear, float(rng.uniform(0, ctx.lane_vmax[k])), c + 6.0, u


def test_rollouts_cleared_by_the_shield_survive_pursuers_that_respect_it():
    """On the overtaking built-ins' ODD (d_obs = 0.5, the paper's truck that holds its speed):
    there the shield decides most, the ego merging back behind or beside the truck. Under the
    default d_obs = 4 the truck's own braking interval keeps the ego further back and the
    shield rarely decides (too rarely for a 10 % wrong shield to show)."""
    rng = np.random.default_rng(31)
    ctx = context("overtake", d_obs=0.5)
    bank = PathBank(ctx, ctx.paths_of(ctx.graph.index("E0_0")))
    egos, mans, fronts, speeds, floors, speeds_u, ends, decided = [], [], [], [], [], [], [], []
    for ego, truck, k, rear, v, front, u in _cases(rng, ctx, 600):
        ro, _ = rollout_occupancy(ego, truck, ctx)
        safe = ~rollout_danger(ego, truck, ctx, k, [rear], [v], L_MIN)[:, 0]
        for m in np.nonzero(safe & (ro.status == RolloutStatus.FEASIBLE))[0]:
            decided.append(box_danger(ctx, int(m), k, rear, rear, v, v, L_MIN))
            man = ro.manoeuvres[m]
            egos.append(ego)
            mans.append(man)
            fronts.append(rear + L_MIN)
            speeds.append(v)
            floors.append(front)
            speeds_u.append(u)
            ends.append(man.t_omega + man.v_cap / 8.0 + 3.0)
    decided = np.array(decided)
    assert len(mans) > 600 and decided.sum() > 25, (len(mans), decided.sum())
    t = np.arange(int(np.ceil(max(ends) / DT_SIM))) * DT_SIM
    strategies = np.concatenate([bang_bang_strategies(t, ctx.odd.a_max, ctx.odd.d_max, SWITCHES),
                                 random_strategies(rng, 6, t, ctx.odd.a_max, ctx.odd.d_max)])
    n = len(mans)
    hit, possible = simulate_pursuit(ctx, egos, mans, bank, np.zeros(n, dtype=np.int64), np.array(fronts), np.array(speeds),
                           np.full(n, L_MIN), np.full(n, 1.8), np.repeat(strategies[None], n, axis=0),
                           np.full(n, float(ctx.lane_vmax[ctx.graph.index("E0_0")])), DT_SIM, np.array(ends),
                           floor=(np.array(floors), np.array(speeds_u)), with_possible=True)
    # a truck braking at most 0.5 m/s^2 rules out most braking pursuers ahead of it; enough
    # strategies respect it, also where the shield decides
    assert possible.mean() > 0.1 and possible[decided].sum() > 150, (possible.mean(), possible[decided].sum())
    assert not hit.any(), [(egos[i], mans[i]) for i in np.nonzero(hit.any(axis=1))[0][:3]]
    # the extremal admissible pursuers: each strategy held at the floor where it would fall
    # behind it (braking as hard as the truck behind allows); the shield's bound is exact there
    hug = simulate_pursuit(ctx, egos, mans, bank, np.zeros(n, dtype=np.int64), np.array(fronts), np.array(speeds),
                           np.full(n, L_MIN), np.full(n, 1.8), np.repeat(strategies[None], n, axis=0),
                           np.full(n, float(ctx.lane_vmax[ctx.graph.index("E0_0")])), DT_SIM, np.array(ends),
                           floor=(np.array(floors), np.array(speeds_u)), hug_floor=True)
    assert not hug.any(), [(egos[i], mans[i]) for i in np.nonzero(hug.any(axis=1))[0][:3]]


def test_the_overlap_cut_removes_only_rears_that_overlap_every_possible_truck_body():
    """``trim_box`` against brute force: a truck observed dt ago at (centre c, speed u) is now
    anywhere between braking at d_obs and keeping its speed; a pursuer rear r is impossible only
    if its body overlaps the truck's at every one of those positions. Every possible rear of
    the box must survive the cut, and the cut must take something (the wedge case)."""
    from occsim.game.kernels.reach import trim_box

    rng = np.random.default_rng(7)
    ctx = context("overtake")
    k = ctx.graph.index("E0_0")
    d_obs, plen, cut = ctx.odd.d_obs, L_MIN, 0
    for _ in range(400):
        c, u, L, dt = float(rng.uniform(100, 900)), float(rng.uniform(0, 20)), float(rng.choice([4.5, 12.0])), \
            float(rng.choice([0.0, 0.1, 0.5, 2.0]))
        truck = Observed.on_lanes(ctx.graph, ["truck"], [k], [c], [u], [L], [2.5], t=0.0)
        o = ctx.kernel_observed(truck, dt)
        lo, hi = sorted(rng.uniform(c - L - 5, c + L + 5, 2))
        tlo, thi = trim_box(o, k, lo, hi, plen, d_obs)
        # the truck's possible centres now: braking at d_obs for some part of dt, or not at all
        brake = np.linspace(0.0, d_obs, 41)
        tb = np.minimum(dt, np.where(brake > 0, u / np.maximum(brake, 1e-12), np.inf))
        centres = c + u * tb - 0.5 * brake * tb ** 2 + np.where(dt > tb, 0.0, 0.0)
        for r in np.linspace(lo, hi, 60):
            possible = np.any((r + plen <= centres - L / 2 + 1e-9) | (r >= centres + L / 2 - 1e-9))
            if possible:
                assert tlo - 1e-6 <= r <= thi + 1e-6, (c, u, L, dt, lo, hi, tlo, thi, r)
        cut += (tlo > lo + 1e-9) or (thi < hi - 1e-9)
    assert cut > 50
