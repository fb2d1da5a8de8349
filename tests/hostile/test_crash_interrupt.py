"""Ctrl-C: the first stops after the current item and writes record and report, the rest
not run; a second stops at once. Either way the exit code is 3, not a usage error's 2."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

from hostile_crash_run import hilbench_process, items, wait_for_start, write_case


def _cases(tmp_path: Path, running: str) -> tuple[Path, Path]:
    cases = tmp_path / "cases"
    cases.mkdir()
    write_case(cases, "a-pass")
    write_case(cases, "b-running", running, duration=20)
    write_case(cases, "c-pass")
    return cases, tmp_path / "out"


def test_a_first_ctrl_c_lets_the_running_item_finish_and_records_the_rest_as_not_run(
    tmp_path: Path,
) -> None:
    cases, out = _cases(tmp_path, "Slow")
    run = hilbench_process(
        ["run", str(cases), "--out", str(out), "-p", "no:cacheprovider"], tmp_path
    )
    wait_for_start(out, "b-running")
    os.killpg(run.pid, signal.SIGINT)  # as a terminal does: the whole process group
    assert run.wait(timeout=300) == 3
    got = items(out)
    assert {k: v["status"] for k, v in got.items()} == {
        "a-pass": "passed",
        "b-running": "passed",  # finished, and judged
        "c-pass": "not_run",
    }
    assert got["c-pass"]["reason"] == (
        "not run: interrupted: Ctrl-C stopped the run before this item"
    )
    assert (out / "index.html").is_file() and not (out / ".stop").exists()


def test_a_second_ctrl_c_stops_at_once_and_still_writes_the_record(tmp_path: Path) -> None:
    cases, out = _cases(tmp_path, "Hang")
    run = hilbench_process(
        ["run", str(cases), "--out", str(out), "--hilbench-no-report", "-p", "no:cacheprovider"],
        tmp_path,
    )
    wait_for_start(out, "b-running")
    os.killpg(run.pid, signal.SIGINT)
    time.sleep(0.5)
    stopped = time.monotonic()
    os.killpg(run.pid, signal.SIGINT)
    assert run.wait(timeout=60) == 3
    assert time.monotonic() - stopped < 30  # not the hang's 60 s, nor the 600 s limit
    got = items(out)
    assert {k: v["status"] for k, v in got.items()} == {
        "a-pass": "passed",
        "b-running": "not_run",
        "c-pass": "not_run",
    }
    assert got["b-running"]["reason"].startswith("not finished: the run ended while this item")
