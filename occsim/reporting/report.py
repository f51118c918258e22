"""Grouped summaries of a runs table (per scenario x planner, and per sweep point when the
grid sweeps a key), as a DataFrame, Markdown and CSV."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from occsim.batch.outputs import atomic_write_bytes

Z_95 = 1.959963984540054  # two-sided 95% standard normal quantile
SUMMARY_MD = "summary.md"
SUMMARY_CSV = "summary.csv"


def wilson_interval(successes: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion (NaNs when ``n == 0``).

    Unlike the normal approximation it stays inside [0, 1] and is informative at 0 of n,
    which is the case that matters here (0 collisions)."""
    if n <= 0:
        return float("nan"), float("nan")
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def group_keys(runs: pd.DataFrame) -> list[str]:
    """scenario, planner, then every swept parameter column (one taking several values)."""
    params = [c for c in runs.columns if c.startswith("param.") and runs[c].dropna().nunique() > 1]
    return ["scenario", "planner", *params]


def _truthy(series: pd.Series) -> np.ndarray:
    return np.array([bool(v) if v is not None and not (isinstance(v, float) and math.isnan(v)) else False
                     for v in series], dtype=bool)


def _known(series: pd.Series) -> np.ndarray:
    return np.array([v is not None and not (isinstance(v, float) and math.isnan(v)) for v in series], dtype=bool)


def _nanmean(values) -> float:
    arr = np.asarray(values, dtype=float)
    return float(np.nanmean(arr)) if np.isfinite(arr).any() else float("nan")


def _plan_prefix(frame: pd.DataFrame) -> str:
    """``replan_ms`` (time of the replanning steps) when the table has it, else ``plan_ms``
    (every tick, most of which only follow the current plan)."""
    col = "replan_ms_median"
    return "replan_ms" if col in frame.columns and frame[col].notna().any() else "plan_ms"


def _group_row(g: pd.DataFrame, plan: str) -> dict:
    ok = g[g["status"] == "ok"]
    n = len(ok)
    errors = g.loc[g["status"] != "ok", "error"]
    collided = _truthy(ok["collided"]) if n else np.zeros(0, dtype=bool)
    lo, hi = wilson_interval(int(collided.sum()), n)
    reached = _truthy(ok["goal_reached"]) if n else np.zeros(0, dtype=bool)
    row = {
        "runs": len(g), "ok": n, "errors": len(errors),
        "progress_mean_m": float(ok["progress_m"].mean()) if n else float("nan"),
        "progress_min_m": float(ok["progress_m"].min()) if n else float("nan"),
        "mean_speed_mps": float(ok["mean_speed_mps"].mean()) if n else float("nan"),
        "goal_rate": float(reached.mean()) if n else float("nan"),
        "time_to_goal_mean_s": _nanmean(ok["time_to_goal_s"]) if n else float("nan"),
        "collisions": int(collided.sum()) if n else None,
        "collision_rate": float(collided.mean()) if n else float("nan"),
        "collision_ci_low": lo, "collision_ci_high": hi,
        # share of all ok ticks spent in the closed-loop (evasive) mode
        "closed_loop_share": (float(ok["closed_loop_ticks"].sum() / ok["ticks"].sum())
                              if n and ok["ticks"].sum() > 0 else float("nan")),
        f"{plan}_p50": float(ok[f"{plan}_median"].median()) if n else float("nan"),
        f"{plan}_p95_worst": float(ok[f"{plan}_p95"].max()) if n else float("nan"),
        f"{plan}_max": float(ok[f"{plan}_max"].max()) if n else float("nan"),
    }
    for col, name in (("stopped_before_junction", "stopped_before_junction_rate"),
                      ("overtake_completed", "overtake_completed_rate")):
        if col in ok.columns and n and _known(ok[col]).any():
            known = _known(ok[col])
            row[name] = float(_truthy(ok[col])[known].mean())
        else:
            row[name] = float("nan")
    # plan consistency (DESIGN §6.1): totals over the ok runs (missing in older tables)
    for col in ("closed_loop_unforeseen_ticks", "plan_verify_failures"):
        row[col] = (int(np.nansum(ok[col].to_numpy(dtype=float)))
                    if n and col in ok and ok[col].notna().any() else float("nan"))
    row["speed_at_crest_mps"] = _nanmean(ok["speed_at_crest_mps"]) if n and "speed_at_crest_mps" in ok else float("nan")
    row["max_lateral_m"] = _nanmean(ok["max_lateral_m"]) if n and "max_lateral_m" in ok else float("nan")
    # the worst freeze of the group: the longest standstill short of the goal in any run
    row["max_standstill_s"] = (float(ok["max_standstill_s"].max())
                               if n and "max_standstill_s" in ok and ok["max_standstill_s"].notna().any() else float("nan"))
    row["error"] = str(errors.iloc[0]) if len(errors) else ""
    return row


