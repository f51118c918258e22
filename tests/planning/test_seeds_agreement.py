"""The numba seed families (``planning.seeds``) and the search's seed stage
(``astar._Search.seed_plans`` / ``seed_incumbent``) against their plain-Python twins in
``planning.seeds_reference``: equal bit for bit (signed zeros included), on random ego states,
lattices, speed caps and previous plans, and on every built-in scenario's first state."""

from __future__ import annotations

import bisect
import math
from functools import partial

import numpy as np
import pytest

from occsim.game.ego import EgoLimits, EgoState
from occsim.planning import seeds as S
from occsim.planning import seeds_reference as R
from occsim.planning.astar import _Search
from occsim.planning.lattice import LatticeSpec, edge_actions

SPECS = (
    LatticeSpec(),
    LatticeSpec(horizon_steps=6),
    LatticeSpec(horizon_steps=15),
    LatticeSpec(a_lat=(0.0,)),                     # no lateral motion: no edge-out seeds
    LatticeSpec(step_s=0.4, a_lon=(-8.0, -4.0, -2.0, 0.0, 1.0, 3.0), a_lat=(-3.0, -1.0, 0.0, 1.0, 3.0),
                v_lat_max=1.5),
    LatticeSpec(a_lon=(-6.0, -3.0, 0.0, 3.0)),     # no -2 / -4: no creep seeds
)


def as_array(seqs: list, n: int) -> np.ndarray:
    """The reference's lists of (a_lon, a_lat) tuples as the (m, n, 2) array the search reads."""
    return np.array(seqs, dtype=np.float64).reshape(len(seqs), n, 2)


