"""`kill -9` of a `hilbench run` part way: `hilbench report DIR` rebuilds the record and the
report from the item files and the journal, the finished items with their verdicts and the
rest as not run."""

from __future__ import annotations

import json
import os
import signal
import time
from pathlib import Path

from hostile_crash_run import hilbench_process, items, wait_for_start, write_case

from hilbench.cli import main


def test_a_killed_run_is_rebuilt_by_report_with_the_rest_not_run(tmp_path: Path) -> None:
    cases = tmp_path / "cases"
    cases.mkdir()
    write_case(cases, "a-pass")
    write_case(cases, "b-pass")
    write_case(cases, "c-hangs-when-killed", "Hang", duration=5)
    write_case(cases, "d-never-started")
    out = tmp_path / "out"
    run = hilbench_process(
        ["run", str(cases), "--out", str(out), "-p", "no:cacheprovider"], tmp_path
    )
    try:
        wait_for_start(out, "c-hangs-when-killed")
        time.sleep(0.5)
    finally:
        os.killpg(run.pid, signal.SIGKILL)  # the bench and everything it started
        run.wait()
    assert not (out / "record.json").exists()

    assert main(["report", str(out)]) == 0
    got = items(out)
    assert {k: v["status"] for k, v in got.items()} == {
        "a-pass": "passed",
        "b-pass": "passed",
        "c-hangs-when-killed": "not_run",
        "d-never-started": "not_run",
    }
    assert got["c-hangs-when-killed"]["reason"].startswith("not finished: the run ended while")
    assert got["d-never-started"]["reason"].startswith("not run:")
    assert got["a-pass"]["criteria"][0]["verdict"] == "pass"  # the finished items' evidence
    page = (out / "index.html").read_text()
    assert "Not a complete run: 0 item(s) in error and 2 not run" in page
    assert page.count('class="status s-not_run"') >= 4
    record = json.loads((out / "record.json").read_text())
    assert record["started"]  # from the journal's first entry
