"""The command line as a user meets it: real SUMO, real files read back."""

import json
import subprocess
import sys

import pandas as pd
import pytest

from occsim.cli import main
from occsim.episode.trace import TRACE_COLUMNS

SUMMARY_FIELDS = ["scenario", "variant", "planner", "seed", "sim_time_s", "ticks", "progress_m", "goal_reached",
                  "time_to_goal_s", "mean_speed_mps", "min_speed_mps", "max_speed_mps", "collided",
                  "n_collisions", "first_collision_time_s", "collision_with", "sumo_collisions",
                  "closed_loop_ticks", "mode_switches", "pursuer_detected_time_s", "min_gap_to_pursuer_m",
                  "plan_ms_median", "plan_ms_p95", "plan_ms_max", "wall_s", "overtake_completed",
                  "stopped_before_junction", "junction_entry_time_s"]
BUILTINS = ["summit", "summit_obstacle", "junction_pass", "junction_yield", "overtake_complete", "overtake_abort"]


@pytest.mark.parametrize("name", BUILTINS + [f"{n}_traffic" for n in BUILTINS])
def test_every_builtin_runs_to_completion_and_writes_the_contract(name, tmp_path):
    assert main(["run", name, "--out", str(tmp_path), "--seed", "1"]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert set(SUMMARY_FIELDS) <= set(summary)
    trace = pd.read_parquet(tmp_path / "trace.parquet")
    assert set(TRACE_COLUMNS) <= set(trace.columns)
    assert summary["ticks"] == len(trace) and summary["scenario"] == name
    assert trace["t"].iloc[-1] == pytest.approx(summary["sim_time_s"])
    assert summary["progress_m"] == pytest.approx(trace["s"].iloc[-1] - trace["s"].iloc[0])


def test_same_seed_gives_identical_traces_with_traffic(tmp_path):
    for k in (1, 2):
        assert main(["run", "junction_pass_traffic", "--seed", "5", "--out", str(tmp_path / str(k))]) == 0
    a = pd.read_parquet(tmp_path / "1" / "trace.parquet").drop(columns=["plan_ms"])
    b = pd.read_parquet(tmp_path / "2" / "trace.parquet").drop(columns=["plan_ms"])
    pd.testing.assert_frame_equal(a, b)
    assert main(["run", "junction_pass_traffic", "--seed", "6", "--out", str(tmp_path / "3")]) == 0


def test_fcd_output_is_sumo_xml(tmp_path):
    assert main(["run", "summit", "--out", str(tmp_path), "--fcd", "--set", "duration_s=2"]) == 0
    text = (tmp_path / "fcd.xml").read_text()
    assert "<fcd-export" in text and 'id="ego"' in text


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "occsim.cli", *args], capture_output=True, text=True, cwd=cwd)


@pytest.mark.parametrize("args, needle", [
    (["run", "no_such_scenario"], "unknown scenario 'no_such_scenario'"),
    (["run", "summit", "--set", "ego.start_speed_mps=-3"], "ego.start_speed_mps must be >= 0"),
    (["run", "summit", "--set", "ego.warp=1"], "unknown key 'ego.warp'"),
    (["run", "summit", "--set", "network=\"nowhere.net.xml\""], "network file not found"),
    (["run", "summit", "--set", "ego.route=[\"E7\"]"], "route edge 'E7' is not in the network"),
    (["run", "summit", "--planner", "psychic"], "unknown planner 'psychic'"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(args, needle, tmp_path):
    out = tmp_path / "out"
    proc = _cli(*args, "--out", str(out))
    assert proc.returncode == 2
    assert needle in proc.stderr and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert not out.exists()


def test_malformed_toml_is_reported_with_its_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("network = \"overtake\"\n[ego\nroute = []\n")
    proc = _cli("run", str(bad))
    assert proc.returncode == 2 and "malformed TOML" in proc.stderr and proc.stderr.count("\n") == 1
