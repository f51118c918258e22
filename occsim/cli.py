"""The ``occsim`` command. This is the only place where configuration layers are merged
(scenario file < --set overrides < command-line flags)."""

from __future__ import annotations

import argparse
import contextlib
import math
import shutil
import sys
from pathlib import Path

from occsim.errors import OccsimInputError

# SUMO's --seed is a C int; it refuses anything outside this range at start-up
SEED_MIN, SEED_MAX = -(2 ** 31), 2 ** 31 - 1


def _cmd_run(args: argparse.Namespace) -> int:
    from occsim.episode.loop import run_episode
    from occsim.batch.outputs import write_run_outputs
    from occsim.planning.registry import parse_planner
    from occsim.scenarios.loader import load_scenario

    if not SEED_MIN <= args.seed <= SEED_MAX:
        raise OccsimInputError(f"--seed must be between {SEED_MIN} and {SEED_MAX} (SUMO's seed is a 32-bit "
                               f"integer), got {args.seed}")
    backend, gui = _backend_options(args)
    scenario = load_scenario(args.scenario, args.set or ())
    kind = parse_planner(args.planner)
    label = "".join(c if c.isalnum() or c in "_-" else "_" for c in kind)
    out = Path(args.out) if args.out else Path("runs") / f"{scenario.name}_{label}_s{args.seed}"
    fcd = out / "fcd.xml" if args.fcd else None
    created = not out.exists()
    top = out  # the outermost folder this run would create
    while not top.parent.exists():
        top = top.parent
    try:
        if fcd:
            out.mkdir(parents=True, exist_ok=True)
        result = run_episode(scenario, kind, seed=args.seed, fcd_file=fcd, backend=backend, gui=gui)
        write_run_outputs(out / "trace.parquet", result.trace, out / "summary.json", result.summary)
    except BaseException:
        if created:  # nothing half-written: a folder this run made goes with it
            shutil.rmtree(top, ignore_errors=True)
        raise
    s = result.summary
    print(f"{s['scenario']} [{s['planner']}, seed {s['seed']}]: progress {s['progress_m']:.1f} m in "
          f"{s['sim_time_s']:.1f} s, goal {'reached' if s['goal_reached'] else 'not reached'}, "
          f"{'COLLISION with ' + s['collision_with'] if s['collided'] else 'no collision'} -> {out}")
    return 0


def _backend_options(args: argparse.Namespace):
    """The SUMO backend and GUI options of ``occsim run`` (checked before anything runs)."""
    from occsim.episode.loop import GuiOptions
    from occsim.sim.gui import LAYERS
    from occsim.sim.session import Backend, check_backend

    gui_only = [flag for flag, given in (("--gui-layers", args.gui_layers is not None),
                                         ("--gui-delay", args.gui_delay is not None),
                                         ("--screenshot", args.screenshot is not None),
                                         ("--screenshot-at", args.screenshot_at is not None)) if given]
    if not args.gui:
        if gui_only:
            raise OccsimInputError(f"{gui_only[0]} needs --gui")
        return (Backend.TRACI if args.traci else Backend.LIBSUMO), None
    layers = tuple(dict.fromkeys(x for x in (args.gui_layers or ",".join(LAYERS)).split(",") if x and x != "none"))
    unknown = [x for x in layers if x not in LAYERS]
    if unknown:
        raise OccsimInputError(f"--gui-layers: unknown layer {unknown[0]!r} (choose from {', '.join(LAYERS)}, or none)")
    delay = 100.0 if args.gui_delay is None else args.gui_delay
    if not (math.isfinite(delay) and delay >= 0):
        raise OccsimInputError(f"--gui-delay must be a finite number >= 0, got {delay}")
    shot_t = 4.0 if args.screenshot_at is None else args.screenshot_at
    if not (math.isfinite(shot_t) and shot_t >= 0):
        raise OccsimInputError(f"--screenshot-at must be a finite number >= 0, got {shot_t}")
    if args.screenshot is not None and not args.screenshot.lower().endswith(".png"):
        raise OccsimInputError(f"--screenshot must name a .png file, got {args.screenshot!r}")
    check_backend(Backend.GUI)
    return Backend.GUI, GuiOptions(layers=layers, delay_ms=delay,
                                   screenshot=Path(args.screenshot) if args.screenshot else None, screenshot_t=shot_t)


def _cmd_nets(args: argparse.Namespace) -> int:
    from occsim.scenarios.netbuild import build_all

    for path in build_all():
        print(f"built {path}")
    return 0


