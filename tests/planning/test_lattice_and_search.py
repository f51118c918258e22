"""Lattice kinematics, A* optimality and plan following, on synthetic problems."""

import itertools

import numpy as np
import pytest

from occsim.game.ego import EgoLimits, EgoState
from occsim.planning.astar import search
from occsim.planning.progress import max_progress, time_to_stop_at
from occsim.planning.seeds import constant_seeds, creep_seeds
from occsim.planning.base import integrate
from occsim.planning.lattice import LatticeSpec, edge_actions, expand, rollout_edge
from occsim.planning.plan import Plan, follow


def test_edge_actions_respect_the_box_and_the_friction_circle():
    acts = edge_actions(LatticeSpec(), EgoLimits())
    assert len(acts) > 20
    assert np.all(acts[:, 0] >= -8) and np.all(acts[:, 0] <= 4)
    assert np.all(np.hypot(acts[:, 0], acts[:, 1]) <= 8 + 1e-9)
    assert not any(np.allclose(a, [-8, 2]) for a in acts)


def test_edges_stay_on_the_quarter_metre_lattice_from_lattice_speeds():
    spec = LatticeSpec()
    st = EgoState(s=10.0, l=0.0, v_lon=12.0, v_lat=0.0)
    out = expand(st, edge_actions(spec, EgoLimits()), spec.step_s, v_cap=20.0)
    ok = out[:, 4] > 0
    np.testing.assert_allclose(np.mod(out[ok, 0] * 4, 1.0), 0.0, atol=1e-9)
    np.testing.assert_allclose(np.mod(out[ok, 1] * 4, 1.0), 0.0, atol=1e-9)


def test_braking_to_a_stop_within_an_edge_stops_there():
    st = EgoState(s=0.0, l=0.0, v_lon=2.0)
    out = expand(st, np.array([[-8.0, 0.0]]), 0.5, v_cap=20.0)
    assert out[0, 0] == pytest.approx(0.25) and out[0, 2] == 0.0
    pts = rollout_edge(st, -8.0, 0.0, 0.5, 0.1)
    assert pts[-1, 0] == pytest.approx(0.25) and np.all(np.diff(pts[:, 0]) >= -1e-12)
    assert integrate(st, -8.0, 0.0, 0.5).s == pytest.approx(0.25)


def test_rollout_edge_ends_where_the_edge_ends():
    st = EgoState(s=3.0, l=0.5, v_lon=10.0, v_lat=1.0)
    for a_lon, a_lat in [(4.0, -2.0), (-6.0, 2.0), (0.0, 0.0)]:
        end = expand(st, np.array([[a_lon, a_lat]]), 0.5, v_cap=30.0)[0]
        pts = rollout_edge(st, a_lon, a_lat, 0.5, 0.1)
        np.testing.assert_allclose(pts[-1], end[:4], atol=1e-12)


def _brute_force_best(root, spec, actions, cap, ok):
    best = np.inf
    for seq in itertools.product(range(len(actions)), repeat=spec.horizon_steps):
        st, cost, fine = root, 0.0, True
        for i in seq:
            row = expand(st, actions[i:i + 1], spec.step_s, cap)[0]
            if not row[4]:
                fine = False
                break
            nxt = EgoState(s=row[0], l=row[1], v_lon=row[2], v_lat=row[3], t=st.t + spec.step_s)
            if not ok(nxt):
                fine = False
                break
            cost += cap * spec.step_s - (nxt.s - st.s)
            st = nxt
        if fine:
            best = min(best, cost)
    return best


def test_astar_finds_the_brute_force_optimum_under_a_wall():
    # a wall at s = 30 that the ego may not pass before t = 1.5 s; no lateral motion
    spec = LatticeSpec(horizon_steps=4, a_lat=(0.0,))
    actions = edge_actions(spec, EgoLimits())
    root = EgoState(s=0.0, l=0.0, v_lon=10.0)
    ok = lambda st: not (st.s > 30.0 and st.t < 1.5 + 1e-9) and st.s <= 40.0
    res = search(root, spec, actions, lambda s: 20.0, 4.0, lambda p, c, a: (ok(c), None),
                 lambda s, l, al, at: np.zeros(len(s)), max_expansions=100000)
    assert res.complete
    cost = sum(20.0 * 0.5 - (b.state.s - a.state.s) for a, b in zip(res.nodes, res.nodes[1:]))
    assert cost == pytest.approx(_brute_force_best(root, spec, actions, 20.0, ok))
    assert all(ok(n.state) for n in res.nodes[1:])


