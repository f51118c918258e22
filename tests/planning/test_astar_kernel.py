"""The compiled search (``planning/_astar_kernel.py``, the node checks of
``planning/_node_checks.py``) against the Python search it replaces (``astar._Search.run`` with
the planner's ``accept``): the same plan, bit for bit, and the same expansion and check
counts, on random searches over real networks and on whole episodes in SUMO."""

from functools import partial

import numpy as np
import pytest

from occsim.game.ego import EgoLimits, EgoState
from occsim.game.observed import Observed
from occsim.hidden.hidden_set import HiddenSet, VisibleIntervals
from occsim.odd import ODD
from occsim.perception.occluders import Occluders
from occsim.planning.astar import search
from occsim.planning.base import Observation
from occsim.planning.clearance import EdgeChecker, lane_penalties, leader_room, stop_line_room
from occsim.planning.compiled_search import CompiledSearch
from occsim.planning.plan import Plan
from occsim.planning.context import PlanningContext
from occsim.planning.naive import NaivePlanner
from occsim.road.lane_graph import lanes_of_interest
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.catalogue import networks_dir

NETS = {"overtake": ("overtake", ["E0"]), "junction": ("t_junction", ["S2J", "J2W"]),
        "highway": ("highway", ["A2D", "D2E"])}


def _context(name):
    folder, edges = NETS[name]
    net = load_network(networks_dir() / folder / f"{folder}.net.xml")
    route = build_route(net, edges)
    graph = lanes_of_interest(net, route)
    return PlanningContext.build(net, route, graph, odd=ODD(), limits=EgoLimits(), horizon_steps=10, step_s=0.5,
                                 statics=Occluders.empty(), terrain=None, sensor_height=1.6, sensor_range=200.0)


def _plan_rows(plan):
    if plan is None:
        return None
    return ([(st.s, st.l, st.v_lon, st.v_lat, st.t) for st in plan.states], plan.actions.tolist(), plan.complete)


@pytest.mark.parametrize("name", sorted(NETS))
def test_compiled_loop_returns_the_python_plan_exactly(name):
    ctx = _context(name)
    graph = ctx.graph
    rng = np.random.default_rng(11)
    length = float(ctx.route.length)
    kinds = {"complete": 0, "partial": 0, "none": 0}
    for trial in range(90):
        n = int(rng.integers(0, 5))
        lanes = rng.integers(0, len(graph), n)
        s_ego = float(rng.uniform(0.0, 0.8 * length))
        obs = Observed.on_lanes(graph, [f"v{i}" for i in range(n)], lanes,
                                np.minimum(rng.uniform(0, 1, n) * graph.length[lanes], graph.length[lanes]),
                                rng.uniform(0, 20, n), np.full(n, 4.5), np.full(n, 1.8))
        ego = EgoState(s=s_ego, l=float(rng.choice([0.0, 0.3, -0.3])), v_lon=float(rng.uniform(0, 20)),
                       v_lat=float(rng.choice([-0.5, 0.0, 0.5])), t=float(rng.uniform(0, 10)))
        hidden = HiddenSet.initial(graph, VisibleIntervals.nothing(graph), ego.t, ODD())
        stop_s = float(s_ego + rng.uniform(5, 60)) if rng.random() < 0.25 else np.inf
        view = Observation(t=ego.t, ego=ego, speed_limit=20.0, obstacles=obs, adversaries=(), hidden=hidden,
                           detected=obs, stop_s=stop_s)
        budget = int(rng.choice([2, 5, 12, 40, 600]))
        seeded = rng.random() < 0.5   # the planner's seeds, or none (the loop alone decides)
        got = {}
        for compiled in (False, True):
            if seeded:
                planner = NaivePlanner(ctx, max_expansions=budget, max_checks=budget, compiled=compiled)
                plan = planner._search(view)
                info = planner.last_info
            else:
                edges = EdgeChecker(ctx, view)
                res = search(ego, ctx.lattice, ctx.actions, ctx.speed_limit, ctx.limits.a_lon_max,
                             lambda p, c, a: (edges.clear(p.state, a, c), None), partial(lane_penalties, ctx),
                             max_expansions=budget, max_checks=4 * budget, tail_room=leader_room(ctx, view),
                             stop_line=stop_line_room(ctx),
                             compiled=CompiledSearch(ctx, view, edges.kernel_check()) if compiled else None)
                plan, info = Plan.from_search(res, ctx.lattice.step_s), res.info()
            got[compiled] = (_plan_rows(plan), info["nodes_expanded"], info["nodes_checked"])
        assert got[True] == got[False], (trial, budget, seeded)
        rows = got[True][0]
        kinds["none" if rows is None else "complete" if rows[2] else "partial"] += 1
    # the searches end every way a search can
    assert kinds["complete"] > 10 and kinds["partial"] > 5 and kinds["none"] > 0, kinds


