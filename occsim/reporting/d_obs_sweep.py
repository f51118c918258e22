"""The d_obs sweep of ``occsim paper``: what the observed-vehicle braking bound costs the
overtake. One table row per scenario x planner x d_obs, and a figure of three panels against
d_obs: overtake completed, time to pass and closest approach to the pursuer."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from occsim.batch.outputs import atomic_write_bytes
from occsim.reporting.figures import PLANNER_ORDER, new_figure, planner_style
from occsim.reporting.report import to_markdown

#: the runs table's column of the swept bound [m/s^2]
D_OBS = "param.odd.d_obs"
TABLE_MD = "d_obs_sweep.md"
TABLE_CSV = "d_obs_sweep.csv"
FIGURE = "sweep_d_obs.png"

#: the table's columns: completed is the share of the cell's runs that completed the overtake
#: (0/1 with one seed), overtake_time_s the mean time to pass over the runs that did [s],
#: min_gap_to_pursuer_m the closest approach to the pursuer over the cell's runs [m]
COLUMNS = ["scenario", "planner", "d_obs", "runs", "completed", "overtake_time_s", "min_gap_to_pursuer_m",
           "collisions"]

#: one marker and line style per scenario, so that scenario x planner lines tell apart
_SCENARIO_STYLE = (("o", "-"), ("s", "--"), ("^", ":"), ("D", "-."))


def _order(planner: str) -> int:
    return PLANNER_ORDER.index(planner) if planner in PLANNER_ORDER else len(PLANNER_ORDER)


def d_obs_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The ok runs grouped by scenario x planner x d_obs (``COLUMNS``), scenarios in grid
    order, planners in paper order, d_obs ascending."""
    ok = runs[(runs["status"] == "ok") & runs[D_OBS].notna()] if D_OBS in runs else runs.iloc[0:0]
    scenarios = list(dict.fromkeys(ok["scenario"]))
    rows = []
    for (scenario, planner, d_obs), g in ok.groupby(["scenario", "planner", D_OBS], sort=False):
        done = g["overtake_completed"].map(lambda v: bool(v) if v is not None and v == v else False)
        times = pd.to_numeric(g["overtake_time_s"], errors="coerce")[done.to_numpy()]
        gaps = pd.to_numeric(g["min_gap_to_pursuer_m"], errors="coerce")
        rows.append({"scenario": scenario, "planner": planner, "d_obs": float(d_obs), "runs": len(g),
                     "completed": float(done.mean()),
                     "overtake_time_s": float(times.mean()) if times.notna().any() else float("nan"),
                     "min_gap_to_pursuer_m": float(gaps.min()) if gaps.notna().any() else float("nan"),
                     "collisions": int(g["collided"].astype(bool).sum())})
    return order_rows(pd.DataFrame(rows, columns=COLUMNS), scenarios, "d_obs")


def order_rows(table: pd.DataFrame, scenarios: list[str], value: str) -> pd.DataFrame:
    """A sweep table's rows with scenarios in ``scenarios`` order, planners in paper order and
    the swept ``value`` column ascending."""
    if not len(table):
        return table
    key = table.assign(_s=table["scenario"].map(scenarios.index), _p=table["planner"].map(_order))
    return table.loc[key.sort_values(["_s", "_p", value], kind="stable").index].reset_index(drop=True)


def d_obs_figure(table: pd.DataFrame, path: Path) -> Path:
    """Three panels against d_obs, one line per scenario x planner (colour: planner; marker
    and line style: scenario): overtake completed, time to pass [s] (no point where the
    overtake did not complete), closest approach to the pursuer [m]."""
    panels = (("completed", "overtake completed (share of runs)"), ("overtake_time_s", "time to pass [s]"),
              ("min_gap_to_pursuer_m", "closest approach to the pursuer [m]"))
    fig = new_figure(13.5, 3.8)
    first = fig.add_subplot(1, 3, 1)
    axes = [first] + [fig.add_subplot(1, 3, k + 1, sharex=first) for k in (1, 2)]
    scenarios = list(dict.fromkeys(table["scenario"]))
    for (scenario, planner), g in table.groupby(["scenario", "planner"], sort=False):
        marker, linestyle = _SCENARIO_STYLE[scenarios.index(scenario) % len(_SCENARIO_STYLE)]
        style = planner_style(planner)
        for ax, (col, _) in zip(axes, panels):
            ax.plot(g["d_obs"].to_numpy(dtype=float), g[col].to_numpy(dtype=float), marker=marker,
                    linestyle=linestyle, color=style["color"], label=f"{scenario} / {style['label']}")
    for ax, (col, label) in zip(axes, panels):
        ax.set_xlabel("d_obs [m/s²]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if col == "completed":
            ax.set_ylim(-0.05, 1.05)
        else:
            ax.set_ylim(bottom=0)
    if len(table):
        axes[0].legend(fontsize=7, loc="best")
    fig.suptitle("overtaking against the braking bound of observed vehicles (d_obs)", fontsize=10)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


def write_d_obs_sweep(runs: pd.DataFrame, out_dir: Path, figures_dir: Path) -> tuple[pd.DataFrame, list[Path]]:
    """``out_dir/d_obs_sweep.md`` and ``.csv`` (the table) and ``figures_dir/sweep_d_obs.png``
    (only when some run is ok); returns the table and the figures written."""
    table = d_obs_table(runs)
    out_dir = Path(out_dir)
    atomic_write_bytes(out_dir / TABLE_CSV, table.to_csv(index=False).encode())
    atomic_write_bytes(out_dir / TABLE_MD, to_markdown(table).encode())
    paths = [d_obs_figure(table, Path(figures_dir) / FIGURE)] if len(table) else []
    return table, paths