def _runner_factory(args: argparse.Namespace):
    from occsim.batch.runner import make_runner

    if args.workers is not None and args.workers < 1:
        raise OccsimInputError(f"--workers must be >= 1, got {args.workers}")
    return lambda: make_runner(args.workers, args.dask)


def _connected(runner):
    """Connect a Dask runner now, before anything is written: a scheduler that does not
    answer is a one-line error with the output folder untouched. (A process pool is started
    by the batch only if there is something to run.)"""
    from occsim.batch.dask_runner import DaskRunner

    return runner if isinstance(runner, DaskRunner) else contextlib.nullcontext(runner)


def _cmd_batch(args: argparse.Namespace) -> int:
    from occsim.batch.runner import RUNS_TABLE, run_batch
    from occsim.batch.grid import load_experiment

    experiment = load_experiment(args.experiment)  # the whole grid is validated before any run
    runner = _runner_factory(args)()
    out = Path(args.out) if args.out else Path("results") / experiment.name
    with _connected(runner):
        result = run_batch(experiment, out, runner, retry_errors=args.retry_errors, fresh=args.fresh,
                           progress=not args.no_progress)
    print(f"{experiment.name}: {len(result.table)} runs ({result.executed} run now, {result.skipped} already done), "
          f"{result.errors} errors -> {out / RUNS_TABLE}")
    if result.errors:
        first = result.table.loc[result.table["status"] == "error", "error"].iloc[0]
        print(f"first error: {first}")
    return 1 if (args.strict and result.errors) else 0


def _cmd_report(args: argparse.Namespace) -> int:
    import pandas as pd

    from occsim.batch.runner import RUNS_TABLE, TRACES
    from occsim.reporting.report import SUMMARY_CSV, SUMMARY_MD, write_report

    folder = Path(args.dir)
    table = folder / RUNS_TABLE
    if not table.exists():
        raise OccsimInputError(f"no {RUNS_TABLE} in {folder} (run `occsim batch` first)")
    try:
        runs = pd.read_parquet(table)
    except Exception as exc:  # pyarrow's errors for a file that is not (or no longer) parquet
        text = str(exc).strip().splitlines()
        raise OccsimInputError(f"cannot read {table}: {text[0] if text else type(exc).__name__}") from None
    if not len(runs):
        raise OccsimInputError(f"{table} has no runs")
    _, md = write_report(runs, folder)
    print(md, end="")
    print(f"-> {folder / SUMMARY_MD}, {folder / SUMMARY_CSV}")
    if args.figures:
        from occsim.reporting.figures import sweep_figures, velocity_figures

        paths = velocity_figures(runs, folder / TRACES, folder / "figures") + sweep_figures(runs, folder / "figures")
        for path in paths:
            print(f"figure {path}")
    return 0


def _cmd_paper(args: argparse.Namespace) -> int:
    from occsim.reporting.paper import D_OBS_TOML, DEFAULT_OUT, PAPER_TOML, SWEEP_TOML, run_paper

    result = run_paper(_runner_factory(args)(), Path(args.out) if args.out else DEFAULT_OUT,
                       Path(args.experiment) if args.experiment else PAPER_TOML,
                       None if args.no_sweep else SWEEP_TOML, None if args.no_sweep else D_OBS_TOML,
                       progress=not args.no_progress, animate=not args.no_animation, fresh=args.fresh)
    main_batch = result.batches[0]
    print(f"paper: {len(main_batch.table)} runs, {main_batch.errors} errors; "
          f"{len(result.figures)} figures -> {result.out_dir / 'README.md'}")
    for row in result.findings.itertuples(index=False):
        print(f"  [{row.holds}] {row.scenario}: {row.claim} ({row.evidence})")
    return 0


def _add_runner_options(p: argparse.ArgumentParser) -> None:
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="local worker processes (default: 2, one SUMO each)")
    where.add_argument("--dask", metavar="ADDRESS", help="Dask scheduler address, or 'local' for a local cluster")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--fresh", action="store_true",
                   help="run everything again, ignoring earlier results in the folder (rows from other "
                        "occsim code or other scenario files are rerun anyway)")


def _cmd_bench(args: argparse.Namespace) -> int:
    from occsim.bench.suite import collect, format_table, tables_markdown, write_outputs

    figures = collect(quick=args.quick, progress=lambda msg: print(msg, file=sys.stderr))
    print(format_table(figures))
    print()
    print(tables_markdown(figures, args.quick))
    out = Path(args.json) if args.json else Path("results") / ("bench_quick.json" if args.quick else "bench.json")
    for path in write_outputs(out, figures, args.quick):
        print(f"-> {path}", file=sys.stderr)
    return 0


