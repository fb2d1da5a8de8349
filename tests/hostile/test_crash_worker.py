"""With -n 2, an xdist worker killed under an item (kill -9) is that item's ERROR, found
through xdist's crash handling, and counted in record.json, the summary and the report."""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile_crash_run import items, run, write_case


def test_a_killed_worker_is_its_items_error_and_the_run_goes_on(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cases = tmp_path / "cases"
    cases.mkdir()
    for name in ("a-pass", "c-pass", "d-pass", "e-pass"):
        write_case(cases, name)
    write_case(cases, "b-kills-its-worker", "KillsItsWorker")
    out = tmp_path / "out"
    assert run([str(cases), "--out", str(out), "-n", "2"], report=True) == 1
    got = items(out)
    assert set(got) == {"a-pass", "b-kills-its-worker", "c-pass", "d-pass", "e-pass"}
    item = got["b-kills-its-worker"]
    assert item["status"] == "error"
    assert item["reason"].startswith("worker crashed: the process running the item was killed")
    assert "signal 9 (SIGKILL)" in item["reason"]
    assert item["title"] == "b-kills-its-worker"  # its identity, from the journal
    assert all(got[i]["status"] == "passed" for i in ("a-pass", "c-pass", "d-pass", "e-pass"))
    console = capsys.readouterr().out
    assert "1 error, 4 passed" in console  # the hilbench summary's count line
    assert "ERROR: worker crashed" in console
    page = (out / "index.html").read_text()
    assert "Not a complete run: 1 item(s) in error" in page and "worker crashed" in page
