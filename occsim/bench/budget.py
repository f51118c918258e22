"""The per-tick time budget of ``occsim bench``: where a hybrid episode's tick goes on each
built-in (SUMO step, snapshot, detection, FOV, hidden set, planning, collision check, trace,
the rest), the harness alone against bare libsumo stepping the same vehicles, and each
planner's own time per tick.

Figures are flat JSON keys (docs/DESIGN.md §6.3): ``tick_ms_<stage>_<scenario>`` (mean ms per
tick, stages of ``episode.timing.STAGES``, ``rest`` and ``tick``: the whole tick),
``harness_ms_per_tick_<scenario>`` (the tick without planning), ``bare_sumo_ms_per_step_<scenario>``,
``harness_only_ratio_<scenario>`` (the two's ratio), and ``plan_ms_tick_{median,p95}_<planner>_<scenario>``
over the ticks at which the planner decided.
"""

from __future__ import annotations

import statistics
from typing import Callable

import numpy as np

from occsim.episode.loop import EpisodeResult
from occsim.episode.timing import STAGES
from occsim.planning.base import PlannerKind

#: the planners whose own times are reported
PLANNERS = ("hybrid", "baseline", "naive")
#: columns of the budget table, after the scenario
BUDGET_COLUMNS = (*STAGES, "rest", "tick")


def budget_figures(key: str, result: EpisodeResult, bare_steps_per_s: float) -> dict:
    """The budget keys of one episode (``key`` names the scenario in the JSON keys)."""
    timings = result.timings
    per_tick = timings.per_tick_ms()
    out = {f"tick_ms_{stage}_{key}": per_tick[stage] for stage in BUDGET_COLUMNS}
    harness_ms = timings.harness_s * 1e3 / max(timings.ticks, 1)
    out[f"harness_ms_per_tick_{key}"] = harness_ms
    out[f"bare_sumo_ms_per_step_{key}"] = 1e3 / bare_steps_per_s
    out[f"harness_only_ratio_{key}"] = harness_ms * bare_steps_per_s / 1e3
    out[f"setup_s_{key}"] = timings.setup_s
    return out


def decided_plan_ms(result: EpisodeResult) -> np.ndarray:
    """The planner's wall time [ms] at every tick it decided (the last row, at which the
    episode ended without a decision, is left out)."""
    plan_ms = result.trace["plan_ms"].to_numpy(dtype=float)
    return plan_ms[:-1] if len(plan_ms) > 1 else plan_ms


def planner_time_figures(planner: str, key: str, result: EpisodeResult) -> dict:
    ms = decided_plan_ms(result)
    return {f"plan_ms_tick_median_{planner}_{key}": float(np.median(ms)),
            f"plan_ms_tick_p95_{planner}_{key}": float(np.percentile(ms, 95))}


def budget_table(figures: dict, keys: list[str]) -> str:
    """The budget as a Markdown table, one row per scenario key: mean ms per tick of every
    stage, the tick, the harness without planning, bare libsumo's step and their ratio."""
    head = ["scenario", *BUDGET_COLUMNS, "harness", "bare SUMO", "harness / bare"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for key in keys:
        if f"tick_ms_tick_{key}" not in figures:
            continue
        cells = [key] + [f"{figures[f'tick_ms_{c}_{key}']:.3f}" for c in BUDGET_COLUMNS]
        cells += [f"{figures[f'harness_ms_per_tick_{key}']:.3f}", f"{figures[f'bare_sumo_ms_per_step_{key}']:.3f}",
                  f"{figures[f'harness_only_ratio_{key}']:.0f}x"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def planner_table(figures: dict, keys: list[str]) -> str:
    """Median / p95 plan time per tick [ms], one row per scenario key, one column per planner."""
    lines = ["| scenario | " + " | ".join(f"{p} median / p95 [ms]" for p in PLANNERS) + " |",
             "|" + "---|" * (len(PLANNERS) + 1)]
    for key in keys:
        cells = [key]
        for p in PLANNERS:
            med, p95 = figures.get(f"plan_ms_tick_median_{p}_{key}"), figures.get(f"plan_ms_tick_p95_{p}_{key}")
            cells.append("-" if med is None else f"{med:.2f} / {p95:.2f}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def run_budget(scenarios: dict[str, str], quick: bool, bare_steps_per_s: Callable[[str, float], float],
               hybrid_runs: dict[str, EpisodeResult] | None = None, progress=print) -> dict:
    """The budget of one hybrid episode per scenario (``key -> built-in name``), and the
    three planners' own times on each. ``hybrid_runs`` are hybrid episodes already measured
    (warm) by the planner figures, reused rather than run again. In a quick run the episodes
    are 8 s long. ``bare_steps_per_s(name, seconds)`` measures bare libsumo stepping the
    scenario's vehicles (``suite.bare_sumo_steps_per_s``)."""
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    hybrid_runs = dict(hybrid_runs or {})
    overrides = ["duration_s=8"] if quick else []
    # each planner's kernels compile on first call: pay that outside the measurement
    for planner in PLANNERS:
        run_episode(load_scenario("junction_pass", ["duration_s=1"]), planner)
    out: dict = {}
    for key, name in scenarios.items():
        progress(f"bench: budget {name}")
        for planner in PLANNERS:
            if planner == PlannerKind.HYBRID.value and key in hybrid_runs:
                res = hybrid_runs[key]
            else:
                res = run_episode(load_scenario(name, overrides), planner)
            out.update(planner_time_figures(planner, key, res))
            if planner == PlannerKind.HYBRID.value:
                # a few ms of stepping: the median of three runs is steadier than one
                bare = statistics.median(bare_steps_per_s(name, res.summary["sim_time_s"] or 1.0) for _ in range(3))
                out.update(budget_figures(key, res, bare))
    return out
