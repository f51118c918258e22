"""The Python API that ``occsim`` exports: lazy (importing occsim loads nothing), the same
validation and results as the command line, and the README's notebook example runs verbatim."""

import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

import occsim
from occsim.errors import OccsimInputError
from occsim.scenarios.loader import load_scenario as cli_load

README = Path(__file__).resolve().parents[1] / "README.md"
MARKER = "<!-- notebook-example"


def notebook_example() -> str:
    text = README.read_text()
    after = text[text.index(MARKER):]
    match = re.search(r"```python\n(.*?)```", after, re.S)
    return match.group(1)


def test_importing_occsim_loads_nothing_else():
    code = ("import sys, occsim; print(sorted(m for m in sys.modules if m.startswith('occsim') or "
            "m in ('libsumo', 'traci', 'pandas', 'numba')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "['occsim']"
    assert {"load_scenario", "run_episode", "run_batch", "report"} <= set(dir(occsim))
    with pytest.raises(AttributeError):
        occsim.no_such_thing  # noqa: B018


def test_load_scenario_overrides_match_the_command_line():
    a = occsim.load_scenario("junction_pass", duration_s=7.5, sensor__range_m=80.0,
                             **{"pursuer.0.spawn_time_s": 3.5})
    b = cli_load("junction_pass", ["duration_s=7.5", "sensor.range_m=80", "pursuer.0.spawn_time_s=3.5"])
    assert (a.duration_s, a.sensor.range_m, a.pursuers[0].spawn_time_s) == (7.5, 80.0, 3.5)
    assert a == b
    with pytest.raises(OccsimInputError, match="sensor.range_mm"):
        occsim.load_scenario("junction_pass", sensor__range_mm=80.0)


class HoldSpeed(occsim.Planner):
    """Module-level, so that it is importable as tests.test_api:HoldSpeed."""

    def __init__(self, context):
        super().__init__(context.limits)

    def tick(self, obs, dt):
        from occsim.planning import Mode, integrate
        return occsim.Decision(next_state=integrate(obs.ego, 0.0, 0.0, dt), a_lon=0.0, a_lat=0.0,
                               mode=Mode.OPEN_LOOP)


def test_run_episode_takes_a_planner_class():
    sc = occsim.load_scenario("summit", duration_s=3.0)
    summary, trace = occsim.run_episode(sc, HoldSpeed, seed=0)
    assert summary["planner"] == f"{HoldSpeed.__module__}:HoldSpeed"
    start = sc.ego.start_speed_mps
    assert len(trace) == 31 and (trace["v_lon"] == start).all()
    assert trace["s"].iloc[-1] - trace["s"].iloc[0] == pytest.approx(3.0 * start)

    def local_class():
        # a subclass made inside a function: its qualified name says so, and no worker
        # process could import it
        return type("Inner", (HoldSpeed,), {"__qualname__": "local_class.<locals>.Inner"})

    with pytest.raises(OccsimInputError, match="defined inside a function"):
        occsim.run_episode(sc, local_class())
    with pytest.raises(OccsimInputError, match="unknown backend"):
        occsim.run_episode(sc, "naive", backend="carla")


def test_readme_notebook_example_runs_verbatim(tmp_path, monkeypatch, capsys):
    code = notebook_example()
    assert code.count("\n") <= 12 and "occsim.run_batch" in code and "occsim.report" in code
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {"__name__": "__notebook__"})
    lines = capsys.readouterr().out.strip().splitlines()
    goal, min_speed, ticks = lines[0].split()
    assert goal == "True" and float(min_speed) >= 5.0 and int(ticks) > 60   # the hybrid passes without stopping
    runs = pd.read_parquet(tmp_path / "results" / "notebook" / "runs.parquet")
    assert len(runs) == 4 and set(runs["status"]) == {"ok"}
    table = "\n".join(lines[1:])
    assert "hybrid" in table and "naive" in table and "junction_pass" in table
    assert occsim.report(runs)["runs"].tolist() == [2, 2]
