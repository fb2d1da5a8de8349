"""Pacing: lockstep (the default, deterministic) and real time (the wall clock).

Lockstep needs no clock: RemoteControlSystem.exchange waits, per tick, for the telegram that
carries the tick's sequence number or until `step_timeout`; the in-process link is a call.

Real time follows the thesis's two loops (section 4.4): a simulation loop every 0.150 s and a
communication loop every 0.010 s. `RealTimePacer` keeps a fixed grid of deadlines
t0 + k * period on time.monotonic(); wait() sleeps to the next one and records how late the
loop woke (lateness >= 0). An overrun does not shift later deadlines: the loop catches up, so
lateness measures the schedule, not just the last iteration. `TwoLoopPacer` runs both loops on
the communication grid, the simulation loop on every n-th tick.

What makes a loop late is mostly the operating system, not the loop's own work: on a loaded
machine a process that wakes from sleep waits for a CPU for up to the scheduler's time
slice (a few ms), however little it has to do. `spin` (busy-wait the last seconds before a
deadline) removes the timer's wake-up delay but not that wait; a real-time scheduling class
does (`realtime_priority`, opt-in: it needs the privilege, and it is what HIL rigs run at).
"""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np

REALTIME_PRIORITY = 10  # of 1-99: above ordinary work, below the kernel's own threads


@dataclass
class RealTimePacer:
    period: float  # s
    clock: Callable[[], float] = time.monotonic
    sleep: Callable[[float], None] = time.sleep
    spin: float = 0.0  # s before a deadline spent polling the clock instead of sleeping
    priority: int | None = None  # SCHED_FIFO priority of the paced loop; None: ordinary
    lateness: list[float] = field(default_factory=list)  # s, per iteration
    _t0: float | None = None
    _k: int = 0

    def scheduling(self) -> contextlib.AbstractContextManager[bool]:
        """The scheduler the paced loop runs under; yields whether it is the real-time one."""
        if self.priority is None:
            return contextlib.nullcontext(False)
        return realtime_priority(self.priority)

    def start(self) -> None:
        self._t0, self._k, self.lateness = self.clock(), 0, []

    @property
    def iteration(self) -> int:
        return self._k

    def wait(self) -> float:
        """Sleep until the next deadline; the lateness of this wake-up (s)."""
        if self._t0 is None:
            self.start()
        assert self._t0 is not None
        self._k += 1
        deadline = self._t0 + self._k * self.period
        remaining = deadline - self.clock() - self.spin
        if remaining > 0:
            self.sleep(remaining)  # the OS wakes a sleeper late by its timer slack and load
        while self.spin > 0 and self.clock() < deadline:
            pass  # busy-wait the last `spin` seconds: costs CPU, buys punctuality
        late = max(0.0, self.clock() - deadline)
        self.lateness.append(late)
        return late

    def summary_ms(self) -> dict[str, float]:
        """p50, p99 and max lateness in milliseconds."""
        return lateness_summary_ms(self.lateness)


def lateness_summary_ms(lateness: list[float]) -> dict[str, float]:
    if not lateness:
        return {"p50": 0.0, "p99": 0.0, "max": 0.0}
    a = np.asarray(lateness) * 1e3
    return {
        "p50": float(np.percentile(a, 50)),
        "p99": float(np.percentile(a, 99)),
        "max": float(a.max()),
    }


@dataclass
class TwoLoopPacer:
    """The thesis's simulation loop (slow) and communication loop (fast) on one clock."""

    simulation_period: float = 0.150
    communication_period: float = 0.010
    clock: Callable[[], float] = time.monotonic
    sleep: Callable[[float], None] = time.sleep
    spin: float = 0.0
    simulation_lateness: list[float] = field(default_factory=list)

    def __post_init__(self) -> None:
        ratio = self.simulation_period / self.communication_period
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError("simulation_period must be a whole multiple of communication_period")
        self.every = round(ratio)
        self.communication = RealTimePacer(
            self.communication_period, self.clock, self.sleep, self.spin
        )

    def wait(self) -> bool:
        """Wait for the next communication tick; True when the simulation loop is due too."""
        late = self.communication.wait()
        due = self.communication.iteration % self.every == 0
        if due:
            self.simulation_lateness.append(late)
        return due


@contextlib.contextmanager
def realtime_priority(priority: int = REALTIME_PRIORITY) -> Iterator[bool]:
    """Run the block under SCHED_FIFO at `priority` (Linux, with CAP_SYS_NICE or root);
    yields whether it could, and restores the process's previous policy afterwards.

    Without the privilege (or off Linux) it changes nothing and yields False: the loop
    then runs, and is late, as an ordinary process. A paced loop sleeps most of each period,
    so the real-time class costs other processes little CPU; the kernel's real-time
    throttling (sched_rt_runtime_us) bounds it in any case.
    """
    setscheduler = getattr(os, "sched_setscheduler", None)
    if setscheduler is None:
        yield False
        return
    before = os.sched_getscheduler(0), os.sched_getparam(0)
    try:
        setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (PermissionError, OSError):
        yield False
        return
    try:
        yield True
    finally:
        with contextlib.suppress(PermissionError, OSError):
            setscheduler(0, before[0], before[1])
