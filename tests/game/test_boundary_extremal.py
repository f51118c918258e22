"""PlanSafe at its own boundary, tried by the extremal pursuer.

Random pursuer states are mostly far from the boundary of the danger zone, where a slightly
wrong bound changes nothing (a pursuer accelerating at 0.9 a_max inside PlanSafe once passed
the whole suite). Here every case is put on the boundary first: from a random ego state of a
built-in scene, the edge of one shadow that is nearest the ego's path (the front end of
crossing or oncoming traffic, the rear end of a car ahead, the front end of a follower) is
moved by bisection until PlanSafe only just accepts (within 2 cm). The extremal pursuer then
starts at that edge, at the shadow's speed bound (and at half of it, and at rest), as wide as
its lane (the danger test takes a pursuer's body as its lane's cross-section), and plays full
a_max towards the ego with braking at d_max switched on at every 0.1 s (the latest admissible
braking among them; single-switch bang-bang controls trace the boundary of the reachable set),
and the reverse, on every lane path it may take, under the follower rule
(``simulate_pursuit``: the most adversarial follower brakes only when it must). Every
manoeuvre the point test clears for that state, i.e. every one the closed loop may play
against it, is executed in closed form, with exact rectangle overlap every 0.02 s: never a
contact. Tightness is asserted as a count of cases in which the same pursuers started a given
distance further towards the ego do make contact; the distance measures the game's own slack
at its boundary in each scene (see the test). The check that every state of the accepted box
has an escape also fails when PlanSafe's box leaves out speeds the hidden set allows (a top
speed 5 % low). Errors smaller than the slack here are the closed-form cases' business
(``test_boundary_closed_form.py``; ``tools/mutate_bounds.py`` runs both against mutations)."""

from __future__ import annotations

import numpy as np
import pytest

from _game_fixtures import PathBank, context, shadows, simulate_pursuit
from occsim.game.closed_loop import plan_safe
from occsim.game.danger import rollout_danger
from occsim.game.ego import EgoState
from occsim.game.manoeuvres import RolloutStatus, roll_out
from occsim.game.observed import Observed

DT_SIM = 0.02
SWITCH_STEP = 0.1
TOL = 0.02          # bisection tolerance of the boundary [m]
NEAR = 1.0          # a near miss [m] (reported)


def _bisect(accepts, near_lo: float, near_hi: float) -> float | None:
    """The edge position e in [near_lo, near_hi] at which ``accepts(e)`` only just holds: it
    holds at near_lo (far from the ego) and fails at near_hi (closest); None when it holds
    everywhere or nowhere in the range (no boundary there)."""
    if not accepts(near_lo) or accepts(near_hi):
        return None
    a, b = near_lo, near_hi
    while abs(b - a) > TOL:
        m = 0.5 * (a + b)
        if accepts(m):
            a = m
        else:
            b = m
    return a


