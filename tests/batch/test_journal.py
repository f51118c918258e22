"""The journal survives a kill mid-write: partial lines are skipped and sealed off."""

import math

from occsim.batch.journal import Journal, read_journal


def test_rows_round_trip_and_the_last_record_of_a_run_wins(tmp_path):
    path = tmp_path / "journal.jsonl"
    with Journal(path) as j:
        j.append({"run_id": "a", "status": "error", "progress_m": float("nan")})
        j.append({"run_id": "b", "status": "ok", "progress_m": 12.5, "goal_reached": True})
        j.append({"run_id": "a", "status": "ok", "progress_m": 3.0})
    rows = read_journal(path)
    assert list(rows) == ["b", "a"]
    assert rows["a"] == {"run_id": "a", "status": "ok", "progress_m": 3.0}
    assert rows["b"]["progress_m"] == 12.5 and rows["b"]["goal_reached"] is True


def test_a_partial_last_line_is_skipped_and_sealed_before_the_next_append(tmp_path):
    path = tmp_path / "journal.jsonl"
    with Journal(path) as j:
        j.append({"run_id": "a", "status": "ok", "x": float("nan")})
    with open(path, "a") as fh:
        fh.write('{"run_id": "b", "stat')  # what a SIGKILL mid-write leaves
    assert list(read_journal(path)) == ["a"] and math.isnan(read_journal(path)["a"]["x"])
    with Journal(path) as j:
        j.append({"run_id": "c", "status": "ok"})
    rows = read_journal(path)
    assert list(rows) == ["a", "c"]
    assert path.read_text().count("\n") == 3  # a, the sealed partial line, c


def test_a_missing_journal_reads_as_empty(tmp_path):
    assert read_journal(tmp_path / "none.jsonl") == {}
