"""PlanSafe and PlayClosedLoop: soundness by simulation, genuine captures, and choices."""

import numpy as np
import pytest

from _game_fixtures import (PathBank, bang_bang_strategies, context, random_strategies, shadows,
                            simulate_pursuit)
from occsim.game.closed_loop import (_plan_safe_call, _shadow_arrays, closed_loop_verdicts, plan_safe,
                                     play_closed_loop)
from occsim.game.danger import Pursuer
from occsim.game.ego import EgoState
from occsim.game.manoeuvres import Longitudinal
from occsim.game.observed import Observed
from occsim.hidden.shadows import ShadowArrays

DT_SIM = 0.04
SWITCHES = np.array([0.3, 0.7, 1.2, 2.0, 3.0, 4.5, 6.5])
N_RANDOM = 10


def _sample_pair(rng, scene, ctx):
    """A random ego state, observed vehicles and pursuer near the ego's way."""
    g = ctx.graph
    obs = None
    if scene == "summit":
        ego = EgoState(float(rng.uniform(40, 560)), 0.0, float(rng.uniform(0, 30)))
        if rng.random() < 0.5:
            k, sig = g.index("E0_0"), ego.s + rng.uniform(-120, 150)
        else:
            k, sig = g.index("-E0_0"), 658.32 - ego.s + rng.uniform(-250, 20)
    elif scene == "junction":
        ego = EgoState(float(rng.uniform(40, 150)), 0.0, float(rng.uniform(0, 15)))
        lane = str(rng.choice(["W2J_0", "E2J_0", ":J_5_0", ":J_0_0", "S2J_0", "J2W_0"],
                              p=[0.3, 0.3, 0.1, 0.1, 0.1, 0.1]))
        k = g.index(lane)
        length = float(g.length[k])
        if lane in ("W2J_0", "E2J_0"):
            sig = rng.uniform(length - 120, length - 3)
        elif lane == "S2J_0":
            sig = ego.s + rng.uniform(-80, 10)
        elif lane == "J2W_0":
            sig = ego.s - 107.42 + rng.uniform(-10, 60)
        else:
            sig = rng.uniform(0, length - 3)
    else:
        l = float(rng.choice([0.0, 3.5, 3.5, rng.uniform(0.3, 3.3)]))
        vl = float(rng.uniform(-1.2, 1.2)) if 0.3 < l < 3.2 else 0.0
        ego = EgoState(float(rng.uniform(100, 1700)), l, float(rng.uniform(6, 20)), vl)
        obs = Observed.on_lanes(g, ["truck"], [g.index("E0_0")], [ego.s + rng.uniform(-25, 25)], [12.0], [12.0], [2.5])
        if rng.random() < 0.75:
            k, sig = g.index("-E0_0"), 2000.0 - ego.s + rng.uniform(-300, 20)
        else:
            k, sig = g.index("E0_0"), ego.s + rng.uniform(-100, 150)
    length = float(rng.uniform(3.0, 5.0))
    sig = float(np.clip(sig, 0.0, float(g.length[k]) - length))
    v = float(rng.uniform(0, ctx.lane_vmax[k]))
    return ego, obs, Pursuer(lane=int(k), lane_s=sig + length / 2, length=length, speed=v)


def _campaign(scene, rng, n_safe=0, n_unsafe=0, max_pairs=20000):
    """Sample pairs until n_safe judged safe and n_unsafe judged unsafe (with some feasible
    manoeuvre) are collected: (context, safe pairs, unsafe pairs, pairs drawn); a pair is
    (ego, observed, pursuer, chosen manoeuvre, verdicts)."""
    ctx = context(scene)
    safe, unsafe, drawn = [], [], 0
    while (len(safe) < n_safe or len(unsafe) < n_unsafe) and drawn < max_pairs:
        ego, obs, p = _sample_pair(rng, scene, ctx)
        drawn += 1
        v = closed_loop_verdicts(ego, p, None, obs, ctx)
        if v.rollouts.feasible[v.choice] and v.escapes_pursuer[v.choice]:
            if len(safe) < n_safe:
                safe.append((ego, obs, p, v.manoeuvre, v))
        elif v.rollouts.feasible.any() and len(unsafe) < n_unsafe:
            unsafe.append((ego, obs, p, v.manoeuvre, v))
    return ctx, safe, unsafe, drawn