def _boundary_cases(scene: str, rng, n: int):
    """n boundary cases: (ego, observed, shadow rows at the boundary, lane, pursuer rear
    states [m], their speeds [m/s], +1 when the near edge is the front end (the pursuer comes
    towards the ego along its lane) or -1 when it is the rear end (a car ahead of the ego))."""
    ctx = context(scene)
    g = ctx.graph
    plen = ctx.odd.l_min
    out, tries = [], 0
    while len(out) < n and tries < 40 * n:
        tries += 1
        obs = None
        if scene == "junction":
            if rng.random() < 0.5:
                ego = EgoState(float(rng.uniform(80, 100)), 0.0, float(rng.uniform(0, 15)))
            else:
                # slow inside the junction, past the creep line: committed to a long crossing,
                # the longest exposure to a car that is still accelerating
                ego = EgoState(float(rng.uniform(93, 100)), 0.0, float(rng.uniform(0, 2)))
            lane = str(rng.choice(["W2J_0", "E2J_0"]))
            k = g.index(lane)
            length = float(g.length[k])
            vh = float(ctx.lane_vmax[k]) if rng.random() < 0.3 else float(rng.uniform(0, ctx.lane_vmax[k]))
            span = float(rng.uniform(20, 120))
            # the front end hi comes towards the junction
            rows = lambda e: [(lane, max(0.0, e - span), e, vh, False)]
            e = _bisect(lambda e: plan_safe(ego, shadows(ctx, rows(e)), None, ctx), 2 * plen, length)
            rears, speeds = ([e - plen] * 3, [vh, 0.5 * vh, 0.0]) if e is not None else ([], [])
        elif scene == "overtake":
            l = float(rng.choice([3.5, rng.uniform(1.5, 3.5)]))
            vl = float(rng.uniform(-1.2, 0.0)) if l < 3.4 else 0.0
            ego = EgoState(float(rng.uniform(200, 1600)), l, float(rng.uniform(6, 20)), vl)
            if rng.random() < 0.6:
                obs = Observed.on_lanes(g, ["truck"], [g.index("E0_0")], [ego.s + float(rng.uniform(-20, 10))],
                                        [12.0], [12.0], [2.5])
            lane = "-E0_0"
            k = g.index(lane)
            vh = 20.0 if rng.random() < 0.3 else float(rng.uniform(0, 20))
            span = float(rng.uniform(30, 200))
            # the oncoming lane runs against the route: its front end hi = 2000 - route s
            rows = lambda e: [(lane, max(0.0, e - span), e, vh, False)]
            e = _bisect(lambda e: plan_safe(ego, shadows(ctx, rows(e)), obs, ctx), 2 * plen, 2000.0 - ego.s)
            rears, speeds = ([e - plen] * 3, [vh, 0.5 * vh, 0.0]) if e is not None else ([], [])
        elif scene == "ramp":
            # just past the joints of the ramp's first run of lanes (gneE15 ends at 231.1 m,
            # gneE17 at 256.1 m), with a follower hidden on gneE15: bound across the joint; or
            # fast enough before the merge into gneE18 (264.9 m) to escape past it, where the
            # run ends and the follower enters gneE18 unbound
            if rng.random() < 0.6:
                ego = EgoState(float(rng.uniform(226, 252)), 0.0, float(rng.uniform(0, 13.89)))
            else:
                ego = EgoState(float(rng.uniform(240, 253)), 0.0, float(rng.uniform(8, 13.89)))
            lane = "gneE15_0"
            k = g.index(lane)
            vh = 13.89 if rng.random() < 0.3 else float(rng.uniform(0, 13.89))
            rows = lambda e: [(lane, max(0.0, e - 80.0), e, vh, False)]
            e = _bisect(lambda e: plan_safe(ego, shadows(ctx, rows(e)), None, ctx), plen + 0.1,
                        min(float(g.length[k]), ego.s - ctx.limits.length / 2))
            rears, speeds = ([e - plen] * 3, [vh, 0.5 * vh, 0.0]) if e is not None else ([], [])
        else:
            ego = EgoState(float(rng.uniform(40, 560)), 0.0, float(rng.uniform(3, 30)))
            lane = "E0_0"
            k = g.index(lane)
            vh = 30.0 if rng.random() < 0.3 else float(rng.uniform(0, 30))
            if rng.random() < 0.6:
                # a car ahead beyond the crest: its rear end lo is nearest the ego
                rows = lambda e: [(lane, -e, 658.0, vh, False)]
                e = _bisect(lambda e: plan_safe(ego, shadows(ctx, rows(e)), None, ctx), -658.0 + plen,
                            -(ego.s + ctx.limits.length / 2))
                rears, speeds = ([-e] * 3, [0.0, 0.5 * vh, vh]) if e is not None else ([], [])
            else:
                # a follower hidden behind: its front end hi is nearest the ego
                rows = lambda e: [(lane, max(0.0, e - 80.0), e, vh, False)]
                e = _bisect(lambda e: plan_safe(ego, shadows(ctx, rows(e)), None, ctx), plen + 0.1,
                            ego.s - ctx.limits.length / 2)
                rears, speeds = ([e - plen] * 3, [vh, 0.5 * vh, 0.0]) if e is not None else ([], [])
        if e is None:
            continue
        towards = -1.0 if scene == "summit" and rows(e)[0][2] == 658.0 else 1.0
        out.append((ego, obs, rows(e), k, np.array(rears, float), np.array(speeds, float), towards))
    return ctx, out, tries