def _whole_number(text: str, flag: str) -> int:
    """A count given as ``1000000`` or ``1e6``: a whole number, else the one-line error."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value != int(value):
        raise OccsimInputError(f"{flag} must be a whole number, got {text!r}")
    return int(value)


def _cmd_soundness(args: argparse.Namespace) -> int:
    import json
    import time

    from occsim.batch.outputs import atomic_write_bytes
    from occsim.bench.hidden_soundness import format_table, run

    n = _whole_number(args.trajectories, "--trajectories")
    if n < 1:
        raise OccsimInputError(f"--trajectories must be >= 1, got {args.trajectories}")
    if args.seed < 0:
        raise OccsimInputError(f"--seed must be >= 0, got {args.seed}")
    if args.workers < 1:
        raise OccsimInputError(f"--workers must be >= 1, got {args.workers}")
    out = Path(args.json) if args.json else Path("results") / "hidden_soundness.json"
    if out.is_dir():
        raise OccsimInputError(f"--json: {out} is a folder; name the JSON file to write")
    last = {"at": 0.0, "done": False}

    def progress(checked: int, target: int, escapes: int, elapsed: float) -> None:
        now = time.monotonic()
        if now - last["at"] >= 5.0 or (checked >= target and not last["done"]):
            last["at"], last["done"] = now, checked >= target
            print(f"soundness: {checked:,} / {target:,} hidden trajectories checked, {escapes} escapes, "
                  f"{elapsed:.0f} s", file=sys.stderr)

    result = run(n, seed=args.seed, workers=args.workers, progress=None if args.no_progress else progress)
    print(format_table(result))
    made = [d for d in (out.parent, *out.parent.parents) if not d.exists()]
    try:
        atomic_write_bytes(out, (json.dumps(result.as_dict(), indent=2) + "\n").encode())
    except OccsimInputError:
        for d in made:  # deepest first: the folders made for the file go with it
            with contextlib.suppress(OSError):
                d.rmdir()
        raise
    print(f"-> {out}", file=sys.stderr)
    escapes = result.total.escapes
    if escapes:
        print(f"occsim: {escapes} hidden vehicles escaped the hidden set", file=sys.stderr)
    return 1 if escapes else 0


def _cmd_campaign(args: argparse.Namespace) -> int:
    from occsim.campaign.campaign import CAMPAIGN_TOML, DEFAULT_OUT, report_lines, run_with_search, \
        safe_planner_collided
    from occsim.campaign.config import load_campaign, select
    from occsim.scenarios.validation import planner_list

    names = [n for item in args.scenarios for n in item.split(",") if n] if args.scenarios is not None else None
    planners = planner_list([p for p in args.planners.split(",") if p], "--planners") if args.planners else None
    config = select(load_campaign(args.config or CAMPAIGN_TOML), names, episodes=args.episodes, planners=planners,
                    seed=args.seed, falsify_iterations=args.falsify_iterations)
    out = Path(args.out) if args.out else DEFAULT_OUT
    runner = _runner_factory(args)()
    with _connected(runner):
        result, search = run_with_search(config, out, runner, progress=not args.no_progress, fresh=args.fresh)
    print(result.markdown, end="")
    if search is not None:
        print("\nfalsification search (closest approach per scenario x planner):")
        print(search.markdown, end="")
    for line in report_lines(result, search):
        print(line)
    # a safe planner's collision is the one outcome a campaign exists to catch
    return 1 if safe_planner_collided(result, search) else 0


class _Parser(argparse.ArgumentParser):
    """argparse with the one-line error of every other bad input (exit 2, no usage block)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="occsim", description="SUMO co-simulation harness for safe "
                "occlusion-aware driving (hybrid-game planner vs FRS baseline).")
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="run one episode; writes summary.json and trace.parquet")
    r.add_argument("scenario", help="built-in scenario name or path to a scenario TOML")
    r.add_argument("--planner", default="naive",
                   help="hybrid | baseline | naive (default: naive), an entry point of the group occsim.planners, "
                        "or package.module:ClassName")
    r.add_argument("--seed", type=int, default=0, help="SUMO seed (default 0)")
    r.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scenario key, e.g. --set pursuer.0.spawn_time_s=3.5 (repeatable)")
    r.add_argument("--out", help="output folder (default runs/<scenario>_<planner>_s<seed>)")
    r.add_argument("--fcd", action="store_true", help="also write SUMO's FCD XML (fcd.xml)")
    backend = r.add_mutually_exclusive_group()
    backend.add_argument("--traci", action="store_true", help="drive a headless sumo over TraCI instead of libsumo "
                                                               "(same trace, slower)")
    backend.add_argument("--gui", action="store_true", help="watch the episode in sumo-gui (over TraCI) with the "
                                                             "field of view, hidden set and danger zone drawn in")
    r.add_argument("--gui-layers", metavar="LAYERS",
                   help="with --gui: comma-separated overlays of fov, hidden, danger (default all; 'none')")
    r.add_argument("--gui-delay", type=float, metavar="MS", help="with --gui: delay per 0.1 s step [ms] "
                                                                  "(default 100: real time)")
    r.add_argument("--screenshot", metavar="FILE.png", help="with --gui: sumo-gui's own screenshot of the view")
    r.add_argument("--screenshot-at", type=float, metavar="T", help="with --gui: time of the screenshot [s] "
                                                                     "(default 4)")
    r.set_defaults(func=_cmd_run)

    n = sub.add_parser("nets", help="rebuild the built-in networks with netconvert (from a checkout's sumo_nets/)")
    n.set_defaults(func=_cmd_nets)

    b = sub.add_parser("batch", help="run an experiment grid; writes DIR/runs.parquet (resumable)")
    b.add_argument("experiment", help="experiment TOML (see experiments/*.toml)")
    _add_runner_options(b)
    b.add_argument("--out", help="output folder (default results/<experiment name>)")
    b.add_argument("--retry-errors", action="store_true", help="also re-run runs journalled as errors")
    b.add_argument("--strict", action="store_true", help="exit 1 if any run ends as an error row")
    b.set_defaults(func=_cmd_batch)

    rp = sub.add_parser("report", help="grouped summary of DIR/runs.parquet as Markdown and CSV")
    rp.add_argument("dir", help="a batch output folder")
    rp.add_argument("--figures", action="store_true", help="also draw velocity and sweep figures")
    rp.set_defaults(func=_cmd_report)

    be = sub.add_parser("bench", help="performance benchmarks (docs/DESIGN.md §6.3), printed and written as JSON")
    be.add_argument("--quick", action="store_true", help="a reduced run (under a minute)")
    be.add_argument("--json", help="output file (default results/bench.json, or bench_quick.json with --quick)")
    be.set_defaults(func=_cmd_bench)

    so = sub.add_parser("soundness", help="hidden-set soundness at scale: random admissible trajectories over "
                                          "random worlds and the built-in scenes; printed and written as JSON")
    so.add_argument("--trajectories", default="1000000", metavar="N",
                    help="hidden trajectories to check, at least (default 1000000; 1e6 works too)")
    so.add_argument("--seed", type=int, default=0, help="seed of the worlds and fleets (default 0)")
    so.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    so.add_argument("--json", help="output file (default results/hidden_soundness.json)")
    so.add_argument("--no-progress", action="store_true", help="no progress lines")
    so.set_defaults(func=_cmd_soundness)

    pp = sub.add_parser("paper", help="reproduce the paper's scenarios into results/paper/")
    _add_runner_options(pp)
    pp.add_argument("--out", help="output folder (default results/paper)")
    pp.add_argument("--experiment", help="experiment TOML (default: the built-in paper.toml)")
    pp.add_argument("--no-sweep", action="store_true", help="skip the sweeps (traffic density, d_obs)")
    pp.add_argument("--no-animation", action="store_true", help="skip the bird's-eye GIFs and snapshots")
    pp.set_defaults(func=_cmd_paper)

    c = sub.add_parser("campaign", help="adversarial campaign over the hidden set (+ falsification search); "
                                        "writes DIR/campaign.parquet and DIR/failures/*.toml (resumable)")
    c.add_argument("--config", help="campaign TOML (default: the built-in campaign.toml)")
    c.add_argument("--episodes", type=int, help="samples per scenario, each run by every planner (default 10)")
    c.add_argument("--scenarios", nargs="+", metavar="NAME",
                   help="scenarios of the campaign file (generated: its generated-junction family), or any built-in or path (comma or space separated)")
    c.add_argument("--planners", help="comma-separated planners (default hybrid,baseline,naive)")
    c.add_argument("--seed", type=int, help="campaign seed (default 0): same seed, same samples")
    c.add_argument("--falsify-iterations", type=int, metavar="K",
                   help="cross-entropy search iterations per scenario x planner (default 0: no search)")
    _add_runner_options(c)
    c.add_argument("--out", help="output folder (default results/campaign)")
    c.set_defaults(func=_cmd_campaign)
    return p




def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except OccsimInputError as exc:
        print(f"occsim: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("occsim: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
