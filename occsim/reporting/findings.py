"""The paper's qualitative findings (docs/DESIGN.md §5.2) checked against a grouped summary.

Each check compares planners on one scenario family (a built-in name with or without
``_traffic``); a check whose planners have no successful runs is reported as pending, never
as passed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pandas as pd


@dataclass(frozen=True)
class Finding:
    """Attributes:
        scenario: scenario (as named in the grid).
        claim: what the paper found, in words.
        holds: True / False, or None while a planner it needs has no successful run.
        evidence: the numbers it was decided on.
    """

    scenario: str
    claim: str
    holds: bool | None
    evidence: str


def _value(summary: pd.DataFrame, scenario: str, planner: str, column: str) -> float:
    rows = summary[(summary["scenario"] == scenario) & (summary["planner"] == planner) & (summary["ok"] > 0)]
    if not len(rows) or column not in rows:
        return float("nan")
    return float(rows[column].astype(float).mean())


def _compare(summary, scenario, column, claim, unit) -> Finding:
    h, b = (_value(summary, scenario, p, column) for p in ("hybrid", "baseline"))
    if math.isnan(h) or math.isnan(b):
        return Finding(scenario, claim, None, "needs ok runs of hybrid and baseline")
    return Finding(scenario, claim, h > b, f"hybrid {h:.1f} {unit} vs baseline {b:.1f} {unit}")


def _both(summary, scenario, column, hybrid_ok, baseline_ok, claim, what) -> Finding:
    """A claim on one column for both planners (each with its own test)."""
    h, b = (_value(summary, scenario, p, column) for p in ("hybrid", "baseline"))
    if math.isnan(h) or math.isnan(b):
        return Finding(scenario, claim, None, "needs ok runs of hybrid and baseline")
    return Finding(scenario, claim, bool(hybrid_ok(h) and baseline_ok(b)),
                   f"{what}: hybrid {h:.2f}, baseline {b:.2f}")


def check_findings(summary: pd.DataFrame) -> list[Finding]:
    """Findings for every scenario of the summary that belongs to a paper scenario family."""
    out: list[Finding] = []
    for scenario in dict.fromkeys(summary["scenario"]):
        family = scenario.removesuffix("_traffic")
        if family.startswith("summit"):
            out.append(_compare(summary, scenario, "speed_at_crest_mps",
                                "hybrid keeps a higher speed over the crest than the baseline", "m/s"))
        elif family == "junction_pass":
            out.append(_both(summary, scenario, "stopped_before_junction_rate", lambda h: h < 0.5,
                             lambda b: b > 0.5, "hybrid passes without stopping while the baseline stops "
                             "before the junction", "stops before the junction"))
        elif family == "junction_yield":
            out.append(_both(summary, scenario, "stopped_before_junction_rate", lambda h: h > 0.5,
                             lambda b: True, "hybrid stops before the junction for the pursuer",
                             "stops before the junction"))
            out.append(_both(summary, scenario, "goal_rate", lambda h: h > 0.5, lambda b: True,
                             "hybrid then proceeds to the goal once the pursuer has passed", "goal rate"))
        elif family == "overtake_complete":
            out.append(_both(summary, scenario, "overtake_completed_rate", lambda h: h > 0.5, lambda b: b < 0.5,
                             "hybrid completes the overtake while the baseline stays behind the truck",
                             "overtakes completed"))
        elif family == "overtake_abort":
            out.append(_both(summary, scenario, "max_lateral_m", lambda h: h > 1.0, lambda b: b < 0.5,
                             "hybrid edges out towards the oncoming lane (then aborts) while the baseline "
                             "stays in its lane", "largest lateral offset [m]"))
        else:
            continue
        for planner in ("hybrid", "baseline"):
            n = _value(summary, scenario, planner, "ok")
            hits = _value(summary, scenario, planner, "collisions")
            claim = f"{planner} never collides"
            if math.isnan(n):
                out.append(Finding(scenario, claim, None, f"no ok runs of {planner}"))
            else:
                out.append(Finding(scenario, claim, hits == 0, f"{int(hits)} collisions in {int(n)} runs"))
    return out


def naive_collision_finding(summary: pd.DataFrame) -> Finding:
    """The naive planner (unseen space treated as empty) must collide somewhere."""
    naive = summary[(summary["planner"] == "naive") & (summary["ok"] > 0)]
    if not len(naive):
        return Finding("all", "naive collides in adversarial runs", None, "no ok naive runs")
    hits, n = int(naive["collisions"].sum()), int(naive["ok"].sum())
    return Finding("all", "naive collides in adversarial runs", hits > 0, f"{hits} collisions in {n} runs")


#: the scenarios whose hybrid runs must meet the line-of-sight figures (issue 19)
SIGHT_SCENARIOS = ("summit", "summit_obstacle")
#: the lowest speed over the crest, as a share of the bound's lowest, that the hybrid keeps
SIGHT_RATIO_MIN = 0.85
#: the hardest braking [m/s^2] the hybrid may use before a hidden vehicle is seen
COMFORT_DECEL = 4.0


def sight_findings(sight: pd.DataFrame | None) -> list[Finding]:
    """The hybrid against the line-of-sight stopping bound (``reporting/sight_bound.py``),
    on the ticks before a hidden vehicle is first seen: slow enough (never above the bound),
    not needlessly slow (lowest speed over the crest), by plan (braking no harder than
    ``COMFORT_DECEL``, no plan given up with nothing unforeseen)."""
    out: list[Finding] = []
    if sight is None or not len(sight):
        return out
    for scenario in SIGHT_SCENARIOS:
        rows = sight[(sight["scenario"] == scenario) & (sight["planner"] == "hybrid")]
        if not len(rows):
            continue
        ratio, excess = float(rows["ratio"].min()), float(rows["max_excess_mps"].max())
        decel = float(rows["max_decel_mps2"].max())
        unforeseen = float(rows["unforeseen_before_seen"].max())
        failures = float(rows["verify_failures_before_seen"].max())
        out += [
            Finding(scenario, f"hybrid's lowest speed over the crest is at least {SIGHT_RATIO_MIN} of the "
                    "line-of-sight bound's", ratio >= SIGHT_RATIO_MIN,
                    f"{float(rows['lowest_speed_mps'].min()):.2f} of {float(rows['bound_lowest_mps'].min()):.2f} "
                    f"m/s: {ratio:.3f}"),
            Finding(scenario, "hybrid is never above the line-of-sight bound", excess <= 1e-6,
                    f"largest excess {excess:.2f} m/s"),
            Finding(scenario, f"hybrid brakes no harder than {COMFORT_DECEL:g} m/s^2 until a hidden vehicle "
                    "is seen", decel <= COMFORT_DECEL + 1e-9, f"hardest {decel:.2f} m/s^2"),
            Finding(scenario, "hybrid gives no plan up and spends no ClosedLoop tick with nothing unforeseen "
                    "until a hidden vehicle is seen", unforeseen == 0 and failures == 0,
                    f"{int(failures)} verification failures, {int(unforeseen)} unforeseen ClosedLoop ticks"),
        ]
    return out


#: what identifies a run's outcome for the traffic findings (rounded to the centimetre)
SIGNATURE = ("progress_m", "closed_loop_ticks", "min_speed_mps", "mean_speed_mps", "ticks")


def _signature(row) -> tuple:
    return tuple(round(float(row[c]), 2) if pd.notna(row[c]) else None for c in SIGNATURE if c in row)


def traffic_findings(runs: pd.DataFrame | None, planner: str = "hybrid") -> list[Finding]:
    """Issue 20's must-show on every ``_traffic`` scenario of the runs table: the planner's
    runs differ between seeds, and the variant differs from the one without traffic (some
    seed's run does, by ``SIGNATURE``); pending with fewer than two successful seeds or no run
    without traffic."""
    out: list[Finding] = []
    if runs is None or not len(runs):
        return out
    ok = runs[(runs["planner"] == planner) & (runs["status"] == "ok")] if "status" in runs else runs[runs["planner"] == planner]
    for scenario in dict.fromkeys(s for s in runs["scenario"] if str(s).endswith("_traffic")):
        rows = ok[ok["scenario"] == scenario]
        sigs = [_signature(r) for _, r in rows.iterrows()]
        claim = f"{planner}'s runs differ between seeds"
        if len(sigs) < 2:
            out.append(Finding(scenario, claim, None, f"{len(sigs)} ok seed(s)"))
        else:
            n = len(set(sigs))
            out.append(Finding(scenario, claim, n == len(sigs), f"{n} distinct outcomes in {len(sigs)} seeds"))
        base = ok[ok["scenario"] == scenario.removesuffix("_traffic")]
        # the variant differs when some seed does: traffic that never meets the ego (oncoming
        # cars on a straight road) rightly changes nothing in a seed; the evidence says how many
        claim = f"{planner}'s runs with traffic differ from the run without"
        if not len(base) or not sigs:
            out.append(Finding(scenario, claim, None, "no ok run without traffic, or none with it"))
        else:
            without = {_signature(r) for _, r in base.iterrows()}
            same = sum(s in without for s in sigs)
            out.append(Finding(scenario, claim, same < len(sigs),
                               f"{same} of {len(sigs)} seeds equal to the run without"))
    return out


def findings_frame(summary: pd.DataFrame, sight: pd.DataFrame | None = None,
                   runs: pd.DataFrame | None = None) -> pd.DataFrame:
    items = (check_findings(summary) + sight_findings(sight) + traffic_findings(runs)
             + [naive_collision_finding(summary)])
    return pd.DataFrame([{"scenario": f.scenario, "claim": f.claim,
                          "holds": "pending" if f.holds is None else ("yes" if f.holds else "NO"),
                          "evidence": f.evidence} for f in items])