def _extremal_runs(scene: str, seed: int, n: int, shifts=(0.0,)):
    """Simulate every boundary case's extremal pursuers against every manoeuvre the point test
    clears for them, started at the boundary and moved ``shifts`` metres further towards the
    ego along their path: (context, cases, per case the closest approach at shift 0 [m], per
    shift the cases with a collision, pairs run, cases drawn, details)."""
    rng = np.random.default_rng(seed)
    ctx, cases, tries = _boundary_cases(scene, rng, n)
    plen = ctx.odd.l_min
    all_paths, first = [], {}
    for k in range(len(ctx.graph)):
        first[k] = len(all_paths)
        all_paths += ctx.paths_of(k)
    bank = PathBank(ctx, all_paths)
    # the danger test takes the pursuer's body as its lane's whole cross-section: the widest
    # pursuer it models is as wide as the lane
    width = float(min(ctx.graph.lanes[c[3]].width for c in cases)) - 0.01
    egos, mans, pid, fronts, speeds, ends, case_of, sign = [], [], [], [], [], [], [], []
    uncleared = 0
    for c, (ego, obs, rows, k, rears, vs, towards) in enumerate(cases):
        r = roll_out(ego, obs, ctx)
        danger = rollout_danger(ego, obs, ctx, k, rears, vs, plen)
        feasible = r.status == RolloutStatus.FEASIBLE
        for p in range(len(rears)):
            clear = np.nonzero(feasible & ~danger[:, p])[0]
            uncleared += len(clear) == 0
            for m in clear:
                man = r.manoeuvres[m]
                for q in range(len(ctx.paths_of(k))):
                    egos.append(ego)
                    mans.append(man)
                    pid.append(first[k] + q)
                    fronts.append(rears[p] + plen)
                    speeds.append(vs[p])
                    ends.append(man.t_omega + man.v_cap / 8.0 + 3.0)
                    case_of.append(c)
                    sign.append(towards)
    # PlanSafe accepted, so every state of the box, corners included, has an escape
    assert uncleared == 0
    n_pairs = len(mans)
    t_end = float(max(ends))
    t = np.arange(int(np.ceil(t_end / DT_SIM))) * DT_SIM
    a, d = ctx.odd.a_max, ctx.odd.d_max
    sw = np.arange(SWITCH_STEP, t_end, SWITCH_STEP)
    strat = np.array([np.where(t < ts, a, -d) for ts in sw] + [np.full_like(t, a)]
                     + [np.where(t < ts, -d, a) for ts in sw] + [np.zeros_like(t)])
    vcap = np.array([max(max(ctx.lane_vmax[j] for j, _ in all_paths[i]), v) for i, v in zip(pid, speeds)])
    case_of = np.array(case_of)
    order = np.argsort(ends)
    hit_case, closest, detail = {}, np.full(len(cases), np.inf), None
    for shift in shifts:
        hit = np.zeros((n_pairs, len(strat)), dtype=bool)
        gap = np.zeros((n_pairs, len(strat)))
        start = np.array(fronts) + shift * np.array(sign)
        for c0 in range(0, n_pairs, 400):
            idx = order[c0:c0 + 400]
            tc = t[t <= max(ends[i] for i in idx) + DT_SIM]
            h, gp = simulate_pursuit(ctx, [egos[i] for i in idx], [mans[i] for i in idx], bank, np.array(pid)[idx],
                                     start[idx], np.array(speeds)[idx], np.full(len(idx), plen),
                                     np.full(len(idx), width), np.repeat(strat[None, :, :len(tc)], len(idx), axis=0),
                                     vcap[idx], DT_SIM, np.array(ends)[idx], gap_within=3.0)
            hit[idx], gap[idx] = h, gp
        hc = np.zeros(len(cases), dtype=bool)
        np.logical_or.at(hc, case_of, hit.any(axis=1))
        hit_case[shift] = hc
        if shift == 0.0:
            np.minimum.at(closest, case_of, gap.min(axis=1))
            detail = dict(case=case_of, speed=np.array(speeds), gap=gap, hit=hit, mans=mans,
                          strat_switch=np.concatenate([sw, [np.inf], -sw, [0.0]]))
    return ctx, cases, closest, hit_case, n_pairs, tries, detail


