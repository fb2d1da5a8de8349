"""The live session: the simulation's observer (Simulation.observer) and the operator's hand.

Two threads meet here. The simulation thread calls `row` for every logged row (the plotted
columns are copied out: a few dozen floats, microseconds) and `control_period` at every
control period (the operator's requests, already checked, become events fired now; a pause
or a slower pace waits here). The server thread calls `submit` and `control` with what the
page asked (checked against the case's `manual:` actions before anything is queued) and
`update` for what to send; it never touches the simulation's state.

Nothing here draws a random number or changes a part of the simulation except through the
events it returns, which are the scripted events a replay fires at the same step: the log
is the same with and without the live view, and the session replays bit for bit.
"""

from __future__ import annotations

import json
import math
import queue
import threading
import time
from array import array
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from pydantic import ValidationError

from hilbench.scenario import TestCase, parse_expression
from hilbench.scenario.events import Event
from hilbench.scenario.manual import ManualAction
from hilbench.sim.events import ScheduledEvent
from hilbench.sim.loop import Simulation
from hilbench.sim.scheduled import check_events, scheduled_event
from hilbench.yamlload import InputError

END_EVENT = "operator_end"
RATES = (0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, math.inf)  # faster/slower steps
MAX_PENDING = 32  # requests queued for the next control period
MAX_SENT_ROWS = 2000  # rows in one update; a longer backlog is thinned to this
MAX_STORED_ROWS = 100_000  # rows kept for the page (2.8 h at 10 Hz); beyond, every other
# one is dropped and half as many kept from then on: a day's session stays a few tens of MB
# the columns the page plots, besides each thruster's, each sensor's validity and the alarms
PLOTTED = (
    "truth.north",
    "truth.east",
    "truth.down",
    "truth.heading",
    "cmd.setpoint.north",
    "cmd.setpoint.east",
    "cmd.setpoint.depth",
    "cmd.setpoint.heading",
    "cs.estimate.north",
    "cs.estimate.east",
    "power.total",
    "power.limit",
    "power.tripped",
    "sim.lateness_ms",
)


class RequestError(ValueError):
    """What the page asked cannot be done; the message says why (shown on the page)."""


@dataclass
class LiveOptions:
    """How `hilbench run --live` / `hilbench console` serve the session."""

    host: str = "127.0.0.1"
    port: int = 0  # 0: any free port
    token: str = ""  # "": none needed (loopback)
    rate: float = 1.0  # simulated s per wall s of a lockstep run; inf: as fast as it goes
    paused: bool = False  # start paused (a lockstep run waits for Resume)
    record_case: str | None = None  # write the session as a scripted case here
    open_ended: bool = False  # hilbench console: the run lasts until End
    linger: float = 1.0  # s the page is still served after the end (to show it)

    def to_json(self) -> str:
        data = asdict(self)
        data["rate"] = None if math.isinf(self.rate) else self.rate
        return json.dumps(data)

    @classmethod
    def from_json(cls, text: str) -> LiveOptions:
        data = json.loads(text)
        data["rate"] = math.inf if data.get("rate") is None else float(data["rate"])
        return cls(**data)