def summarise_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per group (see :func:`group_keys`), in the order groups first appear."""
    keys = group_keys(runs)
    plan = _plan_prefix(runs)
    out = []
    for key, g in runs.groupby(keys, sort=False, dropna=False):
        out.append({**dict(zip(keys, key)), **_group_row(g, plan)})
    frame = pd.DataFrame(out)
    if len(frame):
        frame["collisions"] = frame["collisions"].astype("Int64")  # a count, missing without ok runs
    return frame


def _fmt(value) -> str:
    if value is None or value is pd.NA or (isinstance(value, float) and math.isnan(value)):
        return "–"
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        a = abs(float(value))
        return f"{value:.1f}" if a >= 100 else f"{value:.2f}" if a >= 0.995 or a == 0 else f"{value:.3g}"
    return str(value).replace("|", "\\|")


def markdown_view(summary: pd.DataFrame) -> pd.DataFrame:
    """The summary with the collision CI folded into one readable cell and empty columns dropped."""
    view = summary.copy()
    if "collision_rate" in view:
        view["collision_rate [95% CI]"] = [
            "–" if math.isnan(r) else f"{r:.2f} [{lo:.2f}, {hi:.2f}]"
            for r, lo, hi in zip(view["collision_rate"], view["collision_ci_low"], view["collision_ci_high"])]
        view = view.drop(columns=["collision_rate", "collision_ci_low", "collision_ci_high"])
        cols = list(view.columns)
        cols.insert(cols.index("collisions") + 1, cols.pop())
        view = view[cols]
    empty = [c for c in view.columns if view[c].isna().all() or (view[c].astype(str) == "").all()]
    view = view.drop(columns=empty)
    params = {c: c.removeprefix("param.") for c in view.columns if c.startswith("param.")}
    for col in params:
        view[col] = [_param(v) for v in view[col]]
    return view.rename(columns=params)


def _param(value) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return f"{value:g}" if isinstance(value, float) else str(value)


def to_markdown(frame: pd.DataFrame) -> str:
    header = "| " + " | ".join(str(c) for c in frame.columns) + " |"
    rule = "|" + "|".join("---" for _ in frame.columns) + "|"
    body = ["| " + " | ".join(_fmt(v) for v in row) + " |" for row in frame.itertuples(index=False)]
    return "\n".join([header, rule, *body]) + "\n"


def write_report(runs: pd.DataFrame, out_dir: Path) -> tuple[pd.DataFrame, str]:
    """Writes ``summary.csv`` (full precision) and ``summary.md``; returns (summary, markdown)."""
    summary = summarise_runs(runs)
    md = to_markdown(markdown_view(summary))
    atomic_write_bytes(Path(out_dir) / SUMMARY_CSV, summary.to_csv(index=False).encode())
    atomic_write_bytes(Path(out_dir) / SUMMARY_MD, md.encode())
    return summary, md
