"""Campaigns end to end: local workers and a real Dask cluster give the same rows; a worker
killed mid-sample is retried and the retry recorded; a campaign killed mid-run resumes
without losing or repeating a sample."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from tests.campaign.conftest import DATA, ROOT, cli, env

pytest.importorskip("duckdb", reason="the campaign extra: pip install hilbench[campaign]")

# what a sample's row says about the vehicle (the rest, wall time and attempts, is about
# the machine that ran it)
VARIES = {"wall_time", "attempts", "lost", "log_file"}


def rows(out: Path) -> list[dict[str, Any]]:
    lines = (out / "rows.jsonl").read_text().splitlines()
    return [json.loads(line) for line in lines if line.strip()]


def comparable(out: Path) -> list[dict[str, Any]]:
    import pyarrow.parquet as pq

    table = pq.read_table(out / "samples" / "part-0.parquet").to_pylist()
    return sorted(({k: v for k, v in r.items() if k not in VARIES} for r in table), key=str)


def start(*args: str) -> subprocess.Popen[str]:
    code = "import sys;from hilbench.cli import main;sys.exit(main())"
    return subprocess.Popen(
        [sys.executable, "-c", code, *args],
        cwd=ROOT,
        env=env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def children(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    return [int(p) for p in text.split()]


@pytest.fixture(scope="module")
def local_small(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("local") / "small"
    done = cli("campaign", str(DATA / "small.yaml"), "--out", str(out), "--workers", "2", "-q")
    assert done.returncode == 0, done.stdout + done.stderr
    return out


def test_local_campaign_has_a_row_per_sample_and_a_report(local_small: Path) -> None:
    got = rows(local_small)
    assert len(got) == 16  # 4 directions x 2 speeds x 2 Monte Carlo seeds
    assert len({r["key"] for r in got}) == 16
    assert {r["status"] for r in got} <= {"passed", "failed"}
    # 1.5 m/s is far beyond what Minerva's thrusters can hold (the 2 m are gone within the
    # 4 s); 0.1 m/s is well within
    assert all(r["status"] == "failed" for r in got if r["p_speed"] == 1.5)
    assert all(r["status"] == "passed" for r in got if r["p_speed"] == 0.1)
    slow = {(r["p_direction"], r["seed"]): r for r in got if r["p_speed"] == 0.1}
    for r in got:
        if r["p_speed"] == 1.5:  # the same direction and seed, slower: a smaller footprint
            calm = slow[(r["p_direction"], r["seed"])]
            assert calm["c_horizontal_footprint_measured"] < r["c_horizontal_footprint_measured"]
    html = (local_small / "report.html").read_text()
    assert "Clopper-Pearson" in html and "<script" not in html


def test_query_answers_sql_over_the_samples(local_small: Path) -> None:
    done = cli(
        "campaign", "query", str(local_small),
        "SELECT p_speed, count(*) AS n, count(*) FILTER (WHERE status = 'passed') AS passed "
        "FROM samples GROUP BY p_speed ORDER BY p_speed", "--csv",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["p_speed,n,passed", "0.1,8,8", "1.5,8,0"]
    bad = cli("campaign", "query", str(local_small), "SELECT nope FROM samples")
    assert bad.returncode == 2 and "nope" in bad.stderr and "Traceback" not in bad.stderr


def test_dask_cluster_gives_the_same_rows(
    local_small: Path, dask_cluster: str, tmp_path: Path
) -> None:
    out = tmp_path / "dask"
    done = cli(
        "campaign", str(DATA / "small.yaml"), "--out", str(out), "--scheduler", dask_cluster,
        "-q", "--no-report",
    )  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    assert comparable(out) == comparable(local_small)


def test_local_worker_killed_mid_sample_is_retried_and_recorded(tmp_path: Path) -> None:
    out = tmp_path / "kill-worker"
    proc = start("campaign", str(DATA / "kill.yaml"), "--out", str(out), "--workers", "2")
    killed = None
    seen: set[int] = set()
    deadline = time.monotonic() + 120
    while killed is None and time.monotonic() < deadline and proc.poll() is None:
        kids = children(proc.pid)
        started = [k for k in kids if k not in seen]  # forked for a sample since the last look
        seen.update(kids)
        if started and (out / "rows.jsonl").is_file() and rows(out):
            # a sample takes about a second: 0.2 s after its fork the worker is inside it (a
            # worker killed after its sample has ended would rightly need no retry)
            time.sleep(0.2)
            if started[0] in children(proc.pid):
                os.kill(started[0], signal.SIGKILL)
                killed = started[0]
        time.sleep(0.01)
    text, _ = proc.communicate(timeout=300)
    assert killed is not None, text
    assert proc.returncode == 0, text
    got = rows(out)
    assert len(got) == 8 and len({r["key"] for r in got}) == 8, text
    retried = [r for r in got if r["attempts"] > 1]
    assert len(retried) == 1, text
    assert "signal 9" in retried[0]["lost"][0]
    assert retried[0]["status"] in ("passed", "failed")


def test_killed_campaign_resumes_without_losing_or_repeating(tmp_path: Path) -> None:
    out = tmp_path / "resume"
    proc = start("campaign", str(DATA / "kill.yaml"), "--out", str(out), "--workers", "2")
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if (out / "rows.jsonl").is_file() and len(rows(out)) >= 3:
            break
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)  # no clean-up at all: the coordinator just vanishes
    proc.wait(timeout=30)
    before = {r["key"] for r in rows(out)}
    assert 3 <= len(before) < 8
    done = cli("campaign", str(DATA / "kill.yaml"), "--out", str(out), "-q", "--no-report")
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"{len(before)} already done" in done.stdout
    after = rows(out)
    assert len(after) == 8 and len({r["key"] for r in after}) == 8
    assert {r["key"] for r in after[: len(before)]} == before


def test_dask_worker_killed_mid_sample_is_retried(dask_cluster: str, tmp_path: Path) -> None:
    from distributed import Client

    out = tmp_path / "dask-kill"
    client = Client(dask_cluster, timeout=10, set_as_default=False)
    try:
        proc = start("campaign", str(DATA / "kill.yaml"), "--out", str(out), "--scheduler",
                     dask_cluster, "--no-report")  # fmt: skip
        killed = None
        deadline = time.monotonic() + 120
        while killed is None and time.monotonic() < deadline and proc.poll() is None:
            busy = {w: t for w, t in client.processing().items() if t}
            if busy and (out / "rows.jsonl").is_file() and rows(out):
                worker = next(iter(busy))
                killed = client.run(os.getpid, workers=[worker])[worker]
                os.kill(killed, signal.SIGKILL)  # the nanny starts a new one
            time.sleep(0.02)
        text, _ = proc.communicate(timeout=300)
    finally:
        client.close()
    assert killed is not None, text
    assert proc.returncode == 0, text
    got = rows(out)
    assert len(got) == 8 and len({r["key"] for r in got}) == 8, text
    assert any(r["attempts"] > 1 for r in got), text


def test_search_limits_are_bracketed_by_their_probes(tmp_path: Path) -> None:
    out = tmp_path / "search"
    done = cli("campaign", str(DATA / "search.yaml"), "--out", str(out), "-q")
    assert done.returncode == 0, done.stdout + done.stderr
    import pyarrow.parquet as pq

    limits = pq.read_table(out / "limits.parquet").to_pylist()
    probes = rows(out)
    assert {r["p_failure"] for r in limits} == {"none", "1"}
    by_failure: dict[str, float] = {}
    for lim in limits:
        mine = [r for r in probes if r["group"] == lim["group"]]
        assert len(mine) == lim["probes"]
        passed = [r["p_speed"] for r in mine if r["status"] == "passed"]
        failed = [r["p_speed"] for r in mine if r["status"] != "passed"]
        assert lim["limit"] == max(passed) and lim["fails_at"] == min(failed)
        assert lim["fails_at"] - lim["limit"] <= 0.4
        by_failure[lim["p_failure"]] = lim["limit"]
    # a current across the vehicle with its only lateral thruster gone: never easier
    assert by_failure["1"] <= by_failure["none"]
    assert "capability plot" in (out / "report.html").read_text()
