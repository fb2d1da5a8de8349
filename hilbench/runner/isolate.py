"""Each test item in a child process of its own: nothing the system under test does to its
process (os._exit, a native crash, a hang that swallows every interrupt, a runaway
allocation) can end or stall the run.

The process running pytest forks before the item (the child inherits every import and
compiled kernel, so a fork costs milliseconds, not a fresh interpreter's seconds); the
child simulates, judges and writes the item's record, then exits. The parent watches it:
it drains the child's stdout and stderr through a pipe into a capped buffer, kills the
child past the wall-clock limit (plus a grace for SIGALRM to stop it politely) or past the
memory limit (resident size from /proc), and, when the child ends without a record, says
how it ended. SIGKILL from the parent is the one stop no code in the child can refuse.
"""

from __future__ import annotations

import contextlib
import ctypes
import io
import math
import os
import select
import signal
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass

from hilbench.runner import interrupt
from hilbench.runner.capture import CappedOutput
from hilbench.runner.limits import GRACE_S, Limits, rss_bytes, size_text

POLL_S = 0.05
DRAIN_AFTER_END = 4 * 1024 * 1024  # bytes read once the child ended (a grandchild may go on)


def available() -> bool:
    return hasattr(os, "fork") and sys.platform.startswith("linux")


@dataclass
class Ended:
    exit_code: int  # negative: killed by that signal
    breach: str | None  # why the parent killed it, if it did
    output: CappedOutput
    wall_time: float


def run_in_child(work: Callable[[], None], limits: Limits) -> Ended:
    """work() in a forked child, within `limits`; returns how the child ended."""
    for stream in (sys.stdout, sys.stderr):  # nothing buffered is printed twice
        with contextlib.suppress(Exception):
            stream.flush()
    r, w = os.pipe()
    t0 = time.monotonic()
    parent = os.getpid()
    pid = os.fork()
    if pid == 0:  # pragma: no cover (measured in the child, which never returns)
        _child(work, r, w, parent)
    os.close(w)
    try:
        return _watch(pid, r, limits, t0)
    finally:
        os.close(r)


def _child(work: Callable[[], None], r: int, w: int, parent: int) -> None:
    code = 1
    try:
        os.close(r)
        _die_with(parent)
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the run's: the parent's
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        interrupt.ACTIVE = None
        os.dup2(w, 1)
        os.dup2(w, 2)
        os.close(w)
        sys.stdout = _text(1)
        sys.stderr = _text(2)
        work()
        code = 0
    except BaseException:
        with contextlib.suppress(BaseException):
            traceback.print_exc()
    finally:
        os._exit(code)


def _text(fd: int) -> io.TextIOWrapper:
    raw = io.FileIO(fd, "w", closefd=False)
    return io.TextIOWrapper(raw, encoding="utf-8", errors="replace", write_through=True)


def _die_with(parent: int) -> None:
    """The child is killed when the bench process dies (kill -9 of a run leaves no orphan
    running a simulation)."""
    with contextlib.suppress(Exception):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)


def _watch(pid: int, r: int, limits: Limits, t0: float) -> Ended:
    sink = CappedOutput(limits.output if limits.output > 0 else 1 << 62)
    deadline = t0 + limits.timeout + GRACE_S if limits.timeout > 0 else math.inf
    breach: str | None = None
    reading, checked, nap = True, 0.0, 0.001
    try:
        while True:
            if reading:
                ready, _, _ = select.select([r], [], [], POLL_S)
                if ready:
                    chunk = os.read(r, 65536)
                    sink.add(chunk)
                    if not chunk:  # the child is ending, most likely: look at once
                        reading, checked = False, 0.0
            else:
                time.sleep(nap)
                nap = min(2 * nap, POLL_S)
            now = time.monotonic()
            if now - checked < POLL_S:
                continue
            checked = now
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                break
            breach = _breach(pid, now, deadline, limits)
            if breach is not None:
                os.kill(pid, signal.SIGKILL)
                _, status = os.waitpid(pid, 0)
                break
    except BaseException:  # the user's second Ctrl-C: the item goes with the run
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
        raise
    if reading:
        _drain(r, sink)
    return Ended(os.waitstatus_to_exitcode(status), breach, sink, time.monotonic() - t0)


def _breach(pid: int, now: float, deadline: float, limits: Limits) -> str | None:
    if now > deadline:
        return (
            f"timeout: wall-clock limit of {limits.timeout:g} s exceeded, and the control "
            f"system did not give control back within {GRACE_S:g} s more (it blocks or "
            "swallows the interrupt); the process running the item was killed"
        )
    if limits.memory > 0:
        rss = rss_bytes(pid)
        if rss is not None and rss > limits.memory:
            return (
                f"memory limit of {size_text(limits.memory)} exceeded: the process running "
                f"the item reached {size_text(rss)} resident; it was killed"
            )
    return None


def _drain(r: int, sink: CappedOutput) -> None:
    os.set_blocking(r, False)
    taken = 0
    with contextlib.suppress(BlockingIOError):
        while taken < DRAIN_AFTER_END and (chunk := os.read(r, 65536)):
            sink.add(chunk)
            taken += len(chunk)


def exit_reason(exit_code: int) -> str:
    """How a child that left no record ended, for the item's ERROR."""
    if exit_code < 0:
        try:
            name = signal.Signals(-exit_code).name
        except ValueError:
            name = "unknown signal"
        hint = (
            "a crash in native code"
            if name in ("SIGSEGV", "SIGBUS", "SIGABRT", "SIGILL", "SIGFPE")
            else "from outside the bench, or the system's out-of-memory killer"
        )
        how = f"was killed by signal {-exit_code} ({name}; {hint})"
    else:
        how = f"exited with status {exit_code} (os._exit in the control system?)"
    return f"crashed: the process running the item {how} before reporting a result"
