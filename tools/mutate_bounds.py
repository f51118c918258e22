"""Mutation check of PlanSafe's pursuer bounds: do the boundary tests catch a slightly wrong bound?

For each named mutation the script copies the repository's tracked files to a scratch
directory, edits the copy's source as the mutation says, deletes every numba cache file there
(``*.nbi``, ``*.nbc``: a stale cache would run the old kernel), runs the chosen tests with
``PYTHONPATH`` pointing at the copy, and prints whether the mutation was caught and by which
tests. The unmutated copy is run first and must pass, or a "caught" would mean nothing.

    python tools/mutate_bounds.py                       # every mutation, the boundary tests
    python tools/mutate_bounds.py accel_0.9 --tests tests/game/test_boundary_closed_form.py
    python tools/mutate_bounds.py --list

A mutation may name its own tests (``Mutation.tests``: the follower flag's is caught by
``tests/hidden/test_follower_history.py``); those then replace ``--tests`` for it.

Exit status 0 when the unmutated copy passes and every mutation run is caught, 1 otherwise,
2 on bad arguments. Each copy compiles the numba kernels afresh (about a minute).

A mutation is a list of (file, old text, new text, expected count) edits: the old text must
occur exactly that often, so that a refactor of the kernels stops the script with a message
instead of silently testing the unmutated code. To add one, add an entry to ``MUTATIONS``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DEFAULT_TESTS = ("tests/game/test_boundary_extremal.py", "tests/game/test_boundary_closed_form.py")


@dataclass(frozen=True)
class Edit:
    """One textual replacement in a file of the copy.

    Attributes:
        path: the file, relative to the repository root.
        old: the exact text to replace.
        new: its replacement.
        count: how many times ``old`` must occur (all are replaced).
    """

    path: str
    old: str
    new: str
    count: int


@dataclass(frozen=True)
class Mutation:
    """A named wrong bound.

    Attributes:
        name: how the command line names it.
        what: one line saying what is wrong.
        edits: the replacements that make it.
        tests: the tests that must catch it, if not the chosen ones (``--tests``): a bound
            outside PlanSafe's box test has its own.
    """

    name: str
    what: str
    edits: tuple[Edit, ...]
    tests: tuple[str, ...] = ()


BOX = "occsim/game/kernels/box_danger.py"
PLAN_SAFE = "occsim/game/kernels/plan_safe.py"
DUTY = "occsim/hidden/follower_duty.py"
CLEARANCE = "occsim/planning/clearance.py"
SIGNALS = "occsim/game/signals.py"
FIXTURES = "tests/game/_game_fixtures.py"
SAFE_SET = "occsim/game/safe_set.py"
BINDING = "occsim/game/kernels/binding.py"

MUTATIONS = (
    Mutation("accel_0.9", "PlanSafe's pursuer accelerates at 0.9 x a_max (box test, moving and stopped phases)",
             (Edit(BOX, "    a = fp[P_A_ODD]\n", "    a = 0.9 * fp[P_A_ODD]\n", 2),)),
    Mutation("top_speed_0.95", "PlanSafe's pursuer top speed is 0.95 x the lane cap (box speeds and reach cap)",
             (Edit(BOX, "V = max(C.path_vcap[pth], box[3])", "V = max(0.95 * C.path_vcap[pth], box[3])", 1),
              Edit(PLAN_SAFE, "vmax = C.lane_vmax[shadows.lane[i]]", "vmax = 0.95 * C.lane_vmax[shadows.lane[i]]", 1))),
    Mutation("reach_cap_0.95", "the reach's speed cap alone is 0.95 x the path's cap (box speeds kept)",
             (Edit(BOX, "V = max(C.path_vcap[pth], box[3])", "V = max(0.95 * C.path_vcap[pth], box[3])", 1),)),
    Mutation("duty_corner_1.1", "the follower flag binds a shadow whose corner could stop behind the ego only "
             "braking at 1.1 x d_max (10 % optimistic)",
             (Edit(DUTY, "follower_stopping_point(his[i], vs[i], odd, delay, v_cap) <= stop",
                   "follower_stopping_point(his[i], vs[i], ODD(a_max=odd.a_max, d_max=1.1 * odd.d_max), delay, v_cap)"
                   " <= stop", 1),),
             tests=("tests/hidden/test_follower_history.py",)),
    Mutation("duty_corner_kernel_1.1", "the same 10 % optimistic corner in the follower-flag kernel that the "
             "tracker and the planners' nodes run (game/kernels/binding.py)",
             (Edit(BINDING, "_follower_stop(S[HI, m], S[VHI, m], a_max, d_max, delay, v_cap) <= stop",
                   "_follower_stop(S[HI, m], S[VHI, m], a_max, 1.1 * d_max, delay, v_cap) <= stop", 1),),
             tests=("tests/game/test_binding_kernel.py",)),
    Mutation("red_stop_1.05", "a plan state at a red light counts as able to stop braking at 1.05 x |a_lon_min| "
             "(5 % optimistic)",
             (Edit(CLEARANCE, "v * v / (-2.0 * limits.a_lon_min) <= stop_s",
                   "v * v / (-2.0 * 1.05 * limits.a_lon_min) <= stop_s", 1),),
             tests=("tests/sim/test_signals.py::test_a_plan_state_passes_the_stop_line_bound_exactly_when_full_"
                    "braking_stops_it_in_time",)),
    Mutation("wall_stop_1.1", "a red light's wall stands only where braking at 1.1 x |a_lon_min| could still stop "
             "the ego (10 % optimistic)",
             (Edit(SIGNALS, "b = b_max if ch != \"y\" else b_max / 2", "b = 1.1 * b_max if ch != \"y\" else b_max / 2", 1),),
             tests=("tests/sim/test_signals.py::test_red_stops_the_ego_wherever_its_strongest_braking_still_can",)),
    Mutation("entry_0.9", "Ω's entry distance (where an unbound follower entering a run of lanes can stop behind "
             "the ego) is 0.9 x the true one",
             (Edit(SAFE_SET, "    return entry_distance(net, head, odd, follower_delay) - back",
                   "    return 0.9 * entry_distance(net, head, odd, follower_delay) - back", 1),),
             tests=("tests/road/test_lane_runs.py::test_omega_starts_where_an_unbound_entrant_can_stop_behind_the_ego_"
                    "and_runs_on_through_a_run",)),
    Mutation("duty_per_sumo_lane", "the danger test keeps the follower duty along runs of lanes, but the pursuers it "
             "is tried against honour it per SUMO lane only (the danger test outruns the ODD's adversaries)",
             (Edit(FIXTURES, "m = np.isin(plane, behind[j]) & ego_in", "m = (plane == j) & ego_in", 1),),
             tests=("tests/game/test_boundary_extremal.py::test_extremal_pursuers_never_catch_what_plan_safe_accepts_"
                    "at_its_boundary[ramp-4-20-2.0-7]",)),
)


class UsageError(Exception):
    pass


def tracked_files(repo: Path) -> list[str]:
    """The repository's files as git knows them (tracked, and untracked but not ignored):
    the copy is the working tree without caches, venvs and results."""
    out = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=repo,
                         check=True, capture_output=True).stdout
    return [p for p in out.decode().split("\0") if p and (repo / p).is_file()]


def make_copy(repo: Path, dest: Path) -> None:
    for rel in tracked_files(repo):
        target = dest / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(repo / rel, target)


def apply(mutation: Mutation, root: Path) -> None:
    for e in mutation.edits:
        f = root / e.path
        text = f.read_text()
        n = text.count(e.old)
        if n != e.count:
            raise UsageError(f"mutation {mutation.name}: {e.path} has {n} occurrences of {e.old!r}, expected "
                             f"{e.count} (the code changed: update MUTATIONS)")
        f.write_text(text.replace(e.old, e.new))


def drop_numba_caches(root: Path) -> int:
    n = 0
    for pattern in ("*.nbi", "*.nbc"):
        for f in root.rglob(pattern):
            f.unlink()
            n += 1
    return n


def run_tests(root: Path, tests: list[str], extra: list[str]) -> tuple[int, list[str], int, float]:
    """(pytest exit code, failing test ids, tests run, seconds) in the copy at ``root``."""
    report = root / "_mutation_junit.xml"
    env = dict(os.environ, PYTHONPATH=str(root), PYTHONDONTWRITEBYTECODE="1")
    env.pop("NUMBA_CACHE_DIR", None)
    t0 = time.monotonic()
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", f"--junitxml={report}",
                           *extra, *tests], cwd=root, env=env, capture_output=True, text=True)
    dt = time.monotonic() - t0
    failed, ran = [], 0
    if report.exists():
        for case in ET.parse(report).getroot().iter("testcase"):
            ran += 1
            if case.find("failure") is not None or case.find("error") is not None:
                failed.append(f"{case.get('classname')}::{case.get('name')}")
    if proc.returncode not in (0, 1) or ran == 0:
        tail = (proc.stdout + proc.stderr).strip().splitlines()[-15:]
        raise UsageError("pytest did not run the tests (exit %d):\n  %s" % (proc.returncode, "\n  ".join(tail)))
    return proc.returncode, failed, ran, dt


def check(names: list[str], tests: list[str], extra: list[str], keep: bool, baseline: bool) -> int:
    by_name = {m.name: m for m in MUTATIONS}
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise UsageError(f"unknown mutation {unknown[0]!r} (known: {', '.join(by_name)})")
    chosen = [by_name[n] for n in names]
    own = [t for m in chosen for t in m.tests if t not in tests]
    for t in list(tests) + own:
        if not (REPO / t.split("::")[0]).exists():
            raise UsageError(f"no such test file: {t}")
    runs = ([None] if baseline else []) + chosen
    scratch = Path(tempfile.mkdtemp(prefix="occsim_mutate_"))
    ok = True
    try:
        for m in runs:
            label = "unmutated" if m is None else m.name
            root = scratch / label
            make_copy(REPO, root)
            if m is not None:
                apply(m, root)
            dropped = drop_numba_caches(root)
            # the unmutated copy runs every test a mutation below will be judged by
            run = list(tests) + list(dict.fromkeys(own)) if m is None else list(m.tests or tests)
            code, failed, ran, dt = run_tests(root, run, extra)
            if m is None:
                verdict = "passes" if code == 0 else "FAILS (fix this first: a catch means nothing)"
                ok &= code == 0
                print(f"[unmutated] {verdict}: {ran} tests, {len(failed)} failed, {dt:.0f} s")
            else:
                caught = code != 0
                ok &= caught
                print(f"[{m.name}] {'CAUGHT' if caught else 'NOT CAUGHT'} by {len(failed)} of {ran} tests "
                      f"({dt:.0f} s; {m.what})")
            for f in failed:
                print(f"    failed: {f}")
            if dropped:
                print(f"    ({dropped} numba cache files deleted from the copy)")
            sys.stdout.flush()
    finally:
        if keep:
            print(f"copies kept in {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)
    return 0 if ok else 1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mutations", nargs="*", help="mutation names (default: all)")
    ap.add_argument("--tests", nargs="+", default=list(DEFAULT_TESTS), help="test files or ids, relative to the repo")
    ap.add_argument("--pytest-args", default="", help="extra pytest arguments, one string (e.g. '-x -k junction')")
    ap.add_argument("--no-baseline", action="store_true", help="skip the unmutated run")
    ap.add_argument("--keep", action="store_true", help="keep the scratch copies")
    ap.add_argument("--list", action="store_true", help="list the mutations and exit")
    args = ap.parse_args(argv)
    if args.list:
        for m in MUTATIONS:
            print(f"{m.name}: {m.what}")
        return 0
    try:
        return check(args.mutations or [m.name for m in MUTATIONS], args.tests, args.pytest_args.split(),
                     args.keep, not args.no_baseline)
    except UsageError as e:
        print(f"mutate_bounds: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
