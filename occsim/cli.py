"""The ``occsim`` command. This is the only place where configuration layers are merged
(scenario file < --set overrides < command-line flags)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from occsim.errors import OccsimInputError


def _cmd_run(args: argparse.Namespace) -> int:
    from occsim.experiments.episode import run_episode
    from occsim.experiments.outputs import write_summary, write_trace
    from occsim.planning.registry import parse_kind
    from occsim.scenarios.loader import load_scenario

    scenario = load_scenario(args.scenario, args.set or ())
    kind = parse_kind(args.planner)
    out = Path(args.out) if args.out else Path("runs") / f"{scenario.name}_{kind.value}_s{args.seed}"
    fcd = out / "fcd.xml" if args.fcd else None
    if fcd:
        out.mkdir(parents=True, exist_ok=True)
    result = run_episode(scenario, kind, seed=args.seed, fcd_file=fcd)
    write_trace(out / "trace.parquet", result.trace)
    write_summary(out / "summary.json", result.summary)
    s = result.summary
    print(f"{s['scenario']} [{s['planner']}, seed {s['seed']}]: progress {s['progress_m']:.1f} m in "
          f"{s['sim_time_s']:.1f} s, goal {'reached' if s['goal_reached'] else 'not reached'}, "
          f"{'COLLISION with ' + s['collision_with'] if s['collided'] else 'no collision'} -> {out}")
    return 0


def _cmd_nets(args: argparse.Namespace) -> int:
    from occsim.sim.netbuild import build_all

    for path in build_all():
        print(f"built {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="occsim", description="SUMO co-simulation harness for safe "
                                "occlusion-aware driving (hybrid-game planner vs FRS baseline).")
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="run one episode; writes summary.json and trace.parquet")
    r.add_argument("scenario", help="built-in scenario name or path to a scenario TOML")
    r.add_argument("--planner", default="naive", help="hybrid | baseline | naive (default: naive)")
    r.add_argument("--seed", type=int, default=0, help="SUMO seed (default 0)")
    r.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scenario key, e.g. --set pursuer.0.spawn_time_s=3.5 (repeatable)")
    r.add_argument("--out", help="output folder (default runs/<scenario>_<planner>_s<seed>)")
    r.add_argument("--fcd", action="store_true", help="also write SUMO's FCD XML (fcd.xml)")
    r.set_defaults(func=_cmd_run)

    n = sub.add_parser("nets", help="rebuild the built-in networks with netconvert")
    n.set_defaults(func=_cmd_nets)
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