class LiveSession:
    def __init__(self, case: TestCase, sim: Simulation, options: LiveOptions) -> None:
        self.case, self.sim, self.options = case, sim, options
        self.actions: dict[str, ManualAction] = {m.name: m for m in case.manual}
        self.used: list[Event] = []  # the operator's actions as fired, in order
        self.realtime = sim.pacer is not None
        self.rate = options.rate
        self.paused = options.paused and not self.realtime
        self.ended = False
        self.ended_by = ""
        self._inbox: queue.Queue[tuple[str, dict[str, Any]]] = queue.Queue(MAX_PENDING)
        self._wake = threading.Event()
        self._tick = threading.Event()  # set as each row is logged (see `after_tick`)
        self._anchor: tuple[float, float] | None = None  # (sim t, wall time) pacing starts at
        self._lock = threading.Lock()
        self._columns: list[str] = []
        self._series: dict[str, array[float]] = {}
        self._modes: list[tuple[int, str]] = []  # (row, mode) where the mode changed
        self._rows = 0  # rows seen
        self._stored = 0  # rows kept: every `_every`-th one seen
        self._every = 1
        self._generation = 0  # counts the thinnings (a page then starts again from row 0)
        self._width = -1
        self._last: Mapping[str, float] = {}
        self.criteria: list[dict[str, Any]] = []
        ids = list(sim.parts.thrusters.ids)
        self._wanted = [
            *PLOTTED,
            *(f"cmd.thruster.{i}" for i in ids),
            *(f"thruster.{i}.thrust" for i in ids),
            *(f"thruster.{i}.failed" for i in ids),
        ]
        signals: set[str] = set()
        for c in case.criteria:
            signals |= parse_expression(c.expect).signals()
        self._wanted += sorted(signals - set(self._wanted) - {"cs.mode"})
        self._judged = {"t", *signals}  # the columns the criteria read (as the judged log)

    # -- checks ---------------------------------------------------------------------------
    def _checked_event(self, name: str, values: dict[str, Any]) -> Event:
        action = self.actions.get(name)
        if action is None:
            raise RequestError("not a manual action of this test case")
        try:
            event = action.event_at(0.0, name, values)
        except ValidationError as exc:
            raise RequestError(_short(_first_error(exc))) from None
        except ValueError as exc:
            raise RequestError(_short(str(exc))) from None
        try:
            self._check([event])
        except InputError as exc:
            raise RequestError(_short("; ".join(p.message for p in exc.problems))) from None
        return event

    def _check(self, events: list[Event]) -> None:
        """check_events (unknown thrusters, sensors, parameters) on these events (the
        declared values were checked as the simulation was built: check_manual)."""
        parts: Any = self.sim.parts  # the bench's own ThrusterBank and SensorSuite
        check_events(self.case, parts.thrusters, parts.sensors, events, key="manual")

    # -- from the page (server thread) ------------------------------------------------------
    def submit(self, name: str, values: dict[str, Any]) -> str:
        """Queue a declared manual action for the next control period."""
        if self.ended:
            raise RequestError("the session has ended")
        self._checked_event(name, values)
        try:
            self._inbox.put_nowait((name, values))
        except queue.Full:
            raise RequestError("too many actions waiting; try again in a moment") from None
        self._wake.set()
        return f"{name}: applied at the next control period"

    def control(self, op: str) -> str:
        """pause | resume | faster | slower | end."""
        if op == "end":
            if not self.ended:
                try:
                    self._inbox.put_nowait((END_EVENT, {}))
                except queue.Full:
                    raise RequestError("too many actions waiting; try again") from None
                self._wake.set()
            return "ending at the next control period"
        if op in ("pause", "resume", "faster", "slower") and self.realtime:
            raise RequestError("a real-time run follows the wall clock: it cannot be paced")
        if op == "pause":
            self.paused = True
        elif op == "resume":
            self.paused = False
            self._wake.set()
        elif op in ("faster", "slower"):
            i = min(range(len(RATES)), key=lambda j: abs(_log(RATES[j]) - _log(self.rate)))
            i = min(len(RATES) - 1, i + 1) if op == "faster" else max(0, i - 1)
            self.rate = RATES[i]
            self._anchor = None
            self._wake.set()
        else:
            raise RequestError("unknown control")
        return self.status()["pace"]

    # -- from the simulation (its thread) ------------------------------------------------------
    def control_period(self, sim: Simulation) -> list[ScheduledEvent]:
        """The operator's actions to fire now, after waiting out a pause or the pace."""
        if not self.realtime:
            self._hold(sim.t)
        fired: list[ScheduledEvent] = []
        while True:
            try:
                name, values = self._inbox.get_nowait()
            except queue.Empty:
                return fired
            fired.append(self._scheduled(sim, name, values))

    def _hold(self, t: float) -> None:
        while self.paused and not self._ending():
            self._anchor = None
            self._wake.wait(0.2)
            self._wake.clear()
        if math.isinf(self.rate):
            return
        now = time.monotonic()
        if self._anchor is None:
            self._anchor = (t, now)
        t0, wall0 = self._anchor
        ahead = wall0 + (t - t0) / self.rate - now
        if ahead < -0.5:  # the system is slower than the pace: no burst to catch up
            self._anchor = (t, now)
        while ahead > 0 and not self._wake.wait(min(ahead, 0.5)):  # a request, a new pace,
            ahead = wall0 + (t - t0) / self.rate - time.monotonic()  # a pause: go on now
        self._wake.clear()

    def _ending(self) -> bool:
        return any(name == END_EVENT for name, _ in list(self._inbox.queue))

    def _scheduled(self, sim: Simulation, name: str, values: dict[str, Any]) -> ScheduledEvent:
        """The request as the event a replay fires: at this control period's time, at the
        next place in the case's events (an environment change's generator is seeded by that
        place, hilbench.sim.scheduled)."""
        t = sim.t
        if name == END_EVENT:
            event = Event.model_validate({"name": END_EVENT, "at": t, "end": True})
        else:
            event = self.actions[name].event_at(t, self._event_name(name), values)
        self.used.append(event)
        extended = self.case.model_copy(update={"events": [*self.case.events, *self.used]})
        return scheduled_event(extended, len(extended.events) - 1, sim)

    def _event_name(self, name: str) -> str:
        taken = {ev.name for ev in self.case.events} | {ev.name for ev in self.used}
        if name not in taken:
            return name
        n = 2
        while f"{name}_{n}" in taken:
            n += 1
        return f"{name}_{n}"

    def row(self, row: Mapping[str, float], text: Mapping[str, str]) -> None:
        """Copy the plotted columns of a logged row (the row itself is left as it is)."""
        with self._lock:
            self._rows += 1
            self._last = row
            if (self._rows - 1) % self._every == 0:
                if len(row) != self._width:
                    self._choose(row)
                for name in self._columns:
                    self._series[name].append(row.get(name, math.nan))
                mode = text.get("cs.mode", "")
                if not self._modes or self._modes[-1][1] != mode:
                    self._modes.append((self._stored, mode))
                self._stored += 1
                if self._stored >= MAX_STORED_ROWS:
                    self._thin()
        self._tick.set()

    def _thin(self) -> None:
        for name, values in self._series.items():
            self._series[name] = values[::2]
        modes: list[tuple[int, str]] = []
        for i, mode in self._modes:
            if not modes or modes[-1][1] != mode:
                modes.append(((i + 1) // 2, mode))
        self._modes = modes
        self._stored = len(self._series["t"])
        self._every *= 2
        self._generation += 1

    def _choose(self, row: Mapping[str, float]) -> None:
        self._width = len(row)
        for name in self._wanted:
            if name in row and name not in self._series:
                self._series[name] = array("d", [math.nan]) * self._stored
                self._columns.append(name)
        if "t" not in self._series:
            self._series["t"] = array("d", [math.nan]) * self._stored
            self._columns.insert(0, "t")

    @property
    def rows(self) -> int:
        """Rows seen so far."""
        return self._rows

    def finish(self, ended_by: str) -> None:
        self.ended, self.ended_by = True, ended_by
        self._wake.set()

    # -- for the page (server thread) -----------------------------------------------------
    def after_tick(self, timeout: float) -> None:
        """In a real-time run, wait until a row has just been logged: the loop then sleeps
        to its next deadline, and the server's work (an update, the criteria preview) takes
        the interpreter while the loop does not need it (one Python thread runs at a time:
        work started just before a deadline would make that period start late)."""
        if self.realtime and not self.ended:
            self._tick.clear()
            self._tick.wait(timeout)

    def info(self) -> dict[str, Any]:
        """What does not change during the session: the case, its parts, its buttons."""
        parts: Any = self.sim.parts
        return {
            "id": self.case.id,
            "title": self.case.title,
            "duration": None if self.options.open_ended else self.sim.timing.duration,
            "control_period": self.sim.timing.control_period,
            "thrusters": list(parts.thrusters.ids),
            "sensors": list(parts.sensors.names),
            "realtime": self.realtime,
            "manual": [
                {
                    "name": m.name,
                    "label": m.label or m.name.replace("_", " "),
                    "action": m.action,
                    "spec": m.spec(),
                    "editable": m.defaults(),
                }
                for m in self.case.manual
            ],
            "criteria": [{"name": c.name, "expect": c.expect} for c in self.case.criteria],
        }

    def status(self) -> dict[str, Any]:
        pace = "real time" if self.realtime else "paused" if self.paused else _pace(self.rate)
        return {
            "t": self.sim.t,
            "rows": self._rows,
            "paused": self.paused,
            "pace": pace,
            "ended": self.ended,
            "ended_by": self.ended_by,
            "used": len(self.used),
        }

    def update(
        self, cursor: int, events_sent: int, generation: int
    ) -> tuple[dict[str, Any], int, int, int]:
        """What the page has not seen: kept rows from `cursor` (all again after a thinning;
        at most MAX_SENT_ROWS of them), new events, the latest alarms, mode and sensor
        validity, the criteria so far; and the cursors for the next update."""
        with self._lock:
            reset = generation != self._generation
            cursor = 0 if reset else cursor
            generation = self._generation
            rows = self._stored
            stride = max(1, math.ceil((rows - cursor) / MAX_SENT_ROWS))
            series = {
                name: [_json_float(v) for v in values[cursor:rows:stride]]
                for name, values in self._series.items()
            }
            last = self._last
            mode = self._modes[-1][1] if self._modes else ""
        events = self.sim.event_log[events_sent:]
        alarms = {k[9:]: v == 1.0 for k, v in last.items() if k.startswith("cs.alarm.")}
        names: tuple[str, ...] = getattr(self.sim.parts.sensors, "names", ())
        valid = {s: last.get(f"sensor.{s}.valid", math.nan) == 1.0 for s in names}
        points = self.sim.path.points
        payload = {
            "reset": reset,
            "series": series,
            "events": [e.model_dump() for e in events],
            "alarms": alarms,
            "mode": mode,
            "valid": valid,
            "path": None if points is None else points.tolist(),
            "criteria": self.criteria,
            "status": self.status(),
        }
        return payload, rows, events_sent + len(events), generation

    def evaluate(self) -> None:
        """The criteria on the rows so far (a preview: the verdict is the judged log's)."""
        if not self.case.criteria:
            return
        import pandas as pd

        from hilbench.scenario import evaluate_criteria

        with self._lock:  # a copy of each column the criteria read (a memcpy each)
            data: dict[str, Any] = {
                n: np.frombuffer(v, dtype=float).copy()
                for n, v in self._series.items()
                if n in self._judged
            }
            rows = self._stored
            modes = list(self._modes)
        if rows == 0:
            return
        mode_col = [""] * rows
        for i, (start, mode) in enumerate(modes):
            stop = modes[i + 1][0] if i + 1 < len(modes) else rows
            mode_col[start:stop] = [mode] * (stop - start)
        data["cs.mode"] = mode_col
        log = pd.DataFrame(data)
        try:
            results = evaluate_criteria(self.case, log, list(self.sim.event_log))
        except Exception as exc:  # a criterion not judgeable yet (its event has not come)
            self.criteria = [
                {"name": c.name, "verdict": "pending", "detail": _short(str(exc))}
                for c in self.case.criteria
            ]
            return
        self.criteria = [
            {
                "name": r.name,
                "verdict": r.verdict,
                "measured": _json_float(r.measured if r.measured is not None else math.nan),
                "sense": r.sense,
                "limit": _json_float(r.limit if r.limit is not None else math.nan),
                "unit": r.unit,
                "detail": _short(r.detail),
            }
            for r in results
        ]


def _first_error(exc: ValidationError) -> str:
    """pydantic's first error as one line: `command.setpoint.north: Input should be ...`."""
    error = exc.errors()[0]
    where = ".".join(str(p) for p in error["loc"])
    return f"{where}: {error['msg']}" if where else str(error["msg"])


def _short(text: str, most: int = 300) -> str:
    return text if len(text) <= most else text[: most - 3] + "..."


def _json_float(v: float) -> float | None:
    return None if math.isnan(v) or math.isinf(v) else v


def _log(rate: float) -> float:
    return math.log(rate) if math.isfinite(rate) else 1e9


def _pace(rate: float) -> str:
    return "as fast as it goes" if math.isinf(rate) else f"{rate:g}x real time"