# per scene: how much closer a real capture must be (the game's own slack there, measured) and
# how many of the cases must show one that close
@pytest.mark.parametrize("scene,seed,n,closer,min_tight", [("junction", 1, 25, 2.5, 7), ("overtake", 2, 25, 8.0, 7),
                                                           ("summit", 3, 25, 0.5, 9), ("ramp", 4, 20, 2.0, 7)])
def test_extremal_pursuers_never_catch_what_plan_safe_accepts_at_its_boundary(scene, seed, n, closer, min_tight):
    """No extremal pursuer from the boundary catches a manoeuvre cleared for it, and the
    boundary is tight: in at least ``min_tight`` of the cases the same pursuers started
    ``closer`` metres further towards the ego along their path (just outside the hidden set) do
    catch one. That distance is the game's own slack at the boundary: about nothing where the
    ego's answer is to stop behind a standing car (summit: braking to rest is exact in the
    steps, the tables add 0.5 m), and one 0.1 s step of the danger test's reach (the pursuer's
    front is taken at the step's end against the ego's occupancy over the whole step) plus
    the tables' inflation where the ego drives clear (junction: a 15 m/s car; overtaking: the
    ego's and the oncoming car's closing speed). A bound that moves the boundary by more than
    that towards the ego fails here; a smaller error is for the closed-form cases
    (``test_boundary_closed_form.py``), built where the step slack is small."""
    ctx, cases, closest, hit, n_pairs, tries, _ = _extremal_runs(scene, seed, n, shifts=(0.0, closer))
    print(f"{scene}: {len(cases)} boundary cases of {tries} drawn, {n_pairs} pursuer x manoeuvre x path pairs; "
          f"caught from {closer} m closer: {hit[closer].sum()}; closest approach from the boundary [m]: "
          f"min {closest.min():.2f}, median {np.median(closest):.2f}, < {NEAR} m in {(closest < NEAR).sum()}")
    assert len(cases) == n
    assert not hit[0.0].any(), [cases[i][:3] for i in np.nonzero(hit[0.0])[0][:3]]
    assert hit[closer].sum() >= min_tight, hit[closer].sum()


def test_the_simulators_gap_is_the_exact_distance_between_footprints():
    """``rects_gap`` (the closest approach reported above) against shapely on random pairs of
    rotated rectangles: equal to 1e-9 m, 0 exactly where they overlap, and both cases occur."""
    import shapely

    from _game_fixtures import corners, rects_gap, rects_overlap

    rng = np.random.default_rng(5)
    n = 400
    A = corners(rng.uniform(-5, 5, n), rng.uniform(-5, 5, n), rng.uniform(-3, 3, n), 4.5, 1.8)
    B = corners(rng.uniform(-5, 5, n), rng.uniform(-5, 5, n), rng.uniform(-3, 3, n), rng.uniform(3, 12, n), 2.0)
    gap = rects_gap(A, B)
    ref = np.array([shapely.Polygon(a).distance(shapely.Polygon(b)) for a, b in zip(A, B)])
    assert np.abs(gap - ref).max() < 1e-9
    assert np.array_equal(gap == 0.0, rects_overlap(A, B))
    assert 50 < (gap == 0.0).sum() < n - 50
