"""Resume logic of the batch runner without SUMO: a stand-in runner records what it runs."""

import pandas as pd

from occsim.batch.runner import JOURNAL, run_batch, trace_path
from occsim.batch.grid import load_experiment
from occsim.batch.worker import RunOutcome, parameter_row

GRID = """
planners = ["naive"]
seeds = 3
traces = "first_seed"
scenarios = ["own.toml"]
"""


class RecordingRunner:
    """Yields a made-up row per run (progress = 10 x seed) and remembers what it ran."""

    def __init__(self, fail_seed: int | None = None):
        self.ran: list[int] = []
        self.fail_seed = fail_seed

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return None

    def run(self, specs):
        for spec in specs:
            self.ran.append(spec.seed)
            row = parameter_row(spec)
            if spec.seed == self.fail_seed:
                row.update(status="error", error="RuntimeError: boom")
                yield RunOutcome(row, None)
                continue
            row.update(status="ok", progress_m=10.0 * spec.seed, ticks=3)
            trace = pd.DataFrame({"t": [0.0, 0.1, 0.2], "s": [0.0, 1.0, 2.0]}) if spec.keep_trace else None
            yield RunOutcome(row, trace)


def _setup(experiment_file, duration="2.0"):
    path = experiment_file(GRID)
    (path.parent / "own.toml").write_text(f'extends = "summit"\nduration_s = {duration}\n')
    return path


def test_resume_runs_only_what_is_missing_stale_or_failed(experiment_file, tmp_path):
    path = _setup(experiment_file)
    out = tmp_path / "out"
    first = RecordingRunner(fail_seed=2)
    result = run_batch(load_experiment(path), out, first, progress=False)
    assert first.ran == [0, 1, 2] and result.errors == 1
    assert result.table["progress_m"].tolist()[:2] == [0.0, 10.0]
    # nothing missing: nothing runs; with retry_errors only the failed seed runs
    again = RecordingRunner()
    assert run_batch(load_experiment(path), out, again, progress=False).executed == 0 and again.ran == []
    retry = RecordingRunner()
    result = run_batch(load_experiment(path), out, retry, retry_errors=True, progress=False)
    assert retry.ran == [2] and result.errors == 0 and result.table["progress_m"].tolist() == [0.0, 10.0, 20.0]
    # a kept trace that disappeared is run again
    trace_path(out, result.table["run_id"].iloc[0]).unlink()
    lost = RecordingRunner()
    run_batch(load_experiment(path), out, lost, progress=False)
    assert lost.ran == [0]


def test_a_changed_scenario_file_makes_its_rows_stale_but_keeps_run_ids(experiment_file, tmp_path):
    path = _setup(experiment_file)
    out = tmp_path / "out"
    before = load_experiment(path)
    run_batch(before, out, RecordingRunner(), progress=False)
    (path.parent / "own.toml").write_text('extends = "summit"\nduration_s = 2.5\n')
    after = load_experiment(path)
    assert [r.run_id for r in after.runs] == [r.run_id for r in before.runs]
    assert all(a.digest != b.digest for a, b in zip(after.runs, before.runs))
    rerun = RecordingRunner()
    result = run_batch(after, out, rerun, progress=False)
    assert rerun.ran == [0, 1, 2] and len(result.table) == 3
    assert set(result.table["scenario_digest"]) == {after.runs[0].digest}


def test_fresh_runs_everything_and_sets_the_old_journal_aside(experiment_file, tmp_path):
    path = _setup(experiment_file)
    out = tmp_path / "out"
    run_batch(load_experiment(path), out, RecordingRunner(), progress=False)
    old = (out / JOURNAL).read_text()
    fresh = RecordingRunner()
    result = run_batch(load_experiment(path), out, fresh, fresh=True, progress=False)
    assert fresh.ran == [0, 1, 2] and result.skipped == 0
    assert (out / "journal.prev.jsonl").read_text() == old
    assert (out / JOURNAL).read_text().count("\n") == 3


def test_rows_from_other_code_are_stale(experiment_file, tmp_path):
    import json

    path = _setup(experiment_file)
    out = tmp_path / "out"
    run_batch(load_experiment(path), out, RecordingRunner(), progress=False)
    lines = (out / JOURNAL).read_text().splitlines()
    rows = [json.loads(line) for line in lines]
    assert len({r["code_digest"] for r in rows}) == 1
    rows[1]["code_digest"] = "0" * 16     # as if another version of occsim had run seed 1
    (out / JOURNAL).write_text("".join(json.dumps(r) + "\n" for r in rows))
    rerun = RecordingRunner()
    result = run_batch(load_experiment(path), out, rerun, progress=False)
    assert rerun.ran == [1] and len(result.table) == 3 and result.table["code_digest"].nunique() == 1


# ---- a full disk while writing results (issue 23): nothing already written is lost -------------

FIVE = """
planners = ["naive"]
seeds = 5
traces = "all"
scenarios = ["own.toml"]
"""


def _cli_batch(experiment_file, monkeypatch):
    """(argv, runners): ``occsim batch`` on five made-up runs through the real command line,
    every runner it asks for recorded."""
    import occsim.batch.runner as batch_runner

    path = experiment_file(FIVE)
    (path.parent / "own.toml").write_text('extends = "summit"\nduration_s = 2.0\n')
    runners: list[RecordingRunner] = []

    def make_runner(workers=None, dask=None):
        runners.append(RecordingRunner())
        return runners[-1]

    monkeypatch.setattr(batch_runner, "make_runner", make_runner)
    out = path.parent / "out"
    return ["batch", str(path), "--out", str(out), "--no-progress"], out, runners


