"""`hilbench report` on a run directory without record.json (the run was killed): the record
is rebuilt from the journal and the item files; the collected items without one are not run."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.runner import journal, results
from hilbench.runner.record import ItemRecord


def test_report_rebuilds_the_record_of_an_unfinished_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    ids = ["a", "b", "c"]
    meta = [journal.CollectedItem(nodeid=f"x.yaml::{i}", id=i, title=f"item {i}") for i in ids]
    journal.append(out, "collected", items=[m.model_dump() for m in meta], t=1.8e9)
    journal.started(out, "a", "x.yaml::a")
    results.save_item(out, ItemRecord(id="a", title="item a", status="failed", reason="too far"))
    journal.finished(out, "a", "failed")
    journal.started(out, "b", "x.yaml::b")
    with (out / journal.JOURNAL_FILE).open("a") as f:
        f.write('{"event": "finish", "id": "b", "sta')  # the kill came mid-line
    assert main(["report", str(out)]) == 0
    assert "rebuilt from its journal" in capsys.readouterr().err
    record = json.loads((out / "record.json").read_text())
    got = {i["id"]: (i["status"], i["title"]) for i in record["items"]}
    assert got == {
        "a": ("failed", "item a"),
        "b": ("not_run", "item b"),
        "c": ("not_run", "item c"),
    }
    assert record["started"].startswith("2027-01-15")  # 1.8e9 s after the epoch
    page = (out / "index.html").read_text()
    assert page.count("s-not_run") >= 4 and "too far" in page


def test_a_folder_with_neither_record_nor_journal_is_still_refused(tmp_path: Path) -> None:
    (tmp_path / "items").mkdir()
    assert main(["report", str(tmp_path)]) == 2


def test_not_run_is_a_regression_in_compare_and_the_worst_coverage_after_errors() -> None:
    from hilbench.report.compare import item_change
    from hilbench.report.traceability import Coverage

    ran = ItemRecord(id="a", status="passed")
    missing = ItemRecord(id="a", status="not_run", reason="not run: interrupted")
    assert item_change(ran, missing).kind == "regression"
    assert item_change(missing, ran).kind == "improvement"
    skipped = ItemRecord(id="b", status="skipped")
    assert Coverage("F-1", "", "", [ran, missing, skipped], True).result == "not_run"
    errored = ItemRecord(id="c", status="error")
    assert Coverage("F-1", "", "", [missing, errored], True).result == "error"
