"""Episode summary from the per-tick trace (kept apart from the simulation loop)."""

from __future__ import annotations

import numpy as np
import pandas as pd


def _first_time(t: np.ndarray, mask: np.ndarray) -> float:
    idx = np.flatnonzero(mask)
    return float(t[idx[0]]) if len(idx) else float("nan")


#: Below this speed the ego counts as at rest [m/s].
REST_MPS = 0.1


def max_standstill(t: np.ndarray, v: np.ndarray, before_goal: np.ndarray) -> float:
    """Longest time [s] the ego stood still (speed below ``REST_MPS``) while the goal was not
    yet reached: the freeze of a planner that never dares to go. Each tick counts for the
    time to the next one (the last tick for the median tick length)."""
    if len(t) == 0:
        return 0.0
    dt = np.diff(t, append=t[-1] + (float(np.median(np.diff(t))) if len(t) > 1 else 0.0))
    rest = (v < REST_MPS) & before_goal
    best = run = 0.0
    for still, d in zip(rest.tolist(), dt.tolist()):
        run = run + d if still else 0.0
        best = max(best, run)
    return float(best)


def summarise(trace: pd.DataFrame, *, start_s: float, goal_s: float, junction_s: float | None,
              crest_s: float | None, ego_length: float, overtaken: bool | None) -> dict:
    """Summary fields of docs/DESIGN.md §6.1 computable from the trace and route facts.

    Args:
        junction_s: path arc length where the route's first junction begins (None if none).
        crest_s: path arc length of the route's highest point (None if flat).
        overtaken: whether a scripted vehicle that started ahead ended behind the ego with the
            ego back in its lane (None if the scenario has no scripted vehicle ahead).
    """
    t = trace["t"].to_numpy()
    s = trace["s"].to_numpy()
    v = np.hypot(trace["v_lon"].to_numpy(), trace["v_lat"].to_numpy())
    collided = trace["collided"].to_numpy(dtype=bool)
    goal_mask = s >= goal_s
    mode = trace["mode"].to_numpy()
    plan_ms = trace["plan_ms"].to_numpy()
    gaps = trace["gap_to_pursuer_m"].to_numpy(dtype=float)
    pv = trace["pursuer_visible"].to_numpy(dtype=bool)
    out = {
        "sim_time_s": float(t[-1]) if len(t) else 0.0,
        "ticks": int(len(trace)),
        "progress_m": float(s[-1] - start_s) if len(s) else 0.0,
        "goal_reached": bool(goal_mask.any()),
        "time_to_goal_s": _first_time(t, goal_mask),
        "mean_speed_mps": float(v.mean()) if len(v) else float("nan"),
        "min_speed_mps": float(v.min()) if len(v) else float("nan"),
        "max_speed_mps": float(v.max()) if len(v) else float("nan"),
        "collided": bool(collided.any()),
        "n_collisions": int(np.sum(collided[1:] & ~collided[:-1]) + (collided[0] if len(collided) else 0)),
        "first_collision_time_s": _first_time(t, collided),
        "closed_loop_ticks": int(np.sum(mode == "closed_loop")),
        "max_lateral_m": float(np.max(trace["l"].to_numpy())) if len(trace) else float("nan"),
        "mode_switches": int(np.sum(mode[1:] != mode[:-1])) if len(mode) > 1 else 0,
        "pursuer_detected_time_s": _first_time(t, pv),
        "min_gap_to_pursuer_m": float(np.nanmin(gaps)) if np.isfinite(gaps).any() else float("nan"),
        "plan_ms_median": float(np.median(plan_ms)) if len(plan_ms) else float("nan"),
        "plan_ms_p95": float(np.percentile(plan_ms, 95)) if len(plan_ms) else float("nan"),
        "plan_ms_max": float(np.max(plan_ms)) if len(plan_ms) else float("nan"),
        "max_standstill_s": max_standstill(t, v, ~np.maximum.accumulate(goal_mask)) if len(t) else 0.0,
    }
    if "verify_failed" in trace:
        out["plan_verify_failures"] = int(trace["verify_failed"].to_numpy(dtype=bool).sum())
        out["closed_loop_unforeseen_ticks"] = int(np.sum((mode == "closed_loop")
                                                         & ~trace["surprised"].to_numpy(dtype=bool)))
    if "replanned" in trace:
        rp = plan_ms[trace["replanned"].to_numpy(dtype=bool)]
        out["replans"] = int(len(rp))
        out["replan_ms_median"] = float(np.median(rp)) if len(rp) else float("nan")
        out["replan_ms_p95"] = float(np.percentile(rp, 95)) if len(rp) else float("nan")
        out["replan_ms_max"] = float(np.max(rp)) if len(rp) else float("nan")
    front = s + ego_length / 2
    if junction_s is not None:
        stopped = (v < 0.1) & (front < junction_s)
        out["stopped_before_junction"] = bool(stopped.any())
        out["junction_entry_time_s"] = _first_time(t, front >= junction_s)
    else:
        out["stopped_before_junction"] = None
        out["junction_entry_time_s"] = float("nan")
    if crest_s is not None and len(s) and s.min() <= crest_s <= s.max():
        out["speed_at_crest_mps"] = float(np.interp(crest_s, s, v))
    else:
        out["speed_at_crest_mps"] = float("nan")
    out["overtake_completed"] = overtaken
    return out