def test_a_seed_plan_is_returned_when_the_search_has_no_budget():
    spec = LatticeSpec(horizon_steps=5)
    actions = edge_actions(spec, EgoLimits())
    root = EgoState(s=0.0, l=0.0, v_lon=10.0)
    res = search(root, spec, actions, lambda s: 20.0, 4.0, lambda p, c, a: (True, None), lambda s, l, al, at: np.zeros(len(s)),
                 max_expansions=0, seeds=constant_seeds(spec))
    assert res.complete and len(res.nodes) == 6
    assert all(n.action == (4.0, 0.0) for n in res.nodes[1:])   # the cheapest constant seed


def test_seeds_count_against_the_check_budget():
    # every seed fails at its last step: the seeds alone would take 7 x 5 checks
    spec = LatticeSpec(horizon_steps=5)
    actions = edge_actions(spec, EgoLimits())
    root = EgoState(s=0.0, l=0.0, v_lon=10.0)
    calls = []

    def accept(parent, child, a):
        calls.append(child)
        return parent.k + 1 < spec.horizon_steps, None

    res = search(root, spec, actions, lambda s: 20.0, 4.0, accept, lambda s, l, al, at: np.zeros(len(s)),
                 max_expansions=100000, max_checks=12, seeds=constant_seeds(spec))
    assert len(calls) == res.generated == 12 and not res.complete


@pytest.mark.parametrize("d, v0", [(0.75, 0.0), (3.0, 1.0), (10.0, 6.0), (80.0, 2.0), (0.2, 3.0)])
def test_time_to_stop_at_is_the_bang_bang_profile_that_ends_at_rest_on_the_line(d, v0):
    a, b, cap = 4.0, 8.0, 13.0
    t = time_to_stop_at(d, v0, cap, a, b)
    if v0 * v0 / (2 * b) >= d:
        assert t == pytest.approx(v0 / b)       # cannot stop in time: braking now
        return
    # a fine simulation of "accelerate (up to the cap), then brake at the last moment"
    dt, x, v, tt = 1e-4, 0.0, v0, 0.0
    while True:
        if v * v / (2 * b) >= d - x - 1e-12:
            tt += v / b
            break
        v1 = min(v + a * dt, cap)
        x += 0.5 * (v + v1) * dt
        v, tt = v1, tt + dt
    assert t == pytest.approx(tt, abs=2e-3)


def test_creep_seeds_stop_short_of_the_line_and_move_first():
    spec = LatticeSpec(horizon_steps=6)
    for v0, room in ((0.0, 2.75), (0.0, 7.5), (3.0, 5.0), (10.0, 30.0)):
        seeds = creep_seeds(EgoState(s=0.0, l=0.0, v_lon=v0), spec, room)
        assert len(seeds), (v0, room)
        for acts in seeds:
            assert all(a in spec.a_lon and at == 0.0 for a, at in acts)
            s, v = 0.0, v0
            for a, _ in acts:
                v1 = max(v + a * spec.step_s, 0.0)
                s, v = s + 0.5 * (v + v1) * spec.step_s, v1
            assert s + v * v / 4.0 <= room + 1e-9      # braking at 2 m/s^2 still ends before it
        if v0 == 0.0:
            assert any(acts[0][0] > 0 for acts in seeds)
    assert creep_seeds(EgoState(s=0.0, l=0.0, v_lon=0.0), spec, float("inf")).shape == (0, 6, 2)


def test_with_a_stop_line_the_search_creeps_up_to_it_instead_of_waiting():
    """From rest 3 m before a line it may not pass, plans that wait and then accelerate and
    plans that creep up to the line make the same progress once the tail is capped there;
    the time still needed to stand at the line decides, and the first action moves."""
    spec = LatticeSpec(horizon_steps=6, a_lat=(0.0,))
    actions = edge_actions(spec, EgoLimits())
    line = 3.0
    ok = lambda p, c, a: (c.s + c.v_lon ** 2 / 16.0 <= line + 1e-9, None)
    room = lambda st: line - st.s if st.s < line else float("inf")
    root = EgoState(s=0.0, l=0.0, v_lon=0.0)
    res = search(root, spec, actions, lambda s: 13.0, 4.0, ok, lambda s, l, al, at: 0.02 * np.abs(al),
                 max_expansions=100000, max_checks=100000, stop_line=room,
                 seeds=np.concatenate((constant_seeds(spec), creep_seeds(root, spec, line))))
    assert res.complete and res.nodes[1].state.s > 0.0
    assert line - 0.75 <= res.nodes[-1].state.s <= line and res.nodes[-1].state.v_lon <= 1.0


def test_max_progress_is_an_upper_bound_of_reachable_distance():
    for v0 in (0.0, 5.0, 19.0, 20.0):
        d = max_progress(v0, 20.0, 4.0, 3.0)
        st = EgoState(s=0.0, l=0.0, v_lon=v0)
        for _ in range(30):
            st = integrate(st, 4.0, 0.0, 0.1, v_cap=20.0)
        assert st.s == pytest.approx(d)


