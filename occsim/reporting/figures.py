"""Static figures from a batch: velocity vs progress per scenario (the paper's Figs. 5, 7, 10)
and sweep plots. Drawn on Agg canvases (no pyplot state, no display needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

# One colour per planner throughout (hybrid the paper's method, baseline the FRS avoidance).
PLANNER_STYLE = {
    "hybrid": {"color": "#1f77b4", "linestyle": "-", "label": "hybrid game"},
    "baseline": {"color": "#ff7f0e", "linestyle": "-", "label": "FRS baseline"},
    "naive": {"color": "#7f7f7f", "linestyle": "--", "label": "naive"},
}
PLANNER_ORDER = ("hybrid", "baseline", "naive")


def new_figure(width_in: float, height_in: float):
    """A Figure bound to an Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_in, height_in), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def planner_style(planner: str) -> dict:
    """Colour, line style and legend label of a planner (black dotted for a plug-in)."""
    return PLANNER_STYLE.get(planner, {"color": "black", "linestyle": ":", "label": planner})


def speed_of(trace: pd.DataFrame) -> np.ndarray:
    return np.hypot(trace["v_lon"].to_numpy(dtype=float), trace["v_lat"].to_numpy(dtype=float))


def draw_velocity_progress(ax, traces: dict[str, pd.DataFrame], title: str) -> None:
    """Speed [m/s] against progress along the route [m], one line per planner; a cross
    marks the first collision."""
    for planner in sorted(traces, key=lambda p: PLANNER_ORDER.index(p) if p in PLANNER_ORDER else 99):
        tr = traces[planner]
        progress = tr["s"].to_numpy(dtype=float) - float(tr["s"].iloc[0])
        v = speed_of(tr)
        ax.plot(progress, v, **planner_style(planner))
        hit = np.flatnonzero(tr["collided"].to_numpy(dtype=bool))
        if len(hit):
            ax.plot(progress[hit[0]], v[hit[0]], marker="x", markersize=10, markeredgewidth=2,
                    color=planner_style(planner)["color"], linestyle="none")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("progress along route [m]")
    ax.set_ylabel("speed [m/s]")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    if traces:
        ax.legend(fontsize=8, loc="best")


def velocity_progress_figure(traces: dict[str, pd.DataFrame], title: str, path: Path) -> Path:
    fig = new_figure(6.0, 3.6)
    draw_velocity_progress(fig.add_subplot(), traces, title)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


def traces_by_scenario(runs: pd.DataFrame, traces_dir: Path) -> dict[str, dict[str, pd.DataFrame]]:
    """scenario -> planner -> one kept trace (the lowest seed of the group's first sweep point)."""
    out: dict[str, dict[str, pd.DataFrame]] = {}
    ok = runs[runs["status"] == "ok"]
    for (scenario, planner), g in ok.groupby(["scenario", "planner"], sort=False):
        for run_id in g.sort_values("seed", kind="stable")["run_id"]:
            path = Path(traces_dir) / f"{run_id}.parquet"
            if path.exists():
                out.setdefault(scenario, {})[planner] = pd.read_parquet(path)
                break
    return out


def velocity_figures(runs: pd.DataFrame, traces_dir: Path, out_dir: Path) -> list[Path]:
    """One ``velocity_<scenario>.png`` per scenario with kept traces, plus
    ``velocity_all.png`` with every scenario in a panel."""
    by_scenario = traces_by_scenario(runs, traces_dir)
    labels = runs.drop_duplicates("scenario").set_index("scenario")["variant"].to_dict()
    paths = []
    for scenario, traces in by_scenario.items():
        title = f"{scenario} ({labels.get(scenario, '')})" if labels.get(scenario) else scenario
        paths.append(velocity_progress_figure(traces, title, Path(out_dir) / f"velocity_{scenario}.png"))
    if by_scenario:
        n = len(by_scenario)
        cols = 2 if n > 1 else 1
        rows = (n + cols - 1) // cols
        fig = new_figure(5.0 * cols, 3.0 * rows)
        for k, (scenario, traces) in enumerate(by_scenario.items()):
            draw_velocity_progress(fig.add_subplot(rows, cols, k + 1), traces, scenario)
        path = Path(out_dir) / "velocity_all.png"
        fig.savefig(path)
        paths.append(path)
    return paths


def sweep_figure(runs: pd.DataFrame, param: str, path: Path,
                 metrics: tuple[str, ...] = ("progress_m", "collided")) -> Path:
    """Mean of each metric (columns) against a swept parameter, one row of panels per
    scenario and one line per planner; error bars span min to max over seeds, and
    ``collided`` becomes the collision rate."""
    col = param if param.startswith("param.") else f"param.{param}"
    ok = runs[(runs["status"] == "ok") & runs[col].notna()].copy()
    scenarios = list(dict.fromkeys(ok["scenario"]))
    fig = new_figure(4.5 * len(metrics), 2.8 * max(1, len(scenarios)))
    for i, scenario in enumerate(scenarios):
        sc = ok[ok["scenario"] == scenario]
        for k, metric in enumerate(metrics):
            ax = fig.add_subplot(len(scenarios), len(metrics), i * len(metrics) + k + 1)
            for planner, g in sc.groupby("planner", sort=False):
                stats = g.assign(_y=g[metric].astype(float)).groupby(col)["_y"].agg(["mean", "min", "max"])
                stats = stats.sort_index()
                style = planner_style(planner)
                ax.errorbar(stats.index.to_numpy(dtype=float), stats["mean"],
                            yerr=[stats["mean"] - stats["min"], stats["max"] - stats["mean"]], marker="o",
                            capsize=3, color=style["color"], linestyle=style["linestyle"], label=style["label"])
            ax.set_title(scenario, fontsize=9)
            ax.set_xlabel(col.removeprefix("param."))
            ax.set_ylabel("collision rate" if metric == "collided" else metric)
            if metric == "collided":
                ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


def sweep_figures(runs: pd.DataFrame, out_dir: Path) -> list[Path]:
    """A ``sweep_<key>.png`` for every parameter column that takes several numeric values."""
    paths = []
    for col in runs.columns:
        if not col.startswith("param."):
            continue
        values = pd.to_numeric(runs[col], errors="coerce").dropna()
        if values.nunique() > 1 and runs.loc[runs["status"] == "ok", col].notna().any():
            name = col.removeprefix("param.").replace(".", "_")
            paths.append(sweep_figure(runs, col, Path(out_dir) / f"sweep_{name}.png"))
    return paths
