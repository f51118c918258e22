"""The campaign's tables: per scenario x planner, how many episodes, how many adversarial,
how many collisions (with a Wilson interval) and how close the pursuer came."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from occsim.reporting.report import to_markdown, wilson_interval

SAFE_PLANNERS = ("hybrid", "baseline")  # the built-ins that must never collide (docs/DESIGN.md §6.4)


def safe_planner_mask(table: pd.DataFrame) -> np.ndarray:
    """Rows of a planner that claims safety: the built-in hybrid and baseline, and any
    plug-in whose class says ``claims_safe = True``."""
    from occsim.planning.registry import claims_safe

    verdict = {p: claims_safe(p) for p in table["planner"].unique()}
    return np.array([verdict[p] for p in table["planner"]], dtype=bool)


def _flag(series: pd.Series) -> np.ndarray:
    """True where the cell is a true value (None and NaN count as false)."""
    return np.array([v is not None and not (isinstance(v, float) and math.isnan(v)) and bool(v) for v in series],
                    dtype=bool)


def admissible_mask(table: pd.DataFrame) -> np.ndarray:
    """Episodes inside the ODD: every pursuer present was admissible and no other vehicle
    braked harder than d_obs except as the ego's follower. An episode whose pursuer had no
    room in the hidden set (none spawned) counts: every vehicle in it is a legitimate one. A
    scripted pursuer placed where the ego had already seen empty road, or one that forced a
    vehicle behind it past d_obs (``obs_decel_violations``), makes an episode inadmissible (not
    a safety failure of the planner, docs/DESIGN.md §1.1)."""
    placed = np.array([v is None or (isinstance(v, float) and math.isnan(v)) or bool(v)
                       for v in table["pursuer_admissible"]], dtype=bool)
    if "obs_decel_violations" not in table:
        return placed
    forced = table["obs_decel_violations"].fillna(0).to_numpy(dtype=float) > 0
    return placed & ~forced


def ok_rows(table: pd.DataFrame) -> pd.DataFrame:
    return table[table["status"] == "ok"]


def safety_failures(table: pd.DataFrame) -> pd.DataFrame:
    """Admissible episodes in which a planner that claims safety collided: bugs."""
    ok = ok_rows(table)
    if not len(ok):
        return ok
    bad = _flag(ok["collided"]) & admissible_mask(ok) & safe_planner_mask(ok)
    return ok[bad]


def _row(g: pd.DataFrame) -> dict:
    ok = ok_rows(g)
    n = len(ok)
    adm = admissible_mask(ok) if n else np.zeros(0, dtype=bool)
    collided = _flag(ok["collided"]) if n else np.zeros(0, dtype=bool)
    hit = collided & adm
    with_pursuer = np.array([str(c).startswith("pursuer") for c in ok["collision_with"]], dtype=bool) if n else hit
    spawned = (ok["pursuers_spawned"].fillna(0).to_numpy(dtype=float) > 0) if n else adm
    gaps = ok["min_gap_to_pursuer_m"].to_numpy(dtype=float) if n else np.zeros(0)
    gaps = np.where(collided & with_pursuer, 0.0, gaps)  # a contact is a gap of zero
    finite = gaps[np.isfinite(gaps)]
    lo, hi = wilson_interval(int(hit.sum()), int(adm.sum()))
    return {
        "episodes": n,
        "errors": int(len(g) - n),
        "spawned": int(spawned.sum()),
        "admissible": int(adm.sum()),
        "inadmissible": int(n - adm.sum()),
        "collisions": int(hit.sum()),
        "with_pursuer": int((hit & with_pursuer).sum()),
        "collision_rate": float(hit.sum() / adm.sum()) if adm.sum() else float("nan"),
        "collision_ci_low": lo,
        "collision_ci_high": hi,
        "closest_m": float(finite.min()) if len(finite) else float("nan"),
        "median_closest_m": float(np.median(finite)) if len(finite) else float("nan"),
    }


def summarise_campaign(table: pd.DataFrame, labels: tuple[str, ...] | list[str],
                       planners: tuple[str, ...] | list[str]) -> pd.DataFrame:
    """One row per scenario x planner (in the given orders) plus an ``all`` row per planner."""
    rows = []
    for label in [*labels, "all"]:
        for planner in planners:
            mask = table["planner"] == planner
            if label != "all":
                mask &= table["scenario"] == label
            if mask.any():
                rows.append({"scenario": label, "planner": planner, **_row(table[mask])})
    return pd.DataFrame(rows)


def campaign_markdown(summary: pd.DataFrame) -> str:
    """The summary as Markdown, with the interval folded into the rate's cell."""
    view = summary.copy()
    view["collision_rate [95% CI]"] = [
        "–" if math.isnan(r) else f"{r:.2f} [{lo:.2f}, {hi:.2f}]"
        for r, lo, hi in zip(view["collision_rate"], view["collision_ci_low"], view["collision_ci_high"])]
    view = view.drop(columns=["collision_rate", "collision_ci_low", "collision_ci_high"])
    cols = list(view.columns)
    cols.insert(cols.index("with_pursuer") + 1, cols.pop())
    names = {"closest_m": "closest [m]", "median_closest_m": "median closest [m]"}
    return to_markdown(view[cols].rename(columns=names))
