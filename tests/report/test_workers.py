"""Drawing in worker processes: the same figures in the same order as drawing serially."""

from __future__ import annotations

import os
import threading
from pathlib import Path

import pytest
from report_synthetic import mixed_items, write_run

from hilbench.report import itemplots, workers


def test_pool_results_come_back_in_job_order() -> None:
    jobs = [-5, 3, -1, 0, -8, 2]
    assert workers.pool_map(abs, jobs, 2) == [5, 3, 1, 0, 8, 2]


def test_a_pool_whose_worker_dies_says_so_and_the_items_are_drawn_here(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    assert workers.pool_map(os._exit, [3, 3], 2) is None  # the worker process is gone
    items = mixed_items()[:2]
    run_dir = write_run(tmp_path, items, duration=60.0)
    monkeypatch.setattr(itemplots, "worker_count", lambda *_: 2)
    monkeypatch.setattr(itemplots, "pool_map", lambda *_: None)
    drawn = itemplots.draw_items(run_dir, items, [False, False])
    assert [len(d.figures) for d in drawn] == [2, 2]  # pose and track, drawn serially


def test_items_drawn_by_two_workers_are_the_bytes_drawn_serially(tmp_path: Path) -> None:
    items = mixed_items()[1:4]  # failed, marginal (odd seed: twin thrust axes), error
    run_dir = write_run(tmp_path, items, duration=60.0)
    jobs = [(run_dir, it, True) for it in items]
    serial = itemplots.draw_items(run_dir, items, [True] * len(items), workers=1)
    pooled = workers.pool_map(itemplots._draw_job, jobs, 2)
    assert pooled is not None
    assert [d.figures for d in pooled] == [d.figures for d in serial]
    assert [(d.note, d.full, d.log_alarms) for d in pooled] == [
        (d.note, d.full, d.log_alarms) for d in serial
    ]
    assert sum(len(d.figures) for d in serial) > 8  # figures were drawn, not only notes


def test_worker_count_is_bounded_by_the_request_the_cpus_and_the_jobs(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(workers, "available_cpus", lambda: 2)
    assert workers.worker_count(50) == 2
    assert workers.worker_count(50, requested=1) == 1
    assert workers.worker_count(3) == 1  # 3 jobs: a second worker would get one item
    monkeypatch.setattr(workers, "available_cpus", lambda: 1)
    assert workers.worker_count(50) == 1


def test_no_workers_are_forked_while_another_thread_runs(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(workers, "available_cpus", lambda: 2)
    release = threading.Event()
    other = threading.Thread(target=release.wait)
    other.start()
    try:
        assert workers.worker_count(50) == 1
    finally:
        release.set()
        other.join()
    assert workers.worker_count(50) == 2
