"""Real-time pacing on a fixed deadline grid; lateness recorded per iteration."""

from __future__ import annotations

import os

import pytest

from hilbench.protocol.pacing import (
    RealTimePacer,
    TwoLoopPacer,
    lateness_summary_ms,
    realtime_priority,
)


class FakeClock:
    """sleep() overshoots by the next value of `oversleep`, like a busy machine."""

    def __init__(self, oversleep: list[float]) -> None:
        self.now, self.oversleep = 100.0, list(oversleep)

    def clock(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.now += seconds + (self.oversleep.pop(0) if self.oversleep else 0.0)


def test_lateness_is_wake_time_minus_deadline():
    c = FakeClock([0.001, 0.0, 0.004])
    pacer = RealTimePacer(0.010, c.clock, c.sleep)
    pacer.start()
    late = [pacer.wait() for _ in range(4)]
    assert late == pytest.approx([0.001, 0.0, 0.004, 0.0])
    assert c.now == pytest.approx(100.040)  # deadlines stay on the grid t0 + k * period


def test_an_overrun_does_not_shift_later_deadlines():
    c = FakeClock([])
    pacer = RealTimePacer(0.010, c.clock, c.sleep)
    pacer.start()
    pacer.wait()
    c.now += 0.025  # the loop body overran by 1.5 periods
    assert pacer.wait() == pytest.approx(0.015)  # woke at 100.035 for the 100.020 deadline
    assert pacer.wait() == pytest.approx(0.005)  # 100.035 vs 100.030: catching up
    assert pacer.wait() == pytest.approx(0.0)


def test_two_loops_sim_every_fifteenth_comm_tick():
    c = FakeClock([])
    pacer = TwoLoopPacer(0.150, 0.010, c.clock, c.sleep)
    due = [pacer.wait() for _ in range(45)]
    assert [i + 1 for i, d in enumerate(due) if d] == [15, 30, 45]
    with pytest.raises(ValueError, match="whole multiple"):
        TwoLoopPacer(0.15, 0.04)


def test_summary_in_milliseconds():
    s = lateness_summary_ms([0.001] * 99 + [0.010])
    assert s["p50"] == pytest.approx(1.0)
    assert s["max"] == pytest.approx(10.0)
    assert lateness_summary_ms([]) == {"p50": 0.0, "p99": 0.0, "max": 0.0}


def test_realtime_priority_is_scoped_to_the_block():
    before = os.sched_getscheduler(0), os.sched_getparam(0).sched_priority
    with realtime_priority(5) as fifo:
        policy = os.sched_getscheduler(0)
        assert policy == (os.SCHED_FIFO if fifo else before[0])
    assert (os.sched_getscheduler(0), os.sched_getparam(0).sched_priority) == before


def test_realtime_priority_without_the_privilege_changes_nothing(monkeypatch):
    def refuse(pid: int, policy: int, param: os.sched_param) -> None:
        raise PermissionError("not permitted")

    before = os.sched_getscheduler(0)
    monkeypatch.setattr(os, "sched_setscheduler", refuse)
    with realtime_priority() as fifo:
        assert fifo is False
        assert os.sched_getscheduler(0) == before
