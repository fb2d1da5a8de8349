"""The sensor pack as the sim loop sees it: sample truth, deliver messages, inject faults, log.

    suite = SensorSuite(load_sensor_suite("minerva"), rng)
    each plant step:   suite.sample(truth)          # sensors due at truth.t measure
    each control call: msgs = suite.deliver(t)      # t_arrival <= t, in arrival order
    each log row:      row = suite.log_row()        # fixed keys, see docs/sensors.md

Each sensor draws from its own child of the generator, so injecting a fault on one sensor
never changes another sensor's noise: same seed, same stream, sensor by sensor.
"""

from __future__ import annotations

import heapq
import math
from datetime import datetime

import numpy as np

from hilbench.control.contract import SensorMounting
from hilbench.sensors.base import EPS_T, Queued, Sensor
from hilbench.sensors.config import SensorSuiteConfig
from hilbench.sensors.dvl import Dvl, DvlConfig
from hilbench.sensors.faults import FAULT_BITS, FaultEvent, SensorFaultSpec
from hilbench.sensors.gps import Gps, GpsConfig
from hilbench.sensors.hipap import Hipap, HipapConfig
from hilbench.sensors.imu import Imu, ImuConfig
from hilbench.sensors.messages import AnyMeasurement
from hilbench.sensors.pressure import PressureConfig, PressureGauge
from hilbench.sensors.truth import VehicleTruth

_STATUS_KEYS = ("valid", "fault", "fault_code", "wild")


def _make_sensor(config: object, rng: np.random.Generator, suite: SensorSuiteConfig) -> Sensor:  # type: ignore[type-arg]
    if isinstance(config, HipapConfig):
        return Hipap(config, rng)
    if isinstance(config, GpsConfig):
        return Gps(config, rng, suite.origin)
    if isinstance(config, PressureConfig):
        return PressureGauge(config, rng)
    if isinstance(config, ImuConfig):
        return Imu(config, rng)
    if isinstance(config, DvlConfig):
        return Dvl(config, rng)
    raise TypeError(f"no sensor model for {type(config).__name__}")


def _log_value(x: object) -> float:
    return float(x) if isinstance(x, bool | int | float) else math.nan


