"""``occsim soundness``: the hidden-set soundness run at 10^4 trajectories through the command
(two worker processes, JSON read back), the same tallies in one process, chunks fixed by
(seed, source, index), and bad flags as one-line errors that write nothing."""

import json
import subprocess
import sys

import pytest

from occsim.bench.hidden_soundness import CHUNK, SOURCES, Chunk, run, run_chunk, targets
from occsim.cli import main


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "occsim.cli", "soundness", *args], capture_output=True,
                          text=True, cwd=cwd)


def _counts(d: dict) -> dict:
    # everything but the timings and the worker count
    drop = {"wall_s", "workers", "compute_s", "machine_cpu", "machine_cores", "machine_python"}
    return {k: (_counts(v) if isinstance(v, dict) else v) for k, v in d.items() if k not in drop}


def test_ten_thousand_trajectories_through_the_command_on_two_workers(tmp_path):
    out = tmp_path / "sound.json"
    proc = _cli("--trajectories", "1e4", "--seed", "0", "--workers", "2", "--json", str(out))
    assert proc.returncode == 0, proc.stderr
    got = json.loads(out.read_text())
    assert got["target_hidden_trajectories"] == 10_000 and got["workers"] == 2
    assert list(got["sources"]) == list(SOURCES)
    total = got["total"]
    assert total["escapes"] == 0 and total["hidden"] >= 10_000, total
    assert total["trajectories"] == sum(s["chunks"] * CHUNK[n] for n, s in got["sources"].items())
    for name, want in targets(10_000, SOURCES).items():
        s = got["sources"][name]
        assert s["hidden"] >= want and s["escapes"] == 0, (name, s)
        assert 0.0 <= s["closest_front_m"] < 0.05, (name, s)
    # the printed table and the progress line
    assert "closest front [m]" in proc.stdout and proc.stdout.splitlines()[-2].startswith("total")
    assert "hidden trajectories checked, 0 escapes" in proc.stderr
    # the same chunks in one process give the same numbers: nothing depends on the workers
    assert _counts(run(10_000, seed=0, workers=1).as_dict()) == _counts(got)


def test_a_chunk_is_fixed_by_seed_source_and_index():
    a, b = run_chunk(Chunk("random", 4, 0)), run_chunk(Chunk("random", 4, 0))
    other = run_chunk(Chunk("random", 4, 1))
    assert a == b and a.trajectories == CHUNK["random"] and a.hidden > 0
    assert (other.hidden, other.checks) != (a.hidden, a.checks)
    # a larger run starts with the smaller run's chunks
    small, large = run(3_000, sources=("random",)), run(6_000, sources=("random",))
    assert large.sources["random"].chunks > small.sources["random"].chunks
    first = [run_chunk(Chunk("random", i, 0)) for i in range(small.sources["random"].chunks)]
    assert sum(t.hidden for t in first) == small.sources["random"].tally.hidden


def _exit_code(argv) -> int:
    try:
        return main(argv)
    except SystemExit as exc:  # argparse's own refusals
        return exc.code


@pytest.mark.parametrize("args, needle", [
    (["--trajectories", "0"], "--trajectories must be >= 1, got 0"),
    (["--trajectories", "-5"], "--trajectories must be >= 1, got -5"),
    (["--trajectories", "1.5"], "--trajectories must be a whole number, got '1.5'"),
    (["--trajectories", "nan"], "--trajectories must be a whole number, got 'nan'"),
    (["--trajectories", "many"], "--trajectories must be a whole number, got 'many'"),
    (["--seed", "-1"], "--seed must be >= 0, got -1"),
    (["--seed", "x"], "argument --seed: invalid int value: 'x'"),
    (["--workers", "0"], "--workers must be >= 1, got 0"),
    (["--json", "FOLDER"], "is a folder; name the JSON file to write"),
])
def test_bad_flags_are_one_line_exit_2_and_write_nothing(args, needle, tmp_path, capsys):
    argv = ["soundness", *[str(tmp_path) if a == "FOLDER" else a for a in args]]
    if "--json" not in args:
        argv += ["--json", str(tmp_path / "out.json")]
    assert _exit_code(argv) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err, err
    assert list(tmp_path.iterdir()) == []


def test_a_full_disk_writing_the_json_is_one_line_and_leaves_nothing(tmp_path, monkeypatch, capsys):
    import errno
    import occsim.batch.outputs as outputs

    def disk_fills_up(data, sync=False):
        def write(tmp):
            with open(tmp, "wb") as fh:
                fh.write(data[: len(data) // 2])
            raise OSError(errno.ENOSPC, "No space left on device")
        return write

    monkeypatch.setattr(outputs, "_bytes_writer", disk_fills_up)
    out = tmp_path / "new" / "sound.json"
    assert main(["soundness", "--trajectories", "1", "--workers", "1", "--no-progress", "--json", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == f"occsim: error: cannot write {out}: No space left on device\n"
    assert list(tmp_path.iterdir()) == []  # neither the file, its temporary nor the folder made for it