def _simulate(ctx, pairs, rng, strategies, chunk=900):
    """Run every pair's manoeuvre (index 3) against the strategies, each until 3 s after the
    ego has stopped; (N, S) collisions. Pairs go in chunks of similar duration."""
    ends = np.array([m.t_omega + m.v_cap / 8.0 + 3.0 for _, _, _, m, _ in pairs])
    order = np.argsort(ends)
    out = None
    for c in range(0, len(pairs), chunk):
        idx = order[c:c + chunk]
        hit = _simulate_chunk(ctx, [pairs[i] for i in idx], rng, strategies, float(ends[idx].max()))
        if out is None:
            out = np.zeros((len(pairs), hit.shape[1]), dtype=bool)
        out[idx] = hit
    return out


def _simulate_chunk(ctx, pairs, rng, strategies, t_end):
    all_paths, first = [], {}
    for k in range(len(ctx.graph)):
        first[k] = len(all_paths)
        all_paths += ctx.paths_of(k)
    bank = PathBank(ctx, all_paths)
    t = np.arange(int(np.ceil(t_end / DT_SIM))) * DT_SIM
    pid = np.zeros(len(pairs), dtype=np.int64)
    vcap = np.zeros(len(pairs))
    for i, (_, _, p, _, _) in enumerate(pairs):
        paths = ctx.paths_of(p.lane)
        q = int(rng.integers(len(paths)))
        pid[i] = first[p.lane] + q
        vcap[i] = max(max(ctx.lane_vmax[j] for j, _ in paths[q]), p.speed)
    accel = np.stack([strategies(rng, t) for _ in pairs])
    return simulate_pursuit(
        ctx, [e for e, _, _, _, _ in pairs], [m for _, _, _, m, _ in pairs], bank, pid,
        np.array([p.rear + p.length for _, _, p, _, _ in pairs]), np.array([p.speed for _, _, p, _, _ in pairs]),
        np.array([p.length for _, _, p, _, _ in pairs]), rng.uniform(1.8, 2.0, len(pairs)), accel, vcap,
        DT_SIM, np.full(len(pairs), t[-1]))


@pytest.mark.parametrize("scene", ["summit", "junction", "overtake"])
def test_safe_verdicts_survive_worst_case_and_random_pursuers(scene):
    """Soundness by simulation (3 x 3400 = 10,200 pairs judged safe): executing the chosen
    manoeuvre against the worst-case family (single-switch bang-bang pursuers, whose
    trajectories trace the boundary of the reachable set) and 10 random admissible strategies,
    under the follower rule, never collides (exact rectangle overlap every 0.04 s, until 3 s
    after the ego has stopped)."""
    rng = np.random.default_rng({"summit": 31, "junction": 32, "overtake": 33}[scene])
    ctx, safe, _, drawn = _campaign(scene, rng, n_safe=3400)
    assert len(safe) == 3400 and drawn < 1.6 * 3400
    a, d = ctx.odd.a_max, ctx.odd.d_max

    def strategies(r, t):
        return np.vstack([bang_bang_strategies(t, a, d, SWITCHES), random_strategies(r, N_RANDOM, t, a, d)])

    hit = _simulate(ctx, safe, rng, strategies)
    assert hit.shape[1] == 2 * len(SWITCHES) + 1 + N_RANDOM
    assert not hit.any(), [safe[i][:3] for i in np.nonzero(hit.any(axis=1))[0][:3]]


