"""``occsim paper``: the paper reproduction — batch, summary table, findings, figures,
animations and a generated README in ``results/paper/``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from occsim.batch.runner import TRACES, BatchResult, run_batch, scene_path, trace_path
from occsim.reporting.d_obs_sweep import FIGURE as D_OBS_FIGURE, TABLE_MD as D_OBS_MD, write_d_obs_sweep
from occsim.reporting.density_sweep import TABLE_MD as DENSITY_MD, write_density_sweep
from occsim.reporting.figures import PLANNER_ORDER, velocity_figures
from occsim.reporting.findings import findings_frame
from occsim.batch.grid import Experiment, load_experiment
from occsim.batch.outputs import atomic_write_bytes
from occsim.reporting.report import markdown_view, to_markdown, write_report
from occsim.scenarios.catalogue import experiment_path

PAPER_TOML = experiment_path("paper")
SWEEP_TOML = experiment_path("density_sweep")
D_OBS_TOML = experiment_path("d_obs_sweep")
DEFAULT_OUT = Path("results") / "paper"
FIGURES = "figures"


@dataclass(frozen=True, eq=False)
class PaperResult:
    """Attributes:
        out_dir: the output folder.
        batches: the main batch and (if run) the density sweep's and the d_obs sweep's, in
            that order.
        summary: grouped summary of the main batch.
        findings: the paper's qualitative findings with their status.
        figures: every image written (PNG and GIF), relative to ``out_dir``.
    """

    out_dir: Path
    batches: tuple[BatchResult, ...]
    summary: pd.DataFrame
    findings: pd.DataFrame
    figures: tuple[Path, ...]


def animate_run(experiment: Experiment, out_dir: Path, run_id: str, path: Path) -> Path:
    """Draw a run from its kept trace and scene (no simulation: the worker recorded them)."""
    from occsim.reporting.animation import animate, building_polygons
    from occsim.batch.grid import load_scenario_values
    from occsim.scenarios.network_check import cached_network

    spec = next(r for r in experiment.runs if r.run_id == run_id)
    sc = load_scenario_values(spec.scenario_path, spec.overrides)
    trace = pd.read_parquet(trace_path(out_dir, run_id))
    scene = pd.read_parquet(scene_path(out_dir, run_id))
    return animate(trace, scene, cached_network(sc.net_file), path, building_polygons(sc.additional_files),
                   title=f"{spec.scenario} / {spec.planner}", ego_size=(sc.ego.length_m, sc.ego.width_m),
                   sensor_range_m=sc.sensor.range_m)


def animations(experiment: Experiment, runs: pd.DataFrame, out_dir: Path) -> list[Path]:
    """One GIF per scenario in ``animate`` and per planner with a kept scene (hybrid and
    baseline when they ran, otherwise naive)."""
    paths = []
    ok = runs[runs["status"] == "ok"].set_index("run_id")
    for scenario in experiment.animate:
        kept = {r.planner: r.run_id for r in experiment.runs
                if r.scenario == scenario and r.keep_scene and r.run_id in ok.index
                and scene_path(out_dir, r.run_id).exists()}
        chosen = [p for p in ("hybrid", "baseline") if p in kept] or [p for p in ("naive",) if p in kept]
        for planner in chosen:
            paths.append(animate_run(experiment, out_dir, kept[planner],
                                     out_dir / FIGURES / f"episode_{scenario}_{planner}.gif"))
    return paths


#: bird's-eye snapshots with the hidden set and danger zone (paper Fig. 8): scenario, planner,
#: times [s]; drawn when the experiment runs that pair
SNAPSHOTS = (("junction_pass", "hybrid", (3.0, 4.5, 5.5)), ("junction_yield", "hybrid", (3.0, 4.0, 6.0)))


def snapshots(experiment: Experiment, out_dir: Path) -> list[Path]:
    """Draw ``SNAPSHOTS`` for the pairs the experiment ran (first seed). The hidden set and
    the danger zone are not in the traces, so each is simulated once more, in this process
    (the batch's workers are closed by now)."""
    from occsim.batch.grid import load_scenario_values
    from occsim.reporting.snapshots import snapshot_figure

    paths = []
    for scenario, planner, times in SNAPSHOTS:
        spec = next((r for r in experiment.runs if r.scenario == scenario and r.planner == planner), None)
        if spec is None:
            continue
        sc = load_scenario_values(spec.scenario_path, spec.overrides)
        paths.append(snapshot_figure(sc, spec.planner, times, out_dir / FIGURES / f"snapshot_{scenario}_{planner}.png",
                                     title=f"{scenario} / {planner}", seed=spec.seed))
    return paths


#: the scenario families measured against the line-of-sight stopping bound
SIGHT_FAMILIES = ("summit",)


def sight_bounds(experiment: Experiment, runs: pd.DataFrame, out_dir: Path) -> tuple[pd.DataFrame, list[Path]]:
    """For every summit-family scenario of the experiment: its hybrid and baseline runs with a
    kept trace against the line-of-sight stopping bound of its network (one row per run) and
    one figure per scenario (the lowest seed's traces)."""
    from occsim.batch.grid import load_scenario_values
    from occsim.reporting.sight_bound import SIGHT_COLUMNS, scenario_bound, sight_figure, sight_row

    ok = runs[runs["status"] == "ok"].set_index("run_id")
    rows, paths = [], []
    picked: dict[str, dict[str, tuple[pd.DataFrame, float]]] = {}
    bounds: dict[str, object] = {}
    for spec in sorted(experiment.runs, key=lambda r: r.seed):
        if (not spec.scenario.startswith(SIGHT_FAMILIES) or spec.planner == "naive"
                or spec.run_id not in ok.index or not trace_path(out_dir, spec.run_id).exists()):
            continue
        if spec.scenario not in bounds:
            sc = load_scenario_values(spec.scenario_path, spec.overrides)
            bounds[spec.scenario] = (scenario_bound(sc), sc)
        bound, sc = bounds[spec.scenario]
        trace = pd.read_parquet(trace_path(out_dir, spec.run_id))
        summary = {k: (None if isinstance(v, float) and pd.isna(v) else v) for k, v in ok.loc[spec.run_id].items()}
        summary.update(scenario=spec.scenario, planner=spec.planner, seed=spec.seed)
        row = sight_row(trace, summary, bound, float(bound.speed_mps.max()))
        rows.append(row)
        picked.setdefault(spec.scenario, {}).setdefault(spec.planner, (trace, row["until_s"]))
    for scenario, traces in picked.items():
        paths.append(sight_figure({p: tr for p, (tr, _) in traces.items()}, bounds[scenario][0],
                                  f"{scenario}: speed against the line-of-sight stopping bound",
                                  out_dir / FIGURES / f"sight_{scenario}.png",
                                  until={p: u for p, (_, u) in traces.items()}))
    return pd.DataFrame(rows, columns=SIGHT_COLUMNS), paths


def code_version() -> str:
    """``git describe`` of the source tree the job ran on ("unknown" outside a checkout, e.g.
    an installed copy)."""
    import subprocess

    # Only a source checkout (<root>/occsim/ next to <root>/.git) is described: an installed
    # copy lives in site-packages, which may sit inside some unrelated repository.
    root = Path(__file__).resolve().parents[2]
    if not ((root / ".git").exists() and (root / "pyproject.toml").is_file()):
        return "unknown"
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty"], cwd=root, capture_output=True,
                             text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() if out.returncode == 0 and out.stdout.strip() else "unknown"


def failures(runs: pd.DataFrame) -> list[tuple[str, int, str]]:
    """(planner, number of runs, message) for every distinct error, planners in paper order."""
    err = runs[runs["status"] != "ok"]
    counts = err.groupby(["planner", "error"], sort=False).size()
    order = {p: k for k, p in enumerate(PLANNER_ORDER)}
    return sorted(((p, int(n), msg) for (p, msg), n in counts.items()), key=lambda x: order.get(x[0], 9))


def readme_text(experiment: Experiment, batch: BatchResult, summary: pd.DataFrame, findings: pd.DataFrame,
                figures: list[Path], out_dir: Path, sweep: BatchResult | None,
                sight: pd.DataFrame | None = None, d_obs: BatchResult | None = None,
                d_obs_table: pd.DataFrame | None = None, density_table: pd.DataFrame | None = None) -> str:
    runs = batch.table
    lines = ["# Paper reproduction (generated by `occsim paper`)", "",
             f"{experiment.description}".strip(), "",
             f"{len(runs)} runs: {int((runs['status'] == 'ok').sum())} ok, {batch.errors} errors, "
             f"code `{code_version()}`. Regenerate with `occsim paper`; raw rows in `runs.parquet`, "
             "grouped numbers in `summary.csv`.", ""]
    failed = failures(runs)
    if failed:
        lines += ["**Runs without results:**", ""]
        lines += [f"- `{p}` ({n} run{'s' if n > 1 else ''}): {msg}" for p, n, msg in failed]
        lines.append("")
    lines += ["## The paper's findings", "", to_markdown(findings), "",
              "## Summary per scenario x planner", "",
              "Collision rate with a 95% Wilson interval; planning time [ms]: median of the runs' "
              "medians, the worst run's 95th percentile, and the maximum (replanning steps).", "",
              to_markdown(markdown_view(summary.drop(columns=["error"], errors="ignore"))), ""]
    rel = [p.relative_to(out_dir) for p in figures]
    velocity = [p for p in rel if p.name.startswith("velocity_") and p.name != "velocity_all.png"]
    if velocity:
        lines += ["## Velocity vs progress (paper Figs. 5, 7, 10)", ""]
        lines += [f"![{p.stem}]({p.as_posix()})" for p in velocity]
        lines.append("")
    sights = [p for p in rel if p.name.startswith("sight_")]
    if sight is not None and len(sight):
        lines += ["## Speed against the line-of-sight stopping bound (summit family)", "",
                  "The bound is computed from the network's 3-D lane shape alone: the ego must be able "
                  "to stop short of anything it cannot see (a target `h_min` above the road, the sensor at "
                  "its height), one planning step late, braking at its limit. Figures over the ticks before "
                  "a hidden vehicle is first seen (`until_s`): `ratio` is the run's lowest speed where the "
                  "bound binds over the bound's lowest, `max_excess_mps` how far it ever is above the bound "
                  "(<= 0: never), `max_decel_mps2` its strongest braking, and the plan-consistency counts "
                  "of `summary.json` (before the first sighting, then over the whole run).", "",
                  to_markdown(sight), ""]
        lines += [f"![{p.stem}]({p.as_posix()})" for p in sights] + [""]
    snaps = [p for p in rel if p.name.startswith("snapshot_")]
    if snaps:
        lines += ["## Snapshots with the hidden set and danger zone (paper Fig. 8)", "",
                  "Red: the tracked hidden set; hatched: where a pursuer's rear at the lane's top speed "
                  "would be in the danger zone of the ego's state (no evasive manoeuvre escapes it). The "
                  "plan is safe while the two stay apart.", ""]
        lines += [f"![{p.stem}]({p.as_posix()})" for p in snaps] + [""]
    gifs = [p for p in rel if p.suffix == ".gif"]
    if gifs:
        lines += ["## Episodes (bird's-eye)", ""] + [f"![{p.stem}]({p.as_posix()})" for p in gifs] + [""]
    sweeps = [p for p in rel if p.name.startswith("sweep_") and p.name != D_OBS_FIGURE]
    if sweeps:
        lines += ["## Traffic density sweep", ""]
        if sweep is not None:
            lines += [f"{sweep.table.shape[0]} runs in `{sweep.out_dir.relative_to(out_dir).as_posix()}/`: every "
                      "flow's rate and initial density times `traffic.density_scale` (0: an empty road). "
                      "Per scenario x planner x scale: mean progress [m], share of runs at the goal and their "
                      "mean time to it [s], the longest standstill before the goal [s], collisions, the median "
                      "replanning time [ms] and the most vehicles observed at once (mean over seeds). Also in "
                      f"`{DENSITY_MD}`.", ""]
        if density_table is not None and len(density_table):
            lines += [to_markdown(density_table), ""]
        lines += [f"![{p.stem}]({p.as_posix()})" for p in sweeps] + [""]
    if d_obs is not None and d_obs_table is not None:
        lines += ["## The braking bound of observed vehicles (d_obs sweep)", "",
                  f"{d_obs.table.shape[0]} runs in `{d_obs.out_dir.relative_to(out_dir).as_posix()}/` "
                  f"({d_obs.errors} errors): both overtaking variants under `odd.d_obs` [m/s²] from 0 (the "
                  "truck never brakes) to d_max = 8, where the built-ins state the paper's 0.5. `completed`: "
                  "share of the runs that completed the overtake; `overtake_time_s`: time to pass (the first "
                  "time the ego is back in its lane ahead of the truck) [s]; `min_gap_to_pursuer_m`: closest "
                  f"approach to the oncoming pursuer [m]. Also in `{D_OBS_MD}`.", "",
                  to_markdown(d_obs_table), ""]
        lines += [f"![{p.stem}]({p.as_posix()})" for p in rel if p.name == D_OBS_FIGURE] + [""]
    return "\n".join(lines)


def run_paper(runner, out_dir: Path = DEFAULT_OUT, experiment_path: Path = PAPER_TOML,
              sweep_path: Path | None = SWEEP_TOML, d_obs_path: Path | None = D_OBS_TOML, *,
              progress: bool = True, animate: bool = True, fresh: bool = False) -> PaperResult:
    """Runs the paper experiment (and the density and d_obs sweeps, each unless its path is
    None) and writes everything. Error rows from an earlier invocation are retried, so
    results appear as soon as a planner lands.

    ``runner`` is a ``ProcessRunner`` or ``DaskRunner``, shared by every batch."""
    out_dir = Path(out_dir)
    experiment = load_experiment(experiment_path)
    sweep_exp = load_experiment(sweep_path) if sweep_path is not None else None
    d_obs_exp = load_experiment(d_obs_path) if d_obs_path is not None else None
    with runner:  # one set of workers for every batch: kernels compile once per worker
        batch = run_batch(experiment, out_dir, runner, retry_errors=True, fresh=fresh, progress=progress)
        batches = [batch]
        sweep = None
        if sweep_exp is not None:
            sweep = run_batch(sweep_exp, out_dir / "density_sweep", runner, retry_errors=True, fresh=fresh,
                              progress=progress)
            batches.append(sweep)
        d_obs = None
        if d_obs_exp is not None:
            d_obs = run_batch(d_obs_exp, out_dir / "d_obs_sweep", runner, retry_errors=True, fresh=fresh,
                              progress=progress)
            batches.append(d_obs)
    summary, _ = write_report(batch.table, out_dir)
    sight, sight_paths = sight_bounds(experiment, batch.table, out_dir)
    atomic_write_bytes(out_dir / "sight_bound.csv", sight.to_csv(index=False).encode())
    findings = findings_frame(summary, sight, batch.table)
    atomic_write_bytes(out_dir / "findings.md", to_markdown(findings).encode())
    figures = velocity_figures(batch.table, out_dir / TRACES, out_dir / FIGURES) + sight_paths
    density = None
    if sweep is not None:
        write_report(sweep.table, sweep.out_dir)
        density, density_paths = write_density_sweep(sweep.table, out_dir, out_dir / FIGURES)
        figures += density_paths
    d_obs_table = None
    if d_obs is not None:
        write_report(d_obs.table, d_obs.out_dir)
        d_obs_table, d_obs_paths = write_d_obs_sweep(d_obs.table, out_dir, out_dir / FIGURES)
        figures += d_obs_paths
    if animate:
        figures += snapshots(experiment, out_dir)
        figures += animations(experiment, batch.table, out_dir)
    readme = readme_text(experiment, batch, summary, findings, figures, out_dir, sweep, sight, d_obs, d_obs_table,
                         density)
    atomic_write_bytes(out_dir / "README.md", readme.encode())
    return PaperResult(out_dir, tuple(batches), summary, findings, tuple(figures))
