"""The traffic density sweep of ``occsim paper``: what background traffic costs each planner.
One table row per scenario x planner x density scale (every flow's rate and initial density
times ``traffic.density_scale``; 0 is an empty road), and a figure of five panels against it:
progress, time to goal, longest standstill, collision rate and the hybrid's or baseline's
replanning time."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from occsim.batch.outputs import atomic_write_bytes
from occsim.reporting.d_obs_sweep import order_rows
from occsim.reporting.figures import sweep_figure
from occsim.reporting.report import to_markdown

#: the runs table's column of the swept scale
DENSITY = "param.traffic.density_scale"
TABLE_MD = "density_sweep.md"
TABLE_CSV = "density_sweep.csv"
FIGURE = "sweep_traffic_density_scale.png"
#: the figure's panels (``sweep_figure`` metrics)
METRICS = ("progress_m", "time_to_goal_s", "max_standstill_s", "collided", "replan_ms_median")

#: the table's columns: per cell, the mean progress [m], the share of runs that reached the goal
#: and their mean time to it [s], the longest standstill before the goal [s], collisions, the
#: median of the runs' median replanning times [ms] and the mean of the most vehicles observed
#: at once
COLUMNS = ["scenario", "planner", "density_scale", "runs", "progress_m", "goal_rate", "time_to_goal_s",
           "max_standstill_s", "collisions", "replan_ms_median", "observed_max"]


def density_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The ok runs grouped by scenario x planner x density scale (``COLUMNS``), scenarios in
    grid order, planners in paper order, densities ascending."""
    ok = runs[(runs["status"] == "ok") & runs[DENSITY].notna()] if DENSITY in runs else runs.iloc[0:0]
    rows = []
    for (scenario, planner, scale), g in ok.groupby(["scenario", "planner", DENSITY], sort=False):
        goal = g["goal_reached"].astype(bool)
        times = pd.to_numeric(g["time_to_goal_s"], errors="coerce")[goal.to_numpy()]
        replan = pd.to_numeric(g.get("replan_ms_median", pd.Series(dtype=float)), errors="coerce")
        rows.append({"scenario": scenario, "planner": planner, "density_scale": float(scale), "runs": len(g),
                     "progress_m": float(g["progress_m"].astype(float).mean()), "goal_rate": float(goal.mean()),
                     "time_to_goal_s": float(times.mean()) if times.notna().any() else float("nan"),
                     "max_standstill_s": float(g["max_standstill_s"].astype(float).max()),
                     "collisions": int(g["collided"].astype(bool).sum()),
                     "replan_ms_median": float(replan.median()) if replan.notna().any() else float("nan"),
                     "observed_max": float(g["observed_max"].astype(float).mean())})
    return order_rows(pd.DataFrame(rows, columns=COLUMNS), list(dict.fromkeys(ok["scenario"])), "density_scale")


def write_density_sweep(runs: pd.DataFrame, out_dir: Path, figures_dir: Path) -> tuple[pd.DataFrame, list[Path]]:
    """``density_sweep.md`` / ``.csv`` in ``out_dir`` and the figure in ``figures_dir``."""
    table = density_table(runs)
    out_dir = Path(out_dir)
    atomic_write_bytes(out_dir / TABLE_MD, to_markdown(table).encode())
    atomic_write_bytes(out_dir / TABLE_CSV, table.to_csv(index=False).encode())
    paths = []
    if len(table):
        paths.append(sweep_figure(runs, DENSITY, Path(figures_dir) / FIGURE, metrics=METRICS))
    return table, paths