@pytest.mark.parametrize("scene", ["summit", "junction", "overtake"])
def test_unsafe_verdicts_include_genuine_captures(scene):
    """The check is not trivially strict: for pairs judged unsafe, a sizeable share are
    genuine captures, where every feasible manoeuvre of the family is caught by some
    single-switch bang-bang pursuer (switch times every 0.3 s)."""
    rng = np.random.default_rng({"summit": 41, "junction": 42, "overtake": 43}[scene])
    ctx, _, unsafe, _ = _campaign(scene, rng, n_unsafe=120)
    assert len(unsafe) == 120
    runs = [(ego, obs, p, v.rollouts.manoeuvres[m], i) for i, (ego, obs, p, _, v) in enumerate(unsafe)
            for m in np.nonzero(v.rollouts.feasible)[0]]
    a, d = ctx.odd.a_max, ctx.odd.d_max
    hit = _simulate(ctx, runs, rng, lambda r, t: bang_bang_strategies(t, a, d, np.arange(0.1, 8.0, 0.3)))
    caught = np.ones(len(unsafe), dtype=bool)
    for (_, _, _, _, i), h in zip(runs, hit.any(axis=1)):
        caught[i] &= h
    assert caught.sum() >= 30, caught.mean()


@pytest.mark.parametrize("scene,ego,rows,obs_s,expect", [
    ("summit", EgoState(150.0, 0.0, 25.0), [("E0_0", 340, 658, 30, False), ("-E0_0", 0, 318, 30, True)], None, True),
    ("summit", EgoState(300.0, 0.0, 25.0), [("E0_0", 322, 658, 30, False)], None, False),
    ("junction", EgoState(60.0, 0.0, 10.0), [("W2J_0", 0, 150, 15, True), ("E2J_0", 0, 150, 15, True)], None, True),
    ("junction", EgoState(88.0, 0.0, 12.0), [("W2J_0", 0, 120, 15, True), ("E2J_0", 0, 120, 15, True)], None, True),
    ("junction", EgoState(88.0, 0.0, 12.0), [("W2J_0", 0, 192.5, 15, True)], None, False),
    ("overtake", EgoState(300.0, 3.5, 12.0), [("-E0_0", 0, 1450, 20, True), ("E0_0", 325, 500, 20, False)], 318.0,
     True),
])
def test_plan_safe_means_each_hidden_state_is_answerable(scene, ego, rows, obs_s, expect):
    """PlanSafe true => every sampled pursuer state of every shadow, taken as a detected
    pursuer, has a manoeuvre that escapes it; PlanSafe false => some state has none (or the
    splitting budget ran out on a state no single rollout escapes)."""
    ctx = context(scene)
    sh = shadows(ctx, rows)
    obs = None if obs_s is None else Observed.on_lanes(ctx.graph, ["truck"], [ctx.graph.index("E0_0")], [obs_s],
                                                       [12.0], [12.0], [2.5])
    verdict = plan_safe(ego, sh, obs, ctx)
    assert verdict is expect
    rng = np.random.default_rng(51)
    missed = 0
    for i in range(len(sh)):
        for _ in range(60):
            rear = rng.uniform(sh.lo[i], sh.hi[i] - 3.0)
            p = Pursuer(lane=int(sh.lane[i]), lane_s=rear + 1.5, length=3.0, speed=float(rng.uniform(0, sh.v_hi[i])))
            v = closed_loop_verdicts(ego, p, None, obs, ctx)
            missed += not v.escapes_pursuer[v.choice]
    if verdict:
        assert missed == 0
    else:
        assert missed > 0       # unsafe because some hidden state has no answer at all


