"""A test item run with the live console (hilbench.runner.execute calls these).

`open_ended` gives `hilbench console` its long duration; `start` attaches the session to
the built simulation and serves the page; `finish` ends the session when the run has
ended, writes the recorded case and, after a moment for the page to show the end, stops
the server. The item is then judged and reported like any other.
"""

from __future__ import annotations

import contextlib
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from hilbench.live.recording import write_recorded_case
from hilbench.live.server import LiveServer
from hilbench.live.session import LiveOptions, LiveSession
from hilbench.runner import interrupt

__all__ = ["LiveError", "LiveOptions", "LiveRun", "open_ended", "options_of", "start"]
from hilbench.scenario import TestCase
from hilbench.scenario.bounds import DAY, MAX_LOG_ROWS, MAX_STEPS, effective_timing
from hilbench.sim.loop import Simulation


class LiveError(Exception):
    """The live console could not be served (the port taken, the address not this host's)."""


def open_ended(case: TestCase) -> TestCase:
    """The case of a `hilbench console` session: it lasts until End (a day at most, and no
    more steps or log rows than an item may have). A recorded session keeps this duration,
    with the End as an `end:` event, so its replay steps exactly as the session did."""
    step, _, log_period = effective_timing(case)
    duration = min(DAY, MAX_STEPS * step, MAX_LOG_ROWS * log_period)
    return case.model_copy(update={"duration": float(int(duration))})


@dataclass
class LiveRun:
    session: LiveSession
    server: LiveServer
    seed: int

    def finish(self, ended_by: str) -> Path | None:
        """End the session (the run has ended): criteria, the recorded case, the server."""
        session = self.session
        with contextlib.suppress(Exception):
            session.evaluate()
        session.finish(ended_by)
        written = None
        try:
            if session.options.record_case:
                out = Path(session.options.record_case)
                written = write_recorded_case(session.case, session.used, out, self.seed)
        finally:
            self.server.stop(session.options.linger)
        return written


def start(
    case: TestCase, sim: Simulation, options: LiveOptions, seed: int, run_dir: Path | None = None
) -> LiveRun:
    session = LiveSession(case, sim, options)
    try:
        server = LiveServer(session)
    except OSError as exc:
        where = f"{options.host}:{options.port}"
        raise LiveError(f"live console: cannot serve on {where}: {exc.strerror or exc}") from None
    sim.observer = session
    if run_dir is not None:
        watch = threading.Thread(target=_end_on_ctrl_c, args=(session, run_dir), daemon=True)
        watch.start()
    return LiveRun(session, server.start(), seed)


def _end_on_ctrl_c(session: LiveSession, run_dir: Path) -> None:
    """The first Ctrl-C of a run (its stop file, hilbench.runner.interrupt) is End: the
    session ends at the next control period, and is judged, reported and recorded."""
    while not session.ended:
        if interrupt.stop_requested(run_dir):
            with contextlib.suppress(Exception):
                session.control("end")
            return
        time.sleep(0.5)


def options_of(text: str | None) -> LiveOptions | None:
    return None if not text else LiveOptions.from_json(text)
