"""``occsim bench``: the performance figures of docs/DESIGN.md §6.3, measured in one run on this machine.

Each figure is a median, a mean per tick or a ratio from one invocation; no figure is
asserted by unit tests. ``quick`` shrinks repetitions and episodes (about two minutes on a
busy 2-core machine).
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


def planner_figures(quick: bool, keep: dict | None = None) -> dict:
    """Hybrid replanning time per built-in (median, p95, max over replanning ticks), nodes
    expanded per second, and the real-time factor of whole episodes (simulated seconds per
    wall second, SUMO + perception + planning), after a warm-up run of the same episode that
    pays the compiles. ``keep``, if given, receives each measured episode's result under its
    built-in name (the time budget reuses them)."""
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    out: dict = {}
    for key, name in SCENARIOS.items():
        overrides = ["duration_s=8"] if quick else []
        # the warm-up is the measured episode itself, so that every kernel it calls (the
        # closed-loop ones too, which a short run may never reach) is compiled before timing
        run_episode(load_scenario(name, overrides), PlannerKind.HYBRID)
        res = run_episode(load_scenario(name, overrides), PlannerKind.HYBRID)
        if keep is not None:
            keep[name] = res
        s, tr = res.summary, res.trace
        rp = tr[tr["replanned"]]
        out[f"replan_ms_median_{key}"] = s["replan_ms_median"]
        out[f"replan_ms_p95_{key}"] = s["replan_ms_p95"]
        out[f"replan_ms_max_{key}"] = s["replan_ms_max"]
        out[f"nodes_expanded_per_s_{key}"] = float(rp["nodes_expanded"].sum() / max(rp["plan_ms"].sum() / 1e3, 1e-9))
        out[f"realtime_factor_{key}"] = s["sim_time_s"] / s["wall_s"]
    return out


def budget_scenarios(quick: bool) -> dict[str, str]:
    """The built-ins of the per-tick budget (key -> name): the three of the planner figures in
    a quick run, every built-in in a full one."""
    from occsim.scenarios.catalogue import builtin_names

    names = list(SCENARIOS.values()) if quick else sorted(builtin_names())
    return {name: name for name in names}


def horizon_scenarios(quick: bool) -> dict[str, str]:
    """The built-ins of the horizon curve: the overtake in a quick run, all three families in a full one."""
    return {"overtake": SCENARIOS["overtake"]} if quick else dict(SCENARIOS)


def collect(quick: bool = False, progress: Callable[[str], None] = print) -> dict:
    from occsim.bench.batch import bench_batch
    from occsim.bench.budget import run_budget
    from occsim.bench.hidden import bench as bench_hidden
    from occsim.bench.memory import bench_memory
    from occsim.bench.scaling import OBSERVED_DENSITIES, horizon_scaling, observed_scaling, vehicle_scaling
    from occsim.bench.visibility import bench_visibility

    out: dict = dict(machine())
    hybrid_runs: dict = {}
    sections: list[tuple[str, Callable[[], dict]]] = [
        ("visibility kernel", lambda: bench_visibility(quick)),
        ("hidden set", lambda: bench_hidden(quick)),
        ("plansafe", lambda: _plansafe(quick)),
        ("planners", lambda: planner_figures(quick, keep=hybrid_runs)),
        ("time budget", lambda: run_budget(budget_scenarios(quick), quick, bare_sumo_steps_per_s, hybrid_runs,
                                                  progress)),
        ("harness overhead", lambda: harness_overhead_ratio(quick)),
        ("scaling: vehicles", lambda: vehicle_scaling(duration_s=2.0 if quick else 10.0, progress=progress)),
        ("scaling: horizon", lambda: horizon_scaling(horizon_scenarios(quick), duration_s=8.0 if quick else None,
                                                     progress=progress)),
        ("scaling: observed vehicles", lambda: observed_scaling(
            (OBSERVED_DENSITIES[0], OBSERVED_DENSITIES[-1]) if quick else OBSERVED_DENSITIES,
            duration_s=5.0 if quick else 10.0, progress=progress)),
        ("memory", lambda: bench_memory(quick)),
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


def write_outputs(path: Path, figures: dict, quick: bool) -> list[Path]:
    """The JSON at ``path``, beside it ``<stem>_budget.md`` (the per-tick budget and the
    planners' times as Markdown tables) and ``<stem>_figures/`` (the scaling curves): the
    files written."""
    from occsim.batch.outputs import atomic_write_bytes

    write_json(path, figures)
    md = path.with_name(f"{path.stem}_budget.md")
    atomic_write_bytes(md, (tables_markdown(figures, quick) + "\n").encode())
    return [path, md, *write_figures(figures, path.with_name(f"{path.stem}_figures"))]


def tables_markdown(figures: dict, quick: bool) -> str:
    from occsim.bench.budget import budget_table, planner_table

    keys = list(budget_scenarios(quick))
    return ("Per-tick time budget of one hybrid episode [ms per tick]\n\n" + budget_table(figures, keys)
            + "\n\nPlan time per tick [ms]\n\n" + planner_table(figures, keys))


def write_figures(figures: dict, folder: Path) -> list[Path]:
    """``scaling_vehicles.png`` and ``scaling_horizon.png`` from the JSON figures (each only if
    its points are there), with the power law fitted through the points."""
    from occsim.bench.scaling import HORIZONS, VEHICLE_COUNTS, loglog_fit
    from occsim.reporting.bench_figures import draw_binned, draw_scaling

    written = []
    counts = [n for n in VEHICLE_COUNTS if f"harness_ms_per_tick_{n}_vehicles" in figures]
    if len(counts) >= 2:
        ms = [figures[f"harness_ms_per_tick_{n}_vehicles"] for n in counts]
        fit = loglog_fit(counts, ms)
        written.append(draw_scaling(folder / "scaling_vehicles.png", {"harness (no planning)": (counts, ms)},
                                    {"harness (no planning)": (fit.slope, fit.intercept)},
                                    "vehicles in the network", "harness wall time per tick [ms]",
                                    "Harness cost against traffic (overtaking network)"))
    series, fits = {}, {}
    for key in SCENARIOS:
        # horizons measured with a replan (a NaN median: no replan in the episode)
        points = [(h, figures[f"replan_ms_median_{key}_h{h}"]) for h in HORIZONS
                  if f"replan_ms_median_{key}_h{h}" in figures]
        points = [(h, y) for h, y in points if y == y and y > 0]
        hs, ys = [h for h, _ in points], [y for _, y in points]
        if len(hs) >= 2:
            series[key] = (hs, ys)
            fit = loglog_fit(hs, ys)
            fits[key] = (fit.slope, fit.intercept)
    if series:
        written.append(draw_scaling(folder / "scaling_horizon.png", series, fits, "horizon [lattice steps]",
                                    "median hybrid replanning time [ms]", "Replanning time against the horizon"))
    bins = sorted(int(k.rsplit("_", 1)[1]) for k in figures if k.startswith("replan_ms_median_observed_"))
    if len(bins) >= 2:
        xs = [figures[f"replan_observed_mean_{b}"] for b in bins]
        ys = [figures[f"replan_ms_median_observed_{b}"] for b in bins]
        fit = ((figures["replan_ms_per_observed_vehicle"], figures["replan_ms_observed_fit_intercept"])
               if "replan_ms_per_observed_vehicle" in figures else None)
        written.append(draw_binned(folder / "scaling_observed.png", xs, ys, fit, "vehicles observed at the replan",
                                   "hybrid replanning time [ms]",
                                   f"Replanning against observed vehicles (up to {figures.get('in_range_max', '?')} "
                                   "in range)"))
    return written


def format_table(figures: dict) -> str:
    width = max(len(k) for k in figures)
    lines = []
    for k, v in figures.items():
        val = f"{v:.4g}" if isinstance(v, float) else str(v)
        lines.append(f"{k.ljust(width)}  {val}")
    return "\n".join(lines)
