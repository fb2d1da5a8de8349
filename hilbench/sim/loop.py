"""The closed loop: plant, environment, thrusters, sensors and the control system under test.

Multi-rate: the plant, current, thrusters and sensors advance every step h; the control
system is called every control period with the measurements that arrived since its last
call (its commands are held in between); a row is logged every log period. Everything is
simulated time: the same parts and seed give the same log, bit for bit.
"""

from __future__ import annotations

import contextlib
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlSystem,
    ControlSystemError,
    OperatorCommand,
    checked_output,
    checked_status,
    passes_through,
    raised_text,
)
from hilbench.frames import Rzyx, wrap_2pi
from hilbench.runner.record import AlarmRecord, EventRecord
from hilbench.sensors.truth import VehicleTruth
from hilbench.sim.events import ScheduledEvent
from hilbench.sim.parts import (
    CurrentPart,
    PlantPart,
    SeabedPart,
    SensorsPart,
    ShipPart,
    SupplyPart,
    ThrustersPart,
)
from hilbench.sim.path import PathMonitor
from hilbench.sim.recorder import Recorder

ETA_NAMES = ("north", "east", "down", "roll", "pitch", "yaw")
NU_NAMES = ("u", "v", "w", "p", "q", "r")
DOF_NAMES = ("x", "y", "z", "k", "m", "n")
SETPOINT_KEYS = ("north", "east", "depth", "heading")
# log column names, built once: a row has a few hundred and is logged ten times a second
TRUTH_COLUMNS = tuple(f"truth.{name}" for name in (*ETA_NAMES, *NU_NAMES))
SETPOINT_COLUMNS = {key: f"cmd.setpoint.{key}" for key in SETPOINT_KEYS}
ESTIMATE_COLUMNS = tuple(f"cs.estimate.{name}" for name in (*ETA_NAMES, *NU_NAMES))


class SimulationError(Exception):
    """The run could not go on: the test item is an ERROR (not a FAIL).

    kind: "control" (the system under test crashed, hung or broke the contract),
    "diverged" (the plant left physical bounds), "link" (the wire link failed).
    """

    def __init__(self, kind: str, message: str, t: float) -> None:
        self.kind = kind
        self.t = t
        super().__init__(f"{kind} error at t={t:.3f} s: {message}")


def _cause(exc: BaseException) -> BaseException | None:
    """What an item's traceback shows: the system's own exception; for a ControlSystemError,
    what it carries (a remote system's traceback), not the bench's frames that found it."""
    return exc.__cause__ if isinstance(exc, ControlSystemError) else exc


class _BenchBugError(Exception):
    """The bench's own code failed while a control system stepped (Link.step's meanwhile):
    a bench bug, passed on as the exception it is, never blamed on the system under test."""

    def __init__(self, error: Exception) -> None:
        super().__init__(str(error))
        self.error = error


@dataclass
class Parts:
    plant: PlantPart
    thrusters: ThrustersPart
    supply: SupplyPart
    current: CurrentPart
    ship: ShipPart
    seabed: SeabedPart
    sensors: SensorsPart
    control: ControlSystem
    control_config: ControlConfig
    waves: Any = None  # hilbench.environment.waves.WaveComponents or None
    link: Any = None  # an object with log_row() -> dict, when the control system is remote


@dataclass
class Timing:
    step: float  # s, plant step h
    control_period: float  # s
    log_period: float  # s
    duration: float  # s

    def __post_init__(self) -> None:
        for name in ("control_period", "log_period"):
            ratio = getattr(self, name) / self.step
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise ValueError(f"{name} must be a whole multiple of the step {self.step} s")


@dataclass
class SimResult:
    log: pd.DataFrame
    events: list[EventRecord]
    alarms: list[AlarmRecord]
    end_time: float
    ended_by: str  # "duration" | "event:<name>"
    wall_time: float
    error: SimulationError | None = None


@dataclass
class _AlarmTrack:
    raised: float | None = None  # first raise
    cleared: float | None = None  # last clear
    active: bool = False
    episodes: int = 0


