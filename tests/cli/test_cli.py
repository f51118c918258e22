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


# ---- bad input, widened (issue 23) ----------------------------------------------------------------

def _assert_one_line_exit_2(proc, needle):
    assert proc.returncode == 2, proc.stderr
    assert needle in proc.stderr, proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr


def test_the_issues_duplicated_polygon_file_is_one_line_before_sumo_starts(tmp_path):
    from occsim.scenarios.catalogue import networks_dir
    folder = networks_dir() / "t_junction"
    mine = tmp_path / "mine.toml"
    mine.write_text(f'network = "{folder / "t_junction.sumocfg"}"\nadditional = ["{folder / "t_junction.poly.add.xml"}"]\n'
                    'duration_s = 2\n[ego]\nroute = ["S2J", "J2W"]\nstart_s = 32.5\nstart_speed_mps = 5\ngoal_s = 165\n')
    out = tmp_path / "out"
    proc = _cli("run", str(mine), "--out", str(out))
    _assert_one_line_exit_2(proc, "occsim: error: additional.0: t_junction.poly.add.xml is already loaded by "
                                  "t_junction.sumocfg")
    assert not out.exists()


def test_an_additional_file_sumo_refuses_at_start_up_is_sumos_own_message_in_one_line(tmp_path):
    # readable XML with unique ids, so only SUMO itself can object: a bus stop on a lane that
    # does not exist. libsumo says only "Process Error"; the session reads SUMO's stderr.
    (tmp_path / "stop.add.xml").write_text('<additional><busStop id="bs" lane="nowhere_0" startPos="0" '
                                           'endPos="10"/></additional>')
    mine = tmp_path / "mine.toml"
    mine.write_text('extends = "junction_pass"\nadditional = ["stop.add.xml"]\nduration_s = 1\n')
    out = tmp_path / "out"
    proc = _cli("run", str(mine), "--out", str(out))
    _assert_one_line_exit_2(proc, "occsim: error: SUMO refused to start: The lane nowhere_0 to use within the "
                                  "busStop 'bs' is not known.")
    assert not out.exists()


@pytest.mark.parametrize("args, needle", [
    (["run", "summit", "--seed", "2147483648"], "--seed must be between -2147483648 and 2147483647"),
    (["run", "summit", "--set", "duration_s=nan"], "duration_s must be a finite number > 0, got nan"),
    (["run", "summit", "--set", "odd.d_obs=inf"], "odd.d_obs must be a finite number >= 0, got inf"),
    (["run", "junction_pass", "--set", "pursuer.0.speed_mps=-inf"], "pursuer.0.speed_mps must be a finite number >= 0"),
    (["run", "summit", "--seed", "three"], "argument --seed: invalid int value: 'three'"),
    (["run", "summit", "--gui", "--gui-delay", "nan"], "--gui-delay must be a finite number >= 0, got nan"),
    (["run", "summit", "--gui", "--screenshot-at", "inf"], "--screenshot-at must be a finite number >= 0, got inf"),
    (["run"], "the following arguments are required: scenario"),
    (["batch", "x.toml", "--workers", "2", "--dask", "local"], "not allowed with argument"),
])
def test_more_bad_input_is_one_line_exit_2_and_writes_nothing(args, needle, tmp_path):
    out = tmp_path / "out"
    proc = _cli(*args, "--out", str(out))
    _assert_one_line_exit_2(proc, needle)
    assert not out.exists()