def same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal shape and bytes: a -0.0 for a 0.0 or one ulp anywhere is a difference."""
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def test_same_tells_signed_zeros_and_ulps_apart():
    x = np.zeros((1, 2, 2))
    y = x.copy()
    y[0, 1, 1] = -0.0
    z = x.copy()
    z[0, 0, 0] = np.nextafter(0.0, 1.0)
    assert same(x, x.copy()) and not same(x, y) and not same(x, z) and not same(x, x[:, :1])


class Caps:
    """A random piecewise-constant speed cap: the fast ``SpeedCaps`` and the reference's
    callable (``PlanningContext.speed_limit``'s bisect), over the same numbers."""

    def __init__(self, rng):
        k = int(rng.integers(1, 5))
        self.starts = np.concatenate(([0.0], np.cumsum(rng.uniform(5.0, 80.0, k - 1))))
        self.values = rng.choice([8.33, 13.9, 20.0, 27.8], k) if rng.random() < 0.6 else rng.uniform(4.0, 32.0, k)
        self.fast = S.SpeedCaps(self.starts.copy(), self.values.copy())
        self._s, self._v = self.starts.tolist(), self.values.tolist()

    def __call__(self, s: float) -> float:
        return self._v[min(max(bisect.bisect_right(self._s, s) - 1, 0), len(self._v) - 1)]

    def many(self, s: np.ndarray) -> np.ndarray:
        k = np.searchsorted(self.starts, s, side="right") - 1
        return self.values[np.minimum(np.maximum(k, 0), len(self.values) - 1)]


def random_case(rng):
    spec = SPECS[int(rng.integers(len(SPECS)))]
    caps = Caps(rng)
    s = float(rng.choice([0.0, rng.uniform(0.0, 250.0), caps.starts[-1] - 1e-9, caps.starts[-1] - 3.0]))
    cap = caps(s)
    a = float(rng.choice(spec.a_lon))
    v = float(rng.choice([0.0, cap, cap - 1e-12, cap + 1e-10, cap - 1e-8, cap + 1.5, max(cap + a * spec.step_s, 0.0),
                          rng.uniform(0.0, 35.0), 0.5, 1.0, 3.0]))
    l = float(rng.choice([0.0, 3.5, -3.5, 1.0000001, rng.uniform(-5.0, 5.0)]))
    vl = float(rng.choice([0.0, 0.0, 1e-7, -1e-7, 2e-6, rng.uniform(-2.0, 2.0), spec.v_lat_max, -spec.v_lat_max]))
    root = EgoState(s=s, l=l, v_lon=v, v_lat=vl, t=float(rng.choice([0.0, 3.7])))
    targets = [float(x) for x in rng.choice([0.0, 3.5, -3.5, 7.0, l + 0.5, rng.uniform(-6.0, 6.0)],
                                            int(rng.integers(0, 4)))]
    room = float(rng.choice([math.inf, 0.0, 0.3, rng.uniform(0.0, 60.0), 200.0]))
    previous = None
    if rng.random() < 0.6:
        k = int(rng.integers(1, spec.horizon_steps + 4))
        acts = spec.a_lon, spec.a_lat
        previous = [(float(rng.choice(acts[0])), float(rng.choice(acts[1]))) if rng.random() < 0.8
                    else (float(rng.uniform(-8, 4)), float(rng.uniform(-4, 4))) for _ in range(k)]
    return spec, caps, root, targets, room, previous


def families(spec, caps, root, targets, room, previous):
    """(name, fast array, reference lists) for every family."""
    others = [c for c in targets if abs(c - root.l) > 1.0]
    return (
        ("constant", S.constant_seeds(spec, previous), R.constant_seeds(spec, previous)),
        ("slow_then_go", S.slow_then_go_seeds(root, spec, caps.fast), R.slow_then_go_seeds(root, spec, caps)),
        ("creep", S.creep_seeds(root, spec, room), R.creep_seeds(root, spec, room)),
        ("lateral", S.lateral_seeds(root, spec, targets, (4.0, 0.0, -4.0), caps.fast),
         R.lateral_seeds(root, spec, targets, (4.0, 0.0, -4.0), caps)),
        ("edge_out", S.edge_out_seeds(root, spec, others, caps.fast), R.edge_out_seeds(root, spec, others, caps)),
    )


def test_every_seed_family_equals_its_reference_on_random_states():
    rng = np.random.default_rng(2021)
    rows = dict.fromkeys(("constant", "slow_then_go", "creep", "lateral", "edge_out"), 0)
    nonempty = dict.fromkeys(rows, 0)
    for trial in range(600):
        case = random_case(rng)
        n = case[0].horizon_steps
        for name, fast, ref in families(*case):
            assert same(fast, as_array(ref, n)), (trial, name, case)
            rows[name] += len(ref)
            nonempty[name] += len(ref) > 0
    # every family, including its gated cases, was exercised
    assert all(100 < nonempty[k] < 500 for k in ("creep", "edge_out")), nonempty
    assert nonempty["constant"] == nonempty["slow_then_go"] == 600 and nonempty["lateral"] > 400, nonempty
    assert sum(rows.values()) > 20000, rows


def random_search(rng, spec, caps, root, vectorised: bool, max_checks: int):
    """A search over ``spec`` with a random lane penalty, leader room and stop line, and an
    accept that records its calls and rejects a fixed pseudo-random part of the children."""
    calls = []
    band, every = rng.uniform(-1.0, 3.0), int(rng.integers(2, 6))
    line = float(rng.choice([math.inf, root.s + rng.uniform(5.0, 80.0)]))
    leader = root.s + float(rng.uniform(10.0, 200.0))

    def accept(parent, child, action):
        calls.append((parent.k, child.s, child.l, child.v_lon, child.v_lat, child.t, action))
        bad = child.l > band + 2.0 or int(abs(child.s) * 7.0) % (6 * every) == 0
        return not bad, ("payload", parent.k)

    def penalty(s, l, a_lon, a_lat):
        return 0.05 * np.abs(a_lat) + 0.02 * np.abs(a_lon) + 0.3 * (l > 1.0) + 0.05 * np.abs(l - 0.1 * np.sin(s))

    search = _Search(root, spec, edge_actions(spec, EgoLimits()), caps, 4.0, accept, penalty, None, 1000,
                     max_checks, lambda st: max(leader - st.s, 0.0) if abs(st.l) < 2.0 else math.inf,
                     caps.many if vectorised else None,
                     lambda st: line - st.s if st.s < line else math.inf)
    return search, calls


def plans_equal(fast, ref, seeds: np.ndarray) -> bool:
    """``seed_plans``' arrays against the reference's (cost, index, states, actions, edge
    costs) of every kept seed, in the same order, bit for bit."""
    totals, idx, X, cost = fast
    if len(ref) != len(idx):
        return False
    for (g, i, states, acts, costs), g1, i1 in zip(ref, totals, idx):
        if not (np.float64(g).tobytes() == np.float64(g1).tobytes() and i == i1 and same(states, X[i])
                and acts == [tuple(a) for a in seeds[i].tolist()] and same(np.array(costs), cost[i])):
            return False
    return True


def path_of(node):
    """A plan's nodes as bytes of their numbers (signed zeros count), actions and payloads."""
    if node is None:
        return None
    return [(n.k, np.array([n.state.s, n.state.l, n.state.v_lon, n.state.v_lat, n.state.t, n.g]).tobytes(),
             np.array(n.action).tobytes(), n.payload) for n in node.path()]


def test_seed_plans_and_the_incumbent_equal_the_reference_on_random_searches():
    rng = np.random.default_rng(77)
    found = budget_cut = 0
    for trial in range(300):
        spec, caps, root, targets, room, previous = random_case(rng)
        seeds = np.concatenate([f[1] for f in families(spec, caps, root, targets, room, previous)])
        lists = [[tuple(a) for a in q] for q in seeds.tolist()]
        vectorised = bool(rng.random() < 0.7)
        checks = int(rng.choice([3, 12, 100000]))
        state = rng.bit_generator.state
        fast, fast_calls = random_search(rng, spec, caps, root, vectorised, checks)
        rng.bit_generator.state = state
        ref, ref_calls = random_search(rng, spec, caps, root, vectorised, checks)
        assert plans_equal(fast.seed_plans(seeds), R.seed_plans_reference(ref, lists), seeds), trial
        fast.seed_incumbent(seeds)
        R.seed_incumbent_reference(ref, lists)
        assert fast_calls == ref_calls and fast.generated == ref.generated, trial
        assert path_of(fast.incumbent) == path_of(ref.incumbent) and fast.bound == ref.bound, trial
        found += fast.incumbent is not None
        budget_cut += fast.generated == checks
    assert 60 < found < 290 and budget_cut > 30, (found, budget_cut)


def test_seeds_as_an_array_and_as_lists_give_the_same_search():
    """The search reads lists of tuples (hand-made seeds) as it reads the arrays."""
    from occsim.planning.astar import search

    spec = LatticeSpec(horizon_steps=6)
    root = EgoState(s=0.0, l=0.0, v_lon=5.0)
    seeds = np.concatenate((S.constant_seeds(spec), S.lateral_seeds(root, spec, [3.5], (4.0, 0.0),
                                                                     S.SpeedCaps.uniform(13.0))))
    ok = lambda p, c, a: (c.l < 2.0 or c.s > 20.0, None)
    runs = [search(root, spec, edge_actions(spec, EgoLimits()), lambda s: 13.0, 4.0, ok,
                   lambda s, l, al, at: 0.1 * np.abs(l), max_expansions=0, seeds=q)
            for q in (seeds, [[tuple(a) for a in q] for q in seeds.tolist()], list(seeds) + [seeds[0, :3]])]
    first = [(n.state, n.action, n.g) for n in runs[0].nodes]
    assert first and runs[0].generated > 0
    for r in runs[1:]:
        assert [(n.state, n.action, n.g) for n in r.nodes] == first and r.generated == runs[0].generated


@pytest.fixture(scope="module")
def first_states():
    """(name, planning context, first observation) of every built-in scenario, from real
    SUMO runs of one tick."""
    from occsim.episode.loop import run_episode
    from occsim.scenarios.catalogue import builtin_names
    from occsim.scenarios.loader import load_scenario

    out = []
    for name in builtin_names():
        seen = []
        run_episode(load_scenario(name, ["duration_s=0.1"]), "naive", seed=0,
                    observer=lambda obs, ctx: seen.append((obs, ctx)) if not seen else None)
        out.append((name, seen[0][1], seen[0][0]))
    return out


def test_planning_seeds_equal_the_reference_on_every_builtin_first_state(first_states):
    from dataclasses import replace

    from occsim.planning.clearance import EdgeChecker, lane_penalties, leader_room, stop_line_room

    rng = np.random.default_rng(3)
    assert len(first_states) >= 20
    total = incumbents = 0
    for name, ctx, obs in first_states:
        spec, n = ctx.lattice, ctx.lattice.horizon_steps
        lo, hi = float(ctx.route.lane_start_s[0]), float(ctx.route.length)
        views = [obs]
        for _ in range(6):   # the same scene from other states along the route
            s = float(rng.uniform(lo, hi))
            v = float(rng.choice([0.0, ctx.speed_limit(s), ctx.speed_limit(s) + 0.5, rng.uniform(0.0, 25.0)]))
            ego = EgoState(s=s, l=float(rng.choice([0.0, 0.0, 3.2, -3.2, 1.7])), v_lon=v,
                           v_lat=float(rng.choice([0.0, 0.0, 1.0])), t=obs.t)
            views.append(replace(obs, ego=ego))
        for view in views:
            for previous in (None, [(2.0, 0.0), (0.0, 2.0), (-4.0, -2.0)]):
                for stg in (False, True):
                    fast = S.planning_seeds(ctx, view, previous, slow_then_go=stg)
                    ref = R.planning_seeds(ctx, view, previous, slow_then_go=stg)
                    assert same(fast, as_array(ref, n)), (name, view.ego, previous, stg)
                    total += len(ref)
            # the seed stage of the naive planner's search on this scene, checks included
            edges = EdgeChecker(ctx, replace(view, obstacles=view.detected, adversaries=()))
            runs = []
            for _ in range(2):
                calls = []

                def accept(parent, child, action, calls=calls):
                    calls.append((parent.k, child, action))
                    return edges.clear(parent.state, action, child), None

                runs.append((_Search(view.ego, spec, ctx.actions, ctx.speed_limit, ctx.limits.a_lon_max, accept,
                                     partial(lane_penalties, ctx), None, 600, 1500, leader_room(ctx, edges.obs),
                                     ctx.speed_limits, stop_line_room(ctx)), calls))
            seeds = S.planning_seeds(ctx, view, None, slow_then_go=True)
            lists = R.planning_seeds(ctx, view, None, slow_then_go=True)
            (fast, fast_calls), (ref, ref_calls) = runs
            assert plans_equal(fast.seed_plans(seeds), R.seed_plans_reference(ref, lists), seeds), (name, view.ego)
            fast.seed_incumbent(seeds)
            R.seed_incumbent_reference(ref, lists)
            assert fast_calls == ref_calls and path_of(fast.incumbent) == path_of(ref.incumbent), (name, view.ego)
            incumbents += fast.incumbent is not None
    assert total > 20 * 7 * 4 * 20 and incumbents > 20 * 7 // 2, (total, incumbents)


def test_a_tail_cost_is_never_below_zero_by_more_than_rounding():
    """What the lazy seed order rests on: a seed's cost without its tail is a lower bound of its
    cost, up to ``TAIL_SLACK``. Over random final states, caps, leader rooms and stop lines
    (ahead, at, behind, none) the tail cost is at least -1e-12 m, and zero where the plan
    ends at the cap with room ahead (the bound is tight)."""
    from occsim.planning.astar import TAIL_SLACK

    rng = np.random.default_rng(9)
    spec = LatticeSpec()
    lowest, zeros = math.inf, 0
    for _ in range(4000):
        cap = float(rng.uniform(3.0, 40.0))
        room = float(rng.choice([math.inf, rng.uniform(0.0, 200.0), 0.0]))
        line = float(rng.choice([math.inf, rng.uniform(-5.0, 300.0), 0.0]))
        root = EgoState(s=0.0, l=0.0, v_lon=cap)
        search = _Search(root, spec, edge_actions(spec, EgoLimits()), lambda s: cap, float(rng.choice([2.0, 4.0])),
                         None, None, None, 10, 10, lambda st: room, None,
                         (lambda st: line - st.s) if rng.random() < 0.5 else None)
        v = float(rng.choice([cap, cap - 1e-9, rng.uniform(0.0, cap), rng.uniform(cap, cap + 5.0), 0.0]))
        tail = search.tail_cost(EgoState(s=float(rng.uniform(0.0, 100.0)), l=0.0, v_lon=v, t=5.0))
        lowest = min(lowest, tail)
        zeros += tail == 0.0
    assert -1e-12 <= lowest and TAIL_SLACK > 1e3 * 1e-12 and zeros > 200, (lowest, zeros)