@dataclass
class Simulation:
    parts: Parts
    timing: Timing
    x0: np.ndarray
    events: list[ScheduledEvent] = field(default_factory=list)
    log_forces: bool = True
    path: PathMonitor = field(default_factory=PathMonitor)
    pacer: Any = None  # hilbench.protocol.pacing.RealTimePacer for `pacing: realtime`
    # hilbench.live.session.LiveSession: sees each logged row (`row`) and, at each control
    # period, returns the operator's actions as events to fire now (`control_period`); it
    # may hold the loop there (pause, slower pacing) but changes nothing else
    observer: Any = None

    def __post_init__(self) -> None:
        self.x = np.array(self.x0, dtype=float)
        self.t = 0.0
        self.commands = np.zeros(len(self.parts.thrusters.ids))
        self.output: ControlOutput | None = None
        self.pending_commands: list[OperatorCommand] = []
        self.setpoint: dict[str, float] = dict.fromkeys(SETPOINT_KEYS, math.nan)
        self.recorder = Recorder()
        self.event_log: list[EventRecord] = []
        self.alarm_tracks: dict[str, _AlarmTrack] = {}
        self.end_requested: str | None = None
        self._thruster_index = {tid: i for i, tid in enumerate(self.parts.thrusters.ids)}
        self._thruster_columns = [
            (tid, f"cmd.thruster.{tid}", f"thruster.{tid}.speed", f"thruster.{tid}.thrust",
             f"thruster.{tid}.failed")
            for tid in self.parts.thrusters.ids
        ]  # fmt: skip
        self._force_columns: dict[str, tuple[str, ...]] = {}
        self._alarm_columns: dict[str, str] = {}  # alarm name -> "cs.alarm.<name>"
        self._signal_columns: dict[str, str] = {}  # signal name -> "cs.signal.<name>"

    # -- actions the events call ----------------------------------------------------------
    def send_command(self, command: OperatorCommand) -> None:
        if command.kind == "setpoint":
            for key in SETPOINT_KEYS:
                if key in command.payload:
                    self.setpoint[key] = float(command.payload[key])
        self.pending_commands.append(command)

    def request_end(self, reason: str) -> None:
        self.end_requested = reason

    def note(self, name: str, kind: str, detail: str) -> None:
        self.event_log.append(EventRecord(name=name, kind=kind, t=self.t, detail=detail))

    # -- the loop -------------------------------------------------------------------------
    def run(self) -> SimResult:
        parts, timing = self.parts, self.timing
        h = timing.step
        steps_per_control = round(timing.control_period / h)
        steps_per_log = round(timing.log_period / h)
        n_steps = round(timing.duration / h)
        eps = 1e-9 * max(1.0, timing.duration)
        wall0 = time.perf_counter()
        error: SimulationError | None = None
        ended_by = "duration"
        self.lateness = math.nan
        scheduling = contextlib.ExitStack()
        self._overlap = bool(getattr(parts.control, "overlaps", False))
        # the status may follow the telegram unless a `when:` trigger reads each row at once
        self._status_later = self._overlap and all(ev.trigger.when is None for ev in self.events)
        self._unsettled: tuple[float, dict[str, float] | None] | None = None
        try:
            self._reset_control()
            if self.pacer is not None:
                self._note_scheduler(scheduling.enter_context(self.pacer.scheduling()))
                self.pacer.start()
            for k in range(n_steps + 1):
                self.t = k * h
                if self.pacer is not None and k > 0 and k % steps_per_control == 0:
                    self.lateness = float(self.pacer.wait())  # real time: wait for the clock
                self._fire_time_events(eps)
                if self.observer is not None and k % steps_per_control == 0:
                    for ev in self.observer.control_period(self):
                        self._fire(ev)  # after the scripted ones: a replay's order
                truth = self._truth()
                parts.sensors.sample(truth)
                log_now = k % steps_per_log == 0
                if k % steps_per_control == 0:
                    self._control_tick(truth, log_now)
                elif log_now:
                    self._settle()
                    self._log_row(truth)
                if log_now:
                    self._fire_condition_events(eps)
                if self.end_requested is not None:
                    ended_by = f"event:{self.end_requested}"
                    break
                if k == n_steps:
                    break
                self._plant_step(h)
            self._settle()
        except SimulationError as exc:
            error = exc
            self._settle(after_error=True)  # the last row is logged, as without the overlap
        finally:
            scheduling.close()
            close = getattr(parts.control, "close", None)
            if callable(close):
                close()
        log = self.recorder.frame()
        return SimResult(
            log=log,
            events=self._with_sensor_fault_events(),
            alarms=self._alarm_records(),
            end_time=self.t,
            ended_by=ended_by,
            wall_time=time.perf_counter() - wall0,
            error=error,
        )

    def _note_scheduler(self, realtime: bool) -> None:
        if getattr(self.pacer, "priority", None) is None:
            return
        if realtime:
            self.note("scheduler", "pacing", f"SCHED_FIFO priority {self.pacer.priority}")
        else:
            self.note("scheduler", "pacing", "ordinary scheduler: SCHED_FIFO not permitted")

    def _with_sensor_fault_events(self) -> list[EventRecord]:
        """The event log plus what the parts did by themselves: a sensor fault with a
        `duration` ending, a supply tripping on overload. In time order."""
        extra = [
            EventRecord(
                name=f"{f.sensor}.{f.kind}.end",
                kind="sensor_fault_end",
                t=f.t,
                detail=f"{f.kind} on {f.sensor} ({f.handle}) ended",
            )
            for f in getattr(self.parts.sensors, "fault_events", [])
            if f.action == "end"
        ]
        extra += [
            EventRecord(name="power.trip", kind="power", t=t, detail=what)
            for t, what in getattr(self.parts.supply, "events", [])
            if "injected" not in what and what != "restored"
        ]
        return sorted(self.event_log + extra, key=lambda e: e.t)

    def _reset_control(self) -> None:
        try:
            self.parts.control.reset(self.parts.control_config)
        except SimulationError:
            raise
        except BaseException as exc:  # SystemExit too: the system's ERROR, not the run's end
            if passes_through(exc):
                raise
            raise self._control_error(exc, 0.0, "reset()") from _cause(exc)

    def _fire_time_events(self, eps: float) -> None:
        for ev in self.events:
            if ev.trigger.at is not None and ev.due({}, self.t, eps):
                self._fire(ev)

    def _fire_condition_events(self, eps: float) -> None:
        if not any(ev.trigger.when is not None for ev in self.events):
            return  # no `when:` trigger: the latest row need not be read back
        values = self.recorder.last()
        for ev in self.events:
            if ev.trigger.when is not None and ev.due(values, self.t, eps):
                self._fire(ev)

    def _fire(self, ev: ScheduledEvent) -> None:
        detail = ev.fire(self, self.t)
        self.event_log.append(EventRecord(name=ev.name, kind=ev.kind, t=self.t, detail=detail))

    def _truth(self) -> VehicleTruth:
        eta, nu = self.x[:6], self.x[6:]
        ship = self.parts.ship.state(self.t)
        seabed = self.parts.seabed
        return VehicleTruth(
            t=self.t,
            eta=eta.copy(),
            nu=nu.copy(),
            nu_dot=np.array(self.parts.plant.nu_dot, dtype=float),
            current_ned=self.parts.current.velocity_ned(float(eta[2])),
            ship=ship,
            seabed_depth=seabed.depth_at(float(eta[0]), float(eta[1])),
            seabed_slope=seabed.slope,
        )

    def _control_tick(self, truth: VehicleTruth, log_now: bool) -> None:
        """One control period: the measurements that arrived go to the control system, its
        commands to the thrusters, and (log_now) the row is logged.

        A control system in its own process (lockstep) works in parallel with the bench:
        the row's own columns are built while it steps, and its status, sent after its
        telegram, is taken (`_settle`) while it steps the next period. The log is the same."""
        measurements = tuple(self.parts.sensors.deliver(self.t))
        inp = ControlInput(
            t=self.t, measurements=measurements, commands=tuple(self.pending_commands)
        )
        self.pending_commands = []
        built: dict[str, float] = {}

        def meanwhile() -> None:
            try:
                self._settle()
                if log_now:
                    built.update(self._state_columns(truth))
            except SimulationError:
                raise
            except Exception as exc:  # the bench's own, not the control system's
                raise _BenchBugError(exc) from exc

        try:
            if self._overlap:
                out = self.parts.control.step(inp, meanwhile, self._status_later)  # type: ignore[call-arg]
            else:
                out = self.parts.control.step(inp)
            # inside the try: a broken output is the system's ERROR at this step, and the
            # log up to the last step is kept
            out = checked_output(out, self._thruster_index)
        except SimulationError:
            raise
        except _BenchBugError as bug:
            raise bug.error from None
        except BaseException as exc:  # the system under test failed: ERROR, not a bench crash
            if passes_through(exc):
                raise
            raise self._control_error(exc, self.t) from _cause(exc)
        self.commands = self._command_array(out)
        self.output = out
        row = None
        if log_now:
            row = built or self._state_columns(truth)  # not built meanwhile: now
            row.update(self._command_columns())
            row.update(self._link_columns())  # the link as this period left it
        if self._status_later:
            self._unsettled = (self.t, row)
            return
        self._track_alarms(out, self.t)
        if row is not None:
            self._record_row(row, out)

    def _settle(self, after_error: bool = False) -> None:
        """The status of the last control period, when it comes after its telegram: its
        alarms are tracked and its row (built at its time) logged, at its time. After an
        error the row is logged all the same, with the last status if this one is lost."""
        if self._unsettled is None:
            return
        t, row = self._unsettled
        assert self.output is not None
        try:
            status = checked_status(self.parts.control.settle())  # type: ignore[attr-defined]
        except BaseException as exc:
            if passes_through(exc):
                raise
            if not after_error:  # kept: the run's end logs it
                if isinstance(exc, ControlSystemError):
                    self._unsettled = None  # its status is broken: the row goes, as in-process
                raise self._control_error(exc, t) from _cause(exc)
            status = self.output.status
        self._unsettled = None
        self.output = ControlOutput(self.output.thruster_commands, status)
        self._track_alarms(self.output, t)
        if row is not None:
            self._record_row(row, self.output)

    @staticmethod
    def _control_error(exc: BaseException, t: float, during: str = "") -> SimulationError:
        """The item's ERROR for what the control system (or its link) did, worded the same
        on every link: a broken contract or a failed process says so itself."""
        if type(exc).__name__ == "LinkError":
            return SimulationError("link", str(exc), t)
        if isinstance(exc, ControlSystemError):
            return SimulationError("control", str(exc), t)
        return SimulationError("control", raised_text(exc, during), t)

    def _command_array(self, out: ControlOutput) -> np.ndarray:
        """The checked commands in thruster order, saturated to [-1, 1]; a thruster without
        a command gets 0."""
        commands = np.zeros(len(self._thruster_index))
        index = self._thruster_index
        for tid, value in out.thruster_commands.items():
            commands[index[tid]] = min(1.0, max(-1.0, value))
        return commands

    def _track_alarms(self, out: ControlOutput, t: float) -> None:
        tracks = self.alarm_tracks
        for name, active in out.status.alarms.items():
            track = tracks.get(name)
            if track is None:
                track = tracks[name] = _AlarmTrack()
            if active and not track.active:
                track.episodes += 1
                if track.raised is None:
                    track.raised = t
            if not active and track.active:
                track.cleared = t
            track.active = bool(active)

    def _alarm_records(self) -> list[AlarmRecord]:
        return [
            AlarmRecord(name=name, raised=tr.raised, cleared=tr.cleared, episodes=tr.episodes)
            for name, tr in sorted(self.alarm_tracks.items())
        ]

    def _plant_step(self, h: float) -> None:
        parts = self.parts
        eta, nu = self.x[:6], self.x[6:]
        current_ned = parts.current.velocity_ned(float(eta[2]))
        R = Rzyx(float(eta[3]), float(eta[4]), float(eta[5]))
        nu_r = nu.copy()
        nu_r[:3] -= R.T @ current_ned
        thrust = parts.thrusters.step(h, self.commands, nu_r, not parts.supply.tripped)
        parts.supply.step(h, float(np.sum(parts.thrusters.electrical_power)))
        tau = parts.thrusters.T @ thrust
        ship = parts.ship.state(self.t)
        try:
            profile_ned = getattr(parts.current, "profile_ned", None)
            self.x = parts.plant.step(
                self.x,
                self.t,
                h,
                tau,
                current_ned,
                parts.waves,
                (ship.north, ship.east),
                current_profile=profile_ned() if profile_ned else None,
            )
        except Exception as exc:
            if type(exc).__name__ == "PlantDiverged" or isinstance(exc, FloatingPointError):
                raise SimulationError("diverged", str(exc), self.t) from exc
            raise
        parts.current.step(h)

    def _log_row(self, truth: VehicleTruth) -> None:
        row = self._state_columns(truth)
        row.update(self._command_columns())
        row.update(self._link_columns())
        self._record_row(row, self.output)

    def _state_columns(self, truth: VehicleTruth) -> dict[str, float]:
        """The row's columns the control system's answer does not change: truth, the
        environment, thrusters, power, setpoints, path, forces and sensors."""
        parts = self.parts
        row: dict[str, float] = {"t": self.t}
        if self.pacer is not None:
            row["sim.lateness_ms"] = self.lateness * 1000.0
        row.update(zip(TRUTH_COLUMNS, truth.eta.tolist() + truth.nu.tolist(), strict=True))
        row["truth.heading"] = wrap_2pi(float(truth.eta[5]))
        c = truth.current_ned
        row["env.current.north"], row["env.current.east"] = float(c[0]), float(c[1])
        row["env.current.speed"] = math.hypot(float(c[0]), float(c[1]))
        row["ship.north"], row["ship.east"] = truth.ship.north, truth.ship.east
        row["ship.heading"] = truth.ship.heading
        thrusters = parts.thrusters
        failures = thrusters.active_failures()
        speed, thrust = thrusters.speed.tolist(), thrusters.thrust.tolist()
        for i, (tid, _, n, f, failed) in enumerate(self._thruster_columns):
            row[n], row[f] = speed[i], thrust[i]
            row[failed] = 1.0 if tid in failures else 0.0
        row["power.total"] = float(parts.supply.total_power)
        row["power.tripped"] = 1.0 if parts.supply.tripped else 0.0
        for part in (parts.thrusters, parts.supply):
            extra = getattr(part, "log_row", None)
            if extra is not None:
                row.update(extra())
        for key, value in self.setpoint.items():
            row[SETPOINT_COLUMNS[key]] = value
        row.update(self.path.log_row(float(truth.eta[0]), float(truth.eta[1])))
        if self.log_forces:
            self._log_forces(row)
        row.update(parts.sensors.log_row())
        return row

    def _command_columns(self) -> dict[str, float]:
        commands = self.commands.tolist()
        return {cmd: commands[i] for i, (_, cmd, *_) in enumerate(self._thruster_columns)}

    def _link_columns(self) -> dict[str, float]:
        link = self.parts.link
        return link.log_row() if link is not None else {}  # type: ignore[no-any-return]

    def _record_row(self, row: dict[str, float], output: ControlOutput | None) -> None:
        """Add the control system's status to the row and record it."""
        text: dict[str, str] = {}
        if output is not None:
            self._log_status(output, row, text)
        self.recorder.record(row, text)
        if self.observer is not None:
            self.observer.row(row, text)

    def _log_forces(self, row: dict[str, float]) -> None:
        breakdown = self.parts.plant.breakdown
        columns = self._force_columns
        for term, values in breakdown.items():
            names = columns.get(term)
            if names is None:
                names = columns[term] = tuple(f"force.{term}.{dof}" for dof in DOF_NAMES)
            row.update(zip(names, np.asarray(values, dtype=float).tolist(), strict=True))

    def _log_status(self, out: ControlOutput, row: dict[str, float], text: dict[str, str]) -> None:
        status = out.status
        text["cs.mode"] = status.mode
        estimate = status.eta_hat.tolist() + status.nu_hat.tolist()  # checked: six floats each
        row.update(zip(ESTIMATE_COLUMNS, estimate, strict=True))
        alarm_columns, signal_columns = self._alarm_columns, self._signal_columns
        for name, active in status.alarms.items():
            column = alarm_columns.get(name)
            if column is None:
                column = alarm_columns[name] = f"cs.alarm.{name}"
            row[column] = 1.0 if active else 0.0
        for name, value in status.signals.items():  # checked: floats, NaN if not available
            column = signal_columns.get(name)
            if column is None:
                column = signal_columns[name] = f"cs.signal.{name}"
            row[column] = value
