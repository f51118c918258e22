"""``occsim bench``: the performance figures of docs/DESIGN.md §6.3, measured in one run on this machine.

Each figure is a median (or ratio of medians) from one invocation; nothing here is asserted
by unit tests. ``quick`` shrinks repetitions so the whole run stays under a minute.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import time
from pathlib import Path
from typing import Callable

from occsim.planning.base import PlannerKind

SCENARIOS = {"summit": "summit", "junction": "junction_pass", "overtake": "overtake_complete"}


def machine() -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"machine_cpu": cpu, "machine_cores": os.cpu_count() or 0, "machine_python": platform.python_version()}


def bare_sumo_steps_per_s(scenario_name: str, seconds: float, seed: int = 0) -> float:
    """libsumo alone stepping the same scenario's vehicles (ego driven along its lane by
    moveToXY, no sensing and no planning): the yardstick of the harness overhead."""
    from occsim.episode.loop import ego_command
    from occsim.game.ego import EgoState
    from occsim.road.route import build_route
    from occsim.scenarios.loader import load_scenario
    from occsim.scenarios.network_check import cached_network
    from occsim.sim.harness import Harness

    sc = load_scenario(scenario_name, [f"duration_s={seconds}"])
    net = cached_network(sc.net_file)
    route = build_route(net, sc.ego.route)
    with Harness(sc, net, route, seed=seed) as h:
        n = int(round(seconds / h.dt))
        s = sc.ego.start_s
        cmds = []
        for _ in range(n):
            s += sc.ego.start_speed_mps * h.dt
            cmds.append(ego_command(route, EgoState(s=s, l=0.0, v_lon=sc.ego.start_speed_mps)))
        ls = h.ls
        t0 = time.perf_counter()
        for cmd in cmds:
            h.move_ego(cmd)
            ls.simulationStep()
        return n / (time.perf_counter() - t0)


def episode_figures(scenario_name: str, kind: PlannerKind, seed: int = 0, overrides=()) -> dict:
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    sc = load_scenario(scenario_name, list(overrides))
    res = run_episode(sc, kind, seed=seed)
    s = res.summary
    return {"wall_s": s["wall_s"], "sim_time_s": s["sim_time_s"], "ticks": s["ticks"],
            "plan_ms_median": s["plan_ms_median"], "plan_ms_p95": s["plan_ms_p95"], "plan_ms_max": s["plan_ms_max"]}


def harness_overhead_ratio(quick: bool) -> dict:
    """Wall time per tick of a whole naive-planner episode over bare libsumo stepping."""
    name = "overtake_complete_traffic"
    secs = 10.0 if quick else 40.0
    bare = statistics.median(bare_sumo_steps_per_s(name, secs) for _ in range(1 if quick else 3))
    runs = [episode_figures(name, PlannerKind.NAIVE, overrides=[f"duration_s={secs}"]) for _ in range(1 if quick else 3)]
    per_tick = statistics.median(r["wall_s"] / r["ticks"] for r in runs)
    return {"harness_overhead_ratio": per_tick * bare, "bare_sumo_steps_per_s": bare,
            "harness_ms_per_tick_naive": per_tick * 1e3}


def planner_figures(quick: bool) -> dict:
    """Hybrid replanning time per built-in (median, p95, max over replanning ticks), nodes
    expanded per second, and the real-time factor of whole episodes (simulated seconds per
    wall second, SUMO + perception + planning), after a warm-up run of the same episode that
    pays the compiles."""
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    out: dict = {}
    for key, name in SCENARIOS.items():
        overrides = ["duration_s=8"] if quick else []
        # the warm-up is the measured episode itself, so that every kernel it calls (the
        # closed-loop ones too, which a short run may never reach) is compiled before timing
        run_episode(load_scenario(name, overrides), PlannerKind.HYBRID)
        res = run_episode(load_scenario(name, overrides), PlannerKind.HYBRID)
        s, tr = res.summary, res.trace
        rp = tr[tr["replanned"]]
        out[f"replan_ms_median_{key}"] = s["replan_ms_median"]
        out[f"replan_ms_p95_{key}"] = s["replan_ms_p95"]
        out[f"replan_ms_max_{key}"] = s["replan_ms_max"]
        out[f"nodes_expanded_per_s_{key}"] = float(rp["nodes_expanded"].sum() / max(rp["plan_ms"].sum() / 1e3, 1e-9))
        out[f"realtime_factor_{key}"] = s["sim_time_s"] / s["wall_s"]
    return out


def collect(quick: bool = False, progress: Callable[[str], None] = print) -> dict:
    from occsim.bench.batch import bench_batch
    from occsim.bench.hidden import bench as bench_hidden
    from occsim.bench.visibility import bench_visibility

    out: dict = dict(machine())
    sections: list[tuple[str, Callable[[], dict]]] = [
        ("visibility kernel", lambda: bench_visibility(quick)),
        ("hidden set", lambda: bench_hidden(quick)),
        ("plansafe", lambda: _plansafe(quick)),
        ("planners", lambda: planner_figures(quick)),
        ("harness overhead", lambda: harness_overhead_ratio(quick)),
        ("batch scaling", lambda: bench_batch(quick)),
    ]
    for label, fn in sections:
        progress(f"bench: {label} ...")
        t0 = time.perf_counter()
        out.update(fn())
        progress(f"bench: {label} done in {time.perf_counter() - t0:.1f} s")
    return out


def _plansafe(quick: bool) -> dict:
    try:
        from occsim.bench.danger import bench as bench_danger
    except ImportError:  # the closed-loop game's benchmark is not in this version
        return {}
    return bench_danger(quick)


def write_json(path: Path, figures: dict) -> None:
    from occsim.batch.outputs import atomic_write_bytes

    atomic_write_bytes(path, (json.dumps(figures, indent=2) + "\n").encode())


def format_table(figures: dict) -> str:
    width = max(len(k) for k in figures)
    lines = []
    for k, v in figures.items():
        val = f"{v:.4g}" if isinstance(v, float) else str(v)
        lines.append(f"{k.ljust(width)}  {val}")
    return "\n".join(lines)