@pytest.mark.parametrize("command", [["batch", "EXP"], ["paper"], ["campaign", "--episodes", "1"]])
@pytest.mark.parametrize("workers", ["0", "-2"])
def test_workers_below_one_is_refused_by_every_command_that_runs_a_pool(command, workers, tmp_path, capsys):
    exp = tmp_path / "exp.toml"
    exp.write_text('planners = ["naive"]\nscenarios = ["summit"]\n[set]\nduration_s = 1.0\n')
    out = tmp_path / "out"
    argv = [str(exp) if a == "EXP" else a for a in command] + ["--workers", workers, "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err == f"occsim: error: --workers must be >= 1, got {workers}\n"
    assert not out.exists()


def _silent_listener():
    """A port that accepts TCP connections and never says a word (a hung or foreign server)."""
    import socket
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    return srv


def _closed_port() -> int:
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("kind", ["refused", "silent", "unknown host", "bad port"])
def test_a_dask_address_that_does_not_answer_fails_fast_in_one_line_writing_nothing(kind, tmp_path, capsys):
    import time
    exp = tmp_path / "exp.toml"
    exp.write_text('planners = ["naive"]\nscenarios = ["summit"]\n[set]\nduration_s = 1.0\n')
    out = tmp_path / "out"
    srv = _silent_listener() if kind == "silent" else None
    try:
        address = {"refused": f"tcp://127.0.0.1:{_closed_port()}",
                   "silent": f"tcp://127.0.0.1:{srv.getsockname()[1] if srv else 0}",
                   "unknown host": "tcp://no-such-host.invalid:8786", "bad port": "tcp://127.0.0.1:http"}[kind]
        t0 = time.monotonic()
        code = main(["batch", str(exp), "--dask", address, "--out", str(out), "--no-progress"])
        elapsed = time.monotonic() - t0
    finally:
        if srv is not None:
            srv.close()
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    expected = {"refused": f"cannot reach the Dask scheduler at {address}: Connection refused",
                "silent": f"cannot reach the Dask scheduler at {address}: no answer within 3 s",
                "unknown host": f"cannot reach the Dask scheduler at {address}: ",
                "bad port": f"--dask: not a scheduler address {address!r}"}[kind]
    assert err.startswith(f"occsim: error: {expected}"), err
    if kind != "unknown host":  # how long a failing name look-up takes is the resolver's business
        # distributed alone retries a refused port for 10 s, and waits for ever on a silent one
        assert elapsed < 8.0
    assert not out.exists()


def test_a_full_disk_while_writing_a_run_leaves_no_half_output(tmp_path, monkeypatch, capsys):
    import errno
    import occsim.batch.outputs as outputs

    real = outputs._bytes_writer

    def disk_fills_up(data, sync=False):
        def write(tmp):
            with open(tmp, "wb") as fh:
                fh.write(data[: len(data) // 2])  # half of summary.json, then the disk is full
            raise OSError(errno.ENOSPC, "No space left on device")
        return write

    out = tmp_path / "runs" / "one"
    monkeypatch.setattr(outputs, "_bytes_writer", disk_fills_up)
    assert main(["run", "summit", "--set", "duration_s=0.5", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == f"occsim: error: cannot write {out / 'summary.json'}: No space left on device\n"
    assert not (tmp_path / "runs").exists()  # the folders this run made went with it
    # over an earlier run's outputs: both files stay as they were (no new trace without its summary)
    monkeypatch.setattr(outputs, "_bytes_writer", real)
    assert main(["run", "summit", "--set", "duration_s=0.5", "--out", str(out)]) == 0
    before = {name: (out / name).read_bytes() for name in ("trace.parquet", "summary.json")}
    monkeypatch.setattr(outputs, "_bytes_writer", disk_fills_up)
    assert main(["run", "summit", "--set", "duration_s=1.0", "--out", str(out)]) == 2
    assert {name: (out / name).read_bytes() for name in before} == before
    assert sorted(p.name for p in out.iterdir()) == ["summary.json", "trace.parquet"]  # no temporaries
    assert len(pd.read_parquet(out / "trace.parquet")) == json.loads(before["summary.json"])["ticks"] == 6


def test_report_on_a_folder_without_a_readable_runs_table_is_one_line(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert capsys.readouterr().err == f"occsim: error: no runs.parquet in {tmp_path} (run `occsim batch` first)\n"
    (tmp_path / "runs.parquet").write_bytes(b"PAR1 not really")
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"occsim: error: cannot read {tmp_path / 'runs.parquet'}: ") and err.count("\n") == 1
    pd.DataFrame({"run_id": []}).to_parquet(tmp_path / "runs.parquet")
    assert main(["report", str(tmp_path)]) == 2
    assert capsys.readouterr().err == f"occsim: error: {tmp_path / 'runs.parquet'} has no runs\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs.parquet"]


@pytest.mark.parametrize("command", [["paper", "--no-sweep", "--no-animation"], ["campaign", "--episodes", "1"]])
def test_paper_and_campaign_also_refuse_a_dead_dask_address_before_writing(command, tmp_path, capsys):
    out = tmp_path / "out"
    address = f"tcp://127.0.0.1:{_closed_port()}"
    assert main([*command, "--dask", address, "--out", str(out), "--no-progress"]) == 2
    assert capsys.readouterr().err == f"occsim: error: cannot reach the Dask scheduler at {address}: Connection refused\n"
    assert not out.exists()
