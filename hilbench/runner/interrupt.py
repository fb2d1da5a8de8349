"""Ctrl-C during a run: the first stops after the current items, the second at once.

The process that runs the session (pytest's, or xdist's controller) handles SIGINT. The
first one writes the run directory's stop file; every process that runs items looks for
it before each item and, when it is there, runs no more: the items already running finish
and are recorded, the rest are recorded as `not_run`. The second SIGINT (or a SIGTERM)
kills the item processes and stops the session at once; record and report are still
written.

xdist workers and the child process of each item ignore SIGINT (a terminal sends it to
the whole process group), so a KeyboardInterrupt there can only come from the control
system under test: it is that item's ERROR. In-process (`--hilbench-in-process`), a
KeyboardInterrupt counts as the user's only when this module's handler saw Ctrl-C twice.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from types import FrameType

from hilbench.runner import journal

STOP_FILE = ".stop"  # in the run directory, while a run is stopping


def stop_requested(run_dir: Path) -> bool:
    return (run_dir / STOP_FILE).exists()


class Interrupts:
    """The session's SIGINT/SIGTERM handler while a run is on."""

    def __init__(self, run_dir: Path, kill_workers: Callable[[], None]) -> None:
        self.run_dir = run_dir
        self.kill_workers = kill_workers
        self.count = 0
        self._previous: dict[int, object] = {}

    @property
    def requested(self) -> bool:
        return self.count > 0

    @property
    def at_once(self) -> bool:
        return self.count > 1

    def install(self) -> None:
        if threading.current_thread() is not threading.main_thread():
            return
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._previous[sig] = signal.signal(sig, self._handle)

    def restore(self) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)  # type: ignore[arg-type]
        self._previous.clear()
        with contextlib.suppress(OSError):
            (self.run_dir / STOP_FILE).unlink()

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        self.count += 1 if signum == signal.SIGINT else 2
        if self.count == 1:
            self.run_dir.mkdir(parents=True, exist_ok=True)
            (self.run_dir / STOP_FILE).touch()
            journal.append(
                self.run_dir, "interrupt", how="Ctrl-C: stop after the current items", t=time.time()
            )
            print(
                "\nhilbench: interrupted: finishing the items running now, then writing the "
                "record (Ctrl-C again to stop at once)",
                file=sys.stderr,
                flush=True,
            )
            return
        how = "Ctrl-C again: stop at once" if signum == signal.SIGINT else "SIGTERM: at once"
        with contextlib.suppress(OSError):
            journal.append(self.run_dir, "interrupt", how=how, t=time.time())
        self.kill_workers()
        raise KeyboardInterrupt


def ignore_in_worker() -> None:
    """A worker leaves Ctrl-C to the controller (and its children inherit the ignoring)."""
    if threading.current_thread() is threading.main_thread() and os.name == "posix":
        signal.signal(signal.SIGINT, signal.SIG_IGN)


ACTIVE: Interrupts | None = None  # the handler of a run in this process, for execute.simulate