def _full_disk(after: int):
    """An OSError(ENOSPC) on every call after the first ``after``, as a disk filling up."""
    import errno

    calls = {"n": 0}

    def hit() -> bool:
        calls["n"] += 1
        return calls["n"] > after

    return hit, OSError(errno.ENOSPC, "No space left on device")


def _resume_finishes(argv, out, runners, capsys, ran_before):
    from occsim.cli import main

    capsys.readouterr()
    assert main(argv) == 0
    assert runners[-1].ran == [s for s in range(5) if s not in ran_before]
    table = pd.read_parquet(out / "runs.parquet")
    assert sorted(table["seed"]) == [0, 1, 2, 3, 4] and table["run_id"].is_unique
    assert sorted(table["progress_m"]) == [0.0, 10.0, 20.0, 30.0, 40.0]
    assert all(trace_path(out, rid).exists() for rid in table["run_id"])


def test_a_full_disk_writing_a_trace_keeps_every_earlier_run_and_resume_finishes(experiment_file, monkeypatch,
                                                                                  capsys):
    import occsim.batch.outputs as outputs
    from occsim.batch.journal import read_journal
    from occsim.cli import main

    argv, out, runners = _cli_batch(experiment_file, monkeypatch)
    full, error = _full_disk(after=2)
    real = outputs._parquet_writer

    def parquet_writer(frame):
        def write(tmp):
            real(frame)(tmp)
            if full():  # the third trace: half of it reaches the disk, then it is full
                with open(tmp, "r+b") as fh:
                    fh.truncate(fh.seek(0, 2) // 2)
                raise error
        return write

    monkeypatch.setattr(outputs, "_parquet_writer", parquet_writer)
    assert main(argv) == 2
    journal = out / JOURNAL
    assert runners[0].ran == [0, 1, 2]
    failed = trace_path(out, _run_id(argv, seed=2))
    assert capsys.readouterr().err == (
        f"occsim: error: cannot write {failed}: No space left on device; the 2 runs journalled so far are kept "
        f"in {journal}: free space and rerun the same command to resume\n")
    # the two runs before are on disk and readable: journal, table, traces; no temporary left
    assert sorted(r["seed"] for r in read_journal(journal).values()) == [0, 1]
    assert sorted(pd.read_parquet(out / "runs.parquet")["seed"]) == [0, 1]
    assert sorted(p.name for p in (out / "traces").iterdir()) == sorted(
        f"{rid}.parquet" for rid in read_journal(journal))
    assert all(len(pd.read_parquet(p)) == 3 for p in (out / "traces").iterdir())
    monkeypatch.setattr(outputs, "_parquet_writer", real)
    _resume_finishes(argv, out, runners, capsys, ran_before=[0, 1])


def _run_id(argv, seed: int) -> str:
    return next(r.run_id for r in load_experiment(argv[1]).runs if r.seed == seed)


def test_a_full_disk_in_the_middle_of_a_journal_line_loses_no_earlier_line(experiment_file, monkeypatch, capsys):
    from occsim.batch.journal import Journal, read_journal
    from occsim.cli import main

    argv, out, runners = _cli_batch(experiment_file, monkeypatch)
    full, error = _full_disk(after=2)
    real_sync = Journal._sync

    def sync(self):
        real_sync(self)
        if full():  # the third run's line: only its first half reached the disk
            size = self.path.stat().st_size
            last = self.path.read_bytes().rstrip(b"\n").rsplit(b"\n", 1)[-1]
            with open(self.path, "r+b") as fh:
                fh.truncate(size - len(last) // 2 - 1)
            raise error

    monkeypatch.setattr(Journal, "_sync", sync)
    assert main(argv) == 2
    journal = out / JOURNAL
    assert capsys.readouterr().err == (
        f"occsim: error: cannot write {journal}: No space left on device; the 2 runs journalled so far are kept "
        f"in {journal}: free space and rerun the same command to resume\n")
    assert not journal.read_text().endswith("\n")  # the torn line
    assert sorted(r["seed"] for r in read_journal(journal).values()) == [0, 1]
    assert sorted(pd.read_parquet(out / "runs.parquet")["seed"]) == [0, 1]
    monkeypatch.setattr(Journal, "_sync", real_sync)
    # the third run's trace was written before its line: it is run again and rewritten
    _resume_finishes(argv, out, runners, capsys, ran_before=[0, 1])
    lines = journal.read_text().splitlines()
    assert len(lines) == 6 and len(read_journal(journal)) == 5  # five rows and the sealed torn line


def test_a_full_disk_rewriting_the_runs_table_keeps_the_last_good_table(experiment_file, monkeypatch, capsys):
    import occsim.batch.runs_table as runs_table
    from occsim.cli import main

    argv, out, runners = _cli_batch(experiment_file, monkeypatch)
    full, error = _full_disk(after=1)
    real = runs_table.temporary_beside

    def temporary_beside(path, write, suffix=""):
        def failing(tmp):
            write(tmp)
            if full():
                raise error
        return real(path, failing, suffix)

    monkeypatch.setattr(runs_table, "temporary_beside", temporary_beside)
    assert main(argv) == 2
    table = out / "runs.parquet"
    assert capsys.readouterr().err == (
        f"occsim: error: cannot write {table}: No space left on device; the 5 runs journalled so far are kept "
        f"in {out / JOURNAL}: free space and rerun the same command to resume\n")
    assert len(pd.read_parquet(table)) == 1  # the table written after the first run, whole
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary left
    monkeypatch.setattr(runs_table, "temporary_beside", real)
    _resume_finishes(argv, out, runners, capsys, ran_before=[0, 1, 2, 3, 4])