class SensorSuite:
    """All sensors of one run, their message queue, their faults and their log columns."""

    def __init__(self, config: SensorSuiteConfig, rng: np.random.Generator) -> None:
        self.config = config
        children = rng.spawn(len(config.sensors))
        self._sensors = [
            _make_sensor(c, g, config) for c, g in zip(config.sensors, children, strict=True)
        ]
        self._by_name = {s.name: s for s in self._sensors}
        for s in self._sensors:
            if isinstance(s, Hipap) and s.config.reference is not None:
                gps = self._by_name[s.config.reference]
                assert isinstance(gps, Gps)  # SensorSuiteConfig checked it
                s.reference = gps
        self._queue: list[tuple[float, int, Queued]] = []
        self._seq = 0
        self._handles = 0
        self._events: list[FaultEvent] = []
        self._next_expiry = math.inf
        self._row: dict[str, float] = {}
        self._columns: dict[str, tuple[tuple[tuple[str, str], ...], tuple[str, ...], str, str]] = {}
        for s in self._sensors:
            for key in (*s.LOG_VALUES, *(f"{k}_true" for k in s.LOG_TRUE), *_STATUS_KEYS):
                self._row[f"sensor.{s.name}.{key}"] = math.nan
            self._row[f"sensor.{s.name}.fault"] = 0.0
            self._row[f"sensor.{s.name}.fault_code"] = 0.0

    # --- identity ----------------------------------------------------------------------
    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self._by_name)

    def kind_of(self, name: str) -> str:
        return self._sensor(name).kind

    def fields_of(self, name: str) -> tuple[str, ...]:
        """The measured quantities a fault's `field` may name on this sensor."""
        return self._sensor(name).field_names()

    @property
    def utc_epoch(self) -> datetime:
        return self.config.utc_epoch

    def mountings(self) -> tuple[SensorMounting, ...]:
        return tuple(
            SensorMounting(
                name=s.name,
                kind=s.kind,
                position=np.asarray(s.config.position, dtype=float),
                orientation=np.asarray(s.config.orientation, dtype=float),
                rate=s.config.rate,
            )
            for s in self._sensors
        )

    def _sensor(self, name: str) -> Sensor:  # type: ignore[type-arg]
        try:
            return self._by_name[name]
        except KeyError:
            known = ", ".join(self._by_name)
            raise ValueError(f"unknown sensor '{name}'; known sensors are {known}") from None

    # --- the loop ----------------------------------------------------------------------
    def sample(self, truth: VehicleTruth) -> None:
        """Let every sensor whose next sample time has come measure truth (at truth.t)."""
        t = truth.t
        if t + EPS_T >= self._next_expiry:
            self._expire(t)
        for s in self._sensors:
            if t + EPS_T >= s.next_t:
                for q in s.sample(truth):
                    heapq.heappush(self._queue, (q.t_arrival, self._seq, q))
                    self._seq += 1

    def deliver(self, t: float) -> list[AnyMeasurement]:
        """Messages with t_arrival <= t, in arrival order, removed from the queue."""
        out: list[AnyMeasurement] = []
        queue = self._queue
        while queue and queue[0][0] <= t + EPS_T:
            q = heapq.heappop(queue)[2]
            out.append(q.message)  # type: ignore[arg-type]
            self._log_delivered(q)
        return out

    def _log_delivered(self, q: Queued) -> None:
        values, truths, valid, wild = self._columns_of(q.message.sensor)
        row = self._row
        message = q.message
        for key, column in values:
            row[column] = _log_value(getattr(message, key))
        for column, value in zip(truths, q.true, strict=True):
            row[column] = value
        row[valid] = 1.0 if message.valid else 0.0
        row[wild] = 1.0 if q.wild else 0.0

    def _columns_of(
        self, name: str
    ) -> tuple[tuple[tuple[str, str], ...], tuple[str, ...], str, str]:
        """A sensor's log columns: (field, column) per logged value, the truth columns, and
        the valid and wild columns; built once per sensor."""
        columns = self._columns.get(name)
        if columns is None:
            s = self._by_name[name]
            prefix = f"sensor.{s.name}."
            columns = (
                tuple((key, prefix + key) for key in s.LOG_VALUES),
                tuple(f"{prefix}{key}_true" for key in s.LOG_TRUE),
                prefix + "valid",
                prefix + "wild",
            )
            self._columns[name] = columns
        return columns

    def log_row(self) -> dict[str, float]:
        """Last delivered value, its truth, validity and faults per sensor (fixed key set)."""
        return dict(self._row)

    # --- faults ------------------------------------------------------------------------
    def check_fault(self, sensor: str, fault: SensorFaultSpec) -> None:
        """Raise ValueError naming the problem if `fault` cannot act on `sensor`."""
        self._sensor(sensor).check(fault)

    def inject(self, sensor: str, fault: SensorFaultSpec, t: float) -> str:
        """Switch a fault on at t; returns its handle, e.g. 'hipap.freeze.3'."""
        s = self._sensor(sensor)
        self._handles += 1
        handle = f"{sensor}.{fault.kind}.{self._handles}"
        active = s.activate(handle, fault, t)
        s.faults.append(active)
        self._next_expiry = min(self._next_expiry, active.t_end)
        self._events.append(FaultEvent(t, sensor, handle, fault.kind, "start"))
        self._update_fault_columns(s)
        return handle

    def clear(self, sensor: str, handle_or_kind: str | None, t: float) -> None:
        """Clear one fault (handle), all of a kind, or all injected faults (None) of a sensor.

        Idempotent: clearing a kind with none active, or a fault that already ended (its
        duration ran out), does nothing. A string that is neither a kind nor a handle this
        suite issued for the sensor is a ValueError.
        """
        s = self._sensor(sensor)
        injected = [f for f in s.faults if not f.background]
        if handle_or_kind is None:
            gone = injected
        else:
            gone = [f for f in injected if handle_or_kind in (f.handle, f.kind)]
            issued = {e.handle for e in self._events if e.sensor == sensor}
            if not gone and handle_or_kind not in FAULT_BITS and handle_or_kind not in issued:
                active = ", ".join(f.handle for f in injected) or "none"
                raise ValueError(
                    f"no fault '{handle_or_kind}' on sensor '{sensor}' (neither a fault kind "
                    f"nor a handle); active: {active}"
                )
        self._remove(s, gone, t)

    def _remove(self, s: Sensor, gone: list, t: float) -> None:  # type: ignore[type-arg]
        for f in gone:
            s.faults.remove(f)
            self._events.append(FaultEvent(t, s.name, f.handle, f.kind, "end"))
        self._update_fault_columns(s)

    def _expire(self, t: float) -> None:
        """Clear the faults whose duration has run out (at their exact end time)."""
        for s in self._sensors:
            for f in [f for f in s.faults if f.t_end <= t + EPS_T]:
                self._remove(s, [f], f.t_end)
        self._next_expiry = min(
            (f.t_end for s in self._sensors for f in s.faults), default=math.inf
        )

    def _update_fault_columns(self, s: Sensor) -> None:  # type: ignore[type-arg]
        injected = [f for f in s.faults if not f.background]
        code = 0
        for f in injected:
            code |= FAULT_BITS[f.kind]
        self._row[f"sensor.{s.name}.fault"] = float(len(injected))
        self._row[f"sensor.{s.name}.fault_code"] = float(code)

    def active_faults(self) -> dict[str, list[str]]:
        """Handles of the injected faults now active, per sensor (every sensor listed)."""
        return {s.name: [f.handle for f in s.faults if not f.background] for s in self._sensors}

    @property
    def fault_events(self) -> tuple[FaultEvent, ...]:
        """Start and end of every injected fault so far, in order."""
        return tuple(self._events)
