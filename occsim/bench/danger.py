"""Micro-benchmark of PlanSafe on the built-in scenes (``occsim bench``)."""

from __future__ import annotations

import time

import numpy as np

from occsim.game.closed_loop import plan_safe
from occsim.game.context import GameContext
from occsim.game.ego import EgoState
from occsim.game.observed import Observed
from occsim.hidden.shadows import ShadowArrays
from occsim.scenarios.catalogue import networks_dir


def _scenes():
    """(context, ego states, shadows, observed) of the three built-in scenes, with the hidden
    sets their occluders typically leave (crest, cross traffic behind the trucks, oncoming)."""
    from occsim.road.route import build_route
    from occsim.road.sumo_net import load_network

    out = []
    for name, edges, egos, rows, truck in (
        ("blind_summit", ["E0"], [EgoState(150.0, 0.0, 25.0), EgoState(280.0, 0.0, 18.0), EgoState(330.0, 0.0, 22.0)],
         [("E0_0", 340.0, 658.3, 30.0, False), ("-E0_0", 0.0, 318.0, 30.0, True)], None),
        ("t_junction", ["S2J", "J2W"], [EgoState(60.0, 0.0, 10.0), EgoState(80.0, 0.0, 6.0), EgoState(88.0, 0.0, 12.0)],
         [("W2J_0", 0.0, 150.0, 15.0, True), ("E2J_0", 0.0, 150.0, 15.0, True)], None),
        ("overtake", ["E0"], [EgoState(300.0, 0.0, 12.0), EgoState(300.0, 1.5, 12.0, 1.0), EgoState(300.0, 3.5, 12.0)],
         [("-E0_0", 0.0, 1450.0, 20.0, True), ("E0_0", 325.0, 500.0, 20.0, False)], 318.25),
    ):
        net = load_network(networks_dir() / name / f"{name}.net.xml")
        ctx = GameContext.build(net, build_route(net, edges))
        g = ctx.graph
        sh = ShadowArrays(lane=np.array([g.index(r[0]) for r in rows], dtype=np.int64),
                          lo=np.array([r[1] for r in rows]), hi=np.array([r[2] for r in rows]),
                          v_hi=np.array([r[3] for r in rows]), open_rear=np.array([r[4] for r in rows]))
        obs = None if truck is None else Observed.on_lanes(g, ["truck"], [g.index("E0_0")], [truck], [12.0],
                                                           [12.0], [2.5])
        out.append((name, ctx, egos, sh, obs))
    return out


def bench(quick: bool = False) -> dict:
    """{"plansafe_us_per_call": median wall time of one plan_safe call [us] over the scenes'
    representative states, plus one median per scene}."""
    reps = 200 if quick else 2000
    times: list[float] = []
    out: dict = {}
    for name, ctx, egos, sh, obs in _scenes():
        per = []
        for ego in egos:
            plan_safe(ego, sh, obs, ctx)            # compile / load the kernels, warm caches
            for _ in range(reps):
                t0 = time.perf_counter_ns()
                plan_safe(ego, sh, obs, ctx)
                per.append((time.perf_counter_ns() - t0) / 1e3)
        out[f"plansafe_us_{name}"] = float(np.median(per))
        times += per
    out["plansafe_us_per_call"] = float(np.median(times))
    return out


if __name__ == "__main__":
    for k, v in bench().items():
        print(f"{k}: {v:.1f}")