def test_following_a_plan_at_the_tick_reproduces_its_waypoints():
    st = EgoState(s=0.0, l=0.0, v_lon=8.0, v_lat=0.0, t=0.0)
    acts = np.array([[2.0, 2.0], [0.0, -2.0], [-4.0, 0.0]])
    states = [st]
    for a in acts:
        row = expand(states[-1], a[None], 0.5, 30.0)[0]
        states.append(EgoState(s=row[0], l=row[1], v_lon=row[2], v_lat=row[3], t=states[-1].t + 0.5))
    plan = Plan(states=tuple(states), actions=acts, step_s=0.5, complete=True)
    cur = st
    for k in range(15):
        cur, _, _ = follow(plan, cur, 0.1, 30.0)
        if (k + 1) % 5 == 0:
            w = states[(k + 1) // 5]
            assert (cur.s, cur.l, cur.v_lon, cur.v_lat) == pytest.approx((w.s, w.l, w.v_lon, w.v_lat), abs=1e-9)
    assert follow(plan, cur, 0.1, 30.0) is None


def test_one_action_expansion_is_the_vectorised_one():
    """The search's scalar per-child path and the vectorised expansion are one kinematics."""
    from occsim.planning.lattice import expand_one

    spec = LatticeSpec()
    acts = edge_actions(spec, EgoLimits())
    for st in (EgoState(10.0, 0.3, 0.0, 0.0), EgoState(10.0, -0.2, 1.5, 0.5), EgoState(50.0, 1.0, 14.0, -1.0)):
        rows = expand(st, acts, spec.step_s, 15.0)
        for row, (a, al) in zip(rows, acts):
            one = expand_one(st, float(a), float(al), spec.step_s, 15.0)
            assert one[:4] == pytest.approx(tuple(row[:4]), abs=1e-12) and one[4] == bool(row[4])


def test_lazy_checks_every_plan_node_passed_one_and_the_budget_caps_them():
    spec = LatticeSpec(horizon_steps=6)
    actions = edge_actions(spec, EgoLimits())
    root = EgoState(s=0.0, l=0.0, v_lon=10.0)
    passed, calls = set(), []

    def accept(parent, child, a):
        calls.append(child)
        ok = not (child.l > 0.2 and child.s > 12.0)   # a forbidden region beside the lane
        if ok:
            passed.add(id(child))
        return ok, None

    res = search(root, spec, actions, lambda s: 20.0, 4.0, accept, lambda s, l, al, at: 0.1 * np.abs(l),
                 max_expansions=100000)
    assert res.complete
    assert all(id(n.state) in passed for n in res.nodes[1:])
    assert res.generated == len(calls)
    # lazily, most generated children are never checked: far fewer checks than children
    assert len(calls) < res.expanded * len(actions) / 4
    capped = []
    search(root, spec, actions, lambda s: 20.0, 4.0, lambda p, c, a: (capped.append(c) or True, None),
           lambda s, l, al, at: np.zeros(len(s)), max_expansions=100000, max_checks=7)
    assert len(capped) == 7


def test_expansion_kernel_agrees_exactly_with_the_numpy_reference():
    from occsim.planning._search_kernels import SearchStep, expand_children
    from occsim.planning.progress import max_progress_many
    from occsim.planning.lattice import node_key

    spec = LatticeSpec()
    actions = edge_actions(spec, EgoLimits())
    rng = np.random.default_rng(7)
    step = SearchStep(actions, spec.step_s, spec.v_lat_max, 25.0, 4.0, spec.resolution_s, spec.resolution_l,
                      spec.resolution_v)
    for _ in range(300):
        st = EgoState(s=float(rng.uniform(0, 500)), l=float(rng.uniform(-2, 5)), v_lon=float(rng.uniform(0, 30)),
                      v_lat=float(rng.choice([0.0, 1.0, -2.0, rng.uniform(-2, 2)])), t=1.5)
        cap, remaining = float(rng.uniform(10, 30)), float(rng.choice([0.0, 2.5, 7.0]))
        ref = expand(st, actions, spec.step_s, cap)
        live = np.nonzero((ref[:, 4] > 0) & (np.abs(ref[:, 3]) <= spec.v_lat_max + 1e-9))[0]
        idx, X, cost, h, keys = expand_children(st.s, st.l, st.v_lon, st.v_lat, cap, remaining, step)
        assert idx.tolist() == live.tolist()
        assert np.array_equal(X, ref[live, :4])
        assert np.array_equal(cost, np.maximum(cap * spec.step_s - (ref[live, 0] - st.s), 0.0))
        assert np.array_equal(h, 25.0 * remaining - max_progress_many(ref[live, 2], 25.0, 4.0, remaining))
        assert keys.tolist() == [list(node_key(0, *row, spec)[1:]) for row in ref[live, :4].tolist()]
