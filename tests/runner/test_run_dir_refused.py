"""A run directory that holds a run is refused unless --overwrite, which clears its items;
the record and the item files are written whole (a temporary file renamed)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from test_plugin import record, run, write_case

from hilbench.runner import results


def test_a_second_run_into_the_same_folder_is_refused_and_overwrite_clears_the_old_items(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    first, second = tmp_path / "first", tmp_path / "second"
    first.mkdir()
    second.mkdir()
    write_case(first, "old", duration=1)
    write_case(second, "new", duration=1)
    out = tmp_path / "out"
    assert run([str(first), "--out", str(out)]) == 0
    assert run([str(second), "--out", str(out)]) == 2
    assert "already holds a run" in capsys.readouterr().err
    assert set(record(out)) == {"old"}  # untouched
    (out / "notes.txt").write_text("the user's own file")
    assert run([str(second), "--out", str(out), "--overwrite"]) == 0
    assert set(record(out)) == {"new"}  # no stale item mixed in
    assert sorted(p.name for p in (out / "items").iterdir()) == ["new.json"]
    assert not (out / "logs" / "old.parquet").exists()
    assert (out / "notes.txt").read_text() == "the user's own file"
    assert not list(out.rglob("*.tmp"))  # atomic writes leave no temporary file behind


def test_default_run_folders_of_the_same_second_do_not_collide(tmp_path: Path) -> None:
    a = results.default_run_dir(tmp_path)
    a.mkdir()
    b = results.default_run_dir(tmp_path)
    assert b != a and b.name.startswith(a.name)


def test_the_journal_lists_collection_start_and_finish_of_every_item(tmp_path: Path) -> None:
    case = write_case(tmp_path, "journaled", duration=1)
    out = tmp_path / "out"
    assert run([str(case), "--out", str(out)]) == 0
    lines = [json.loads(x) for x in (out / "journal.jsonl").read_text().splitlines()]
    assert [e["event"] for e in lines] == ["collected", "start", "finish", "end"]
    assert lines[0]["items"][0]["id"] == "journaled"
    assert lines[2]["status"] == "passed" and lines[3]["exitstatus"] == 0