@pytest.mark.parametrize("scene", ["summit", "junction", "overtake"])
def test_plan_safe_answers_exactly_like_its_plain_algorithm(scene):
    """PlanSafe rolls out a manoeuvre and computes its occupancy only when a box is first
    tested against it, and answers False as soon as a corner of a box has no escape; on 500
    random states and shadow sets per scene its answers equal those of the plain algorithm
    (everything computed up front, every box bisected). Both answers occur, so the comparison
    can fail."""
    ctx = context(scene)
    rng = np.random.default_rng({"summit": 61, "junction": 62, "overtake": 63}[scene])
    answers = []
    for _ in range(500):
        ego, obs, p = _sample_pair(rng, scene, ctx)
        lanes, lo, hi, vhi, open_rear = [], [], [], [], []
        for _ in range(int(rng.integers(1, 4))):
            _, _, q = _sample_pair(rng, scene, ctx)
            a = max(q.rear - rng.uniform(0, 80), 0.0)
            lanes.append(q.lane)
            lo.append(a)
            hi.append(min(a + rng.uniform(3, 150), float(ctx.graph.length[q.lane])))
            vhi.append(float(rng.uniform(0, ctx.lane_vmax[q.lane])))
            open_rear.append(bool(rng.random() < 0.3))
        prepared = _shadow_arrays(ShadowArrays(lane=np.array(lanes, dtype=np.int64), lo=np.array(lo),
                                               hi=np.array(hi), v_hi=np.array(vhi), open_rear=np.array(open_rear)))
        ko = ctx.kernel_observed(obs, ego.t)
        lazy = _plan_safe_call(ctx, ko, prepared, ego)
        assert lazy == _plan_safe_call(ctx, ko, prepared, ego, reference=True), (ego, lanes, lo, hi, vhi, open_rear)
        answers.append(lazy)
    assert 0.1 < np.mean(answers) < 0.9


def test_plan_safe_verdicts_on_built_in_scenes():
    """The Theorem 1 check answers as the scenes require: on the summit at 25 m/s with the
    crest 190 m ahead, safe; committed inside the junction turn with cross traffic hidden
    all the way up to the junction, unsafe; with that traffic far, safe."""
    ctx = context("summit")
    assert plan_safe(EgoState(150.0, 0.0, 25.0), shadows(ctx, [("E0_0", 340, 658, 30, False)]), None, ctx)
    # a stopped vehicle may hide 20 m ahead: 25 m/s cannot stop in time
    assert not plan_safe(EgoState(300.0, 0.0, 25.0), shadows(ctx, [("E0_0", 322, 658, 30, False)]), None, ctx)
    ctx = context("junction")
    near = shadows(ctx, [("W2J_0", 0, 192.5, 15, True)])
    far = shadows(ctx, [("W2J_0", 0, 100, 15, True), ("E2J_0", 0, 100, 15, True)])
    assert not plan_safe(EgoState(88.0, 0.0, 12.0), near, None, ctx)
    assert plan_safe(EgoState(88.0, 0.0, 12.0), far, None, ctx)
    assert plan_safe(EgoState(60.0, 0.0, 10.0), near, None, ctx)   # can still stop before it


def test_play_closed_loop_escapes_and_prefers_progress():
    """Committed to the junction with a pursuer on W2J_0: when it is far, the most progress
    (full acceleration) is chosen; when it is close and fast, the choice escapes it."""
    ctx = context("junction")
    w = ctx.graph.index("W2J_0")
    ego = EgoState(88.0, 0.0, 12.0)
    far = closed_loop_verdicts(ego, Pursuer(lane=w, lane_s=60.0, length=4.5, speed=15.0), None, None, ctx)
    assert far.safe and far.manoeuvre.longitudinal is Longitudinal.MAX_ACCEL
    prog = far.rollouts.progress()
    assert prog[far.choice] == max(prog[m] for m in range(len(prog)) if far.rollouts.feasible[m])
    for lane_s in np.arange(150.0, 190.0, 2.0):
        v = closed_loop_verdicts(ego, Pursuer(lane=w, lane_s=lane_s, length=4.5, speed=15.0), None, None, ctx)
        escaping = [m for m in range(len(v.rollouts)) if v.rollouts.feasible[m] and v.escapes_pursuer[m]]
        if escaping:
            assert v.escapes_pursuer[v.choice]
            assert v.rollouts.progress()[v.choice] == max(v.rollouts.progress()[m] for m in escaping)
        assert play_closed_loop(ego, Pursuer(lane=w, lane_s=lane_s, length=4.5, speed=15.0), None, None, ctx) \
            == v.manoeuvre


def test_bench_reports_plansafe_time():
    from occsim.bench.danger import bench

    out = bench(quick=True)
    assert set(out) >= {"plansafe_us_per_call"}
    assert 0.0 < out["plansafe_us_per_call"] < 1e6
