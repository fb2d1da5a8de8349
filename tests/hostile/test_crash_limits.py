"""Limits the system under test cannot defeat: wall clock (with SIGALRM ignored and every
exception swallowed), resident memory, and the output kept per item."""

from __future__ import annotations

import io
import json
import os
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from hostile_crash_run import items, run, write_case

from hilbench.runner.limits import rss_bytes


@pytest.fixture(scope="module")
def limited(
    tmp_path_factory: pytest.TempPathFactory,
) -> tuple[int, dict[str, dict[str, Any]], str, Path]:
    cases = tmp_path_factory.mktemp("cases")
    write_case(cases, "a-before")
    write_case(cases, "b-stubborn-hang", "StubbornHang")
    write_case(cases, "d-chatty", "Chatty")
    write_case(cases, "e-after")
    out = tmp_path_factory.mktemp("limits-out") / "out"
    args = [str(cases), "--out", str(out), "--timeout", "10"]
    code, console = _console(lambda: run(args))
    return code, items(out), console, out


@pytest.fixture(scope="module")
def hog(tmp_path_factory: pytest.TempPathFactory) -> dict[str, dict[str, Any]]:
    cases = tmp_path_factory.mktemp("hog")
    write_case(cases, "a-before")
    write_case(cases, "b-memory-hog", "MemoryHog", duration=20)
    out = tmp_path_factory.mktemp("hog-out") / "out"
    # the item's process starts as a copy of this one: the limit is 1 GiB above that
    limit = (rss_bytes(os.getpid()) or 0) + 1024**3
    run([str(cases), "--out", str(out), "--timeout", "120", "--memory-limit", str(limit)])
    return items(out)


def _console(fn: Callable[[], int]) -> tuple[int, str]:
    """fn()'s exit code and all it printed, Python-level and to file descriptors 1 and 2."""
    saved_streams, saved_fds = (sys.stdout, sys.stderr), (os.dup(1), os.dup(2))
    with tempfile.TemporaryFile("w+b") as f:
        text = io.TextIOWrapper(f, encoding="utf-8", write_through=True)
        os.dup2(f.fileno(), 1)
        os.dup2(f.fileno(), 2)
        sys.stdout = sys.stderr = text
        try:
            code = fn()
        finally:
            sys.stdout, sys.stderr = saved_streams
            for fd, saved in zip((1, 2), saved_fds, strict=True):
                os.dup2(saved, fd)
                os.close(saved)
        f.seek(0)
        return code, f.read().decode("utf-8", "replace")


def test_a_hang_that_ignores_sigalrm_and_swallows_exceptions_is_killed_at_its_limit(
    limited: Any,
) -> None:
    code, got, _, _ = limited
    item = got["b-stubborn-hang"]
    assert item["status"] == "error" and code == 1
    assert item["reason"].startswith("timeout: wall-clock limit of 10 s exceeded")
    assert "was killed" in item["reason"]
    assert 12.0 <= item["wall_time"] < 60.0  # the limit and the grace, then killed
    assert got["e-after"]["status"] == "passed"


def test_a_runaway_allocation_is_stopped_at_the_memory_limit(hog: Any) -> None:
    got = hog
    item = got["b-memory-hog"]
    assert item["status"] == "error"
    assert item["reason"].startswith("memory limit of ") and "exceeded" in item["reason"]
    assert item["sim_time"] == 0.0  # killed from outside: no simulated end time came back
    assert got["a-before"]["status"] == "passed"


def test_output_beyond_the_cap_is_dropped_and_counted(limited: Any) -> None:
    _, got, _, out = limited
    item = got["d-chatty"]
    assert item["status"] == "passed"
    # 20 control steps of 2 MB + 64 KB, of which 1 MB is kept
    assert item["output_discarded"] > 30 * 1024**2
    record = json.loads((out / "record.json").read_text())
    assert record["limits"]["output_cap_bytes"] == 1024**2
    assert record["limits"]["isolation"] == "child process per item"


def test_the_console_gets_the_capped_output_only(limited: Any) -> None:
    _, _, console, _ = limited
    assert len(console) < 3 * 1024**2  # 1 MB kept of d-chatty's 40 MB, and the summary
