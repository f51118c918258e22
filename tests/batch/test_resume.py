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