@pytest.mark.parametrize("planner,scenario", [("naive", "junction_pass"), ("naive", "overtake_abort"),
                                              ("naive", "highway_merge_traffic"), ("hybrid", "summit_obstacle"),
                                              ("hybrid", "junction_yield"), ("hybrid", "overtake_complete"),
                                              ("hybrid", "urban_cross_traffic"), ("baseline", "summit_obstacle"),
                                              ("baseline", "junction_pass_traffic"), ("baseline", "highway_merge")])
def test_compiled_episode_is_the_python_one(planner, scenario, monkeypatch):
    """Whole episodes in SUMO, with the planner's checks compiled into the loop or in Python
    (for the hybrid: its hidden set per node, predicted field of view, follower flags and
    PlanSafe; for the baseline: the forward-reachable occupancy, braking escapes and the
    fail-safe ending in Ω): every trace column but the wall time is equal, and the search ran."""
    from occsim.episode.loop import run_episode
    from occsim.planning.hybrid import HybridPlanner
    from occsim.planning.registry import parse_kind
    from occsim.scenarios.loader import load_scenario

    from occsim.planning.baseline import BaselinePlanner

    cls = {"naive": NaivePlanner, "hybrid": HybridPlanner, "baseline": BaselinePlanner}[planner]
    sc = load_scenario(scenario, ("duration_s=12.0",))
    traces = {}
    init = cls.__init__
    for compiled in (False, True):
        monkeypatch.setattr(cls, "__init__",
                            lambda self, ctx, *a, _c=compiled, **k: init(self, ctx, *a, compiled=_c, **k))
        traces[compiled] = run_episode(sc, parse_kind(planner), seed=0).trace
    cols = [c for c in traces[False].columns if c != "plan_ms"]
    assert traces[True][cols].equals(traces[False][cols])
    assert traces[True]["nodes_expanded"].sum() > 100


def _observations(scenario, every=4):
    """Observations the hybrid planned from in a real episode (every ``every``-th replan)."""
    from occsim.episode.loop import run_episode
    from occsim.planning.hybrid import HybridPlanner
    from occsim.planning.registry import parse_kind
    from occsim.scenarios.loader import load_scenario

    seen, ctxs = [], []
    original = HybridPlanner.play_open_loop

    def record(self, obs):
        seen.append(obs)
        ctxs.append(self.ctx)
        return original(self, obs)

    HybridPlanner.play_open_loop = record
    try:
        run_episode(load_scenario(scenario, ("duration_s=16.0",)), parse_kind("hybrid"), seed=0)
    finally:
        HybridPlanner.play_open_loop = original
    return ctxs[0], seen[::every]


@pytest.mark.parametrize("planner,scenario", [("hybrid", "summit_obstacle"), ("hybrid", "overtake_complete"),
                                              ("baseline", "summit_obstacle"), ("baseline", "overtake_complete")])
def test_compiled_search_agrees_from_perturbed_states(planner, scenario):
    """From a hybrid episode's own observations with the ego moved (other speeds, lateral
    offsets across the lane, a few metres along), where the hidden set's follower flags were
    set for another pose: compiled and Python searches return the same plan and counts."""
    from dataclasses import replace

    from occsim.planning.baseline import BaselinePlanner
    from occsim.planning.hybrid import HybridPlanner

    cls = {"hybrid": HybridPlanner, "baseline": BaselinePlanner}[planner]

    ctx, observations = _observations(scenario)
    rng = np.random.default_rng(3)
    bound = found = worked = 0
    for obs in observations:
        bound += int(obs.hidden.as_arrays().bound.any())
        for _ in range(3):
            e = obs.ego
            ego = replace(e, s=e.s + float(rng.uniform(-3, 3)), l=float(rng.choice([e.l, 0.0, 0.6, -0.6, 2.0, 3.5])),
                          v_lon=float(rng.uniform(0, 20)), v_lat=float(rng.choice([0.0, 0.5, -0.5])))
            view = replace(obs, ego=ego)
            got = {}
            for compiled in (False, True):
                p = cls(ctx, max_checks=int(rng.choice([20, 100, 600])) if compiled is False else got["budget"],
                        compiled=compiled)
                got["budget"] = p.max_checks
                plan = p.play_open_loop(view)
                got[compiled] = (_plan_rows(plan), p.last_info["nodes_expanded"], p.last_info["nodes_checked"])
            assert got[True] == got[False]
            found += got[True][0] is not None
            worked += got[True][2] > 10
    # the searches did work and found plans; the hybrid's sets had follower flags set
    assert worked > 10 and found > 2 and (bound > 0 or scenario != "summit_obstacle")
