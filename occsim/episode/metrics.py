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


def overtake_time(t: np.ndarray, ego_s: np.ndarray, ego_l: np.ndarray, ego_length: float,
                  lane_half_free: np.ndarray, ahead_s: np.ndarray, ahead_length: np.ndarray) -> float:
    """First time [s] at which the overtake is complete, NaN if it never is (``overtake_time_s``).

    Complete means (the condition of ``overtake_completed``): the ego's rear is past the front
    of every scripted vehicle that started ahead of it on its route, and the ego is back in
    its lane (``|l| <= lane_half_free``).

    Args:
        t: tick times [s], shape (T,).
        ego_s: ego centre arc length along the route [m], shape (T,).
        ego_l: ego lateral offset [m], shape (T,).
        ego_length: ego length [m].
        lane_half_free: half the free width of the ego's lane at each tick [m] (lane width
            less the ego's, halved), shape (T,).
        ahead_s: route arc length of the centre of each vehicle that started ahead [m], shape
            (T, V); NaN at ticks where it is not on the route corridor (it does not count as
            passed there).
        ahead_length: those vehicles' lengths [m], shape (V,).
    """
    ahead_s = np.asarray(ahead_s, dtype=float).reshape(len(t), -1)
    fronts = ahead_s + np.asarray(ahead_length, dtype=float) / 2
    with np.errstate(invalid="ignore"):
        passed = np.all((np.asarray(ego_s, dtype=float)[:, None] - ego_length / 2) > fronts, axis=1)
    in_lane = np.abs(np.asarray(ego_l, dtype=float)) <= np.asarray(lane_half_free, dtype=float)
    return _first_time(np.asarray(t, dtype=float), passed & in_lane)


def summarise(trace: pd.DataFrame, *, start_s: float, goal_s: float, junction_s: float | None,
              crest_s: float | None, ego_length: float, overtaken: bool | None,
              overtaken_time_s: float = float("nan")) -> dict:
    """Summary fields of docs/DESIGN.md §6.1 computable from the trace and route facts.

    Args:
        junction_s: path arc length where the route's first junction begins (None if none).
        crest_s: path arc length of the route's highest point (None if flat).
        overtaken: whether a scripted vehicle that started ahead ended behind the ego with the
            ego back in its lane (None if the scenario has no scripted vehicle ahead).
        overtaken_time_s: the first time [s] that held (``overtake_time``; NaN if never).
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
    out["overtake_time_s"] = float(overtaken_time_s)
    return out
