"""What every sensor shares: its schedule, its configuration, and the fault pipeline.

A sensor model (hipap.py, gps.py, ...) only says what it measures: `measure(truth)` gives
the noise-free values of its fault fields, one noise draw per field (already scaled by the
sensor's own standard deviations), the true values it logs and a model-specific context;
`build(...)` turns the final values into a typed message. Everything else happens here, in
this order, for every sample:

    schedule      next_t += 1 / rate (exact on average, no drift), or the model's longer
                  sample_period(); reduced_rate stretches it
    dropout       no message
    noise         value = ideal + gain * noise   (gain: product of noise_scale/high_variance)
    wild_points   an outlier of `magnitude` in a random direction over the selected fields
    bias, drift   + value, + rate (t - t_start)
    stuck, random the value replaced
    freeze        the selected fields (or the whole message) repeat the last output
    resolution    rounded to the sensor's resolution
    invalid_flag  valid flag cleared, data still flowing
    delay         t_arrival = t + latency + travel time + extra latency, FIFO per sensor
"""

from __future__ import annotations

import dataclasses
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Annotated, Any, ClassVar, Generic, TypeVar

import numpy as np
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    NonNegativeFloat,
    PlainSerializer,
    PositiveFloat,
    field_validator,
)

from hilbench.sensors.faults import ActiveFault, SensorFaultSpec
from hilbench.sensors.messages import Measurement
from hilbench.sensors.truth import VehicleTruth

EPS_T = 1e-9  # s, tolerance on sample and arrival times (loop times are sums of floats)

Degrees = Annotated[
    float,
    AfterValidator(math.radians),
    PlainSerializer(math.degrees, return_type=float),
]
"""An angle written in degrees in YAML, held in radians (and dumped back in degrees)."""


class SensorConfigBase(BaseModel):
    """Parameters every sensor has (fixture `fixtures/sensors/<suite>.yaml`, one list entry)."""

    # validate_default: defaults written in degrees are converted like YAML values
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)

    name: str = Field(pattern=r"^[a-z][a-z0-9_]*$", description="instance name in logs/faults")
    rate: PositiveFloat = Field(description="Hz, nominal sample rate")
    latency: NonNegativeFloat = Field(0.0, description="s, measurement to arrival (processing)")
    phase: NonNegativeFloat = Field(0.0, description="s, time of the first sample")
    resolution: NonNegativeFloat = Field(
        0.0, description="output quantum of the main quantity, in its unit (0: none)"
    )
    position: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0), description="m, [x, y, z] mounting point in BODY"
    )
    orientation: tuple[Degrees, Degrees, Degrees] = Field(
        (0.0, 0.0, 0.0),
        description="deg, [roll, pitch, yaw] of the sensor frame relative to BODY",
    )
    behaviour: list[SensorFaultSpec] = Field(
        default_factory=list,
        description="always-on imperfections (e.g. the HiPAP's wild points), same kinds as faults",
    )
    source: str = Field("", description="where the numbers come from; 'assumed: why' if guessed")

    @field_validator("behaviour")
    @classmethod
    def _always_on(cls, behaviour: list[SensorFaultSpec]) -> list[SensorFaultSpec]:
        for spec in behaviour:
            if spec.duration is not None:
                raise ValueError("behaviour is always on: use episode, not duration")
        return behaviour


@dataclass(frozen=True)
class FieldSpec:
    """A measured quantity a fault can act on."""

    name: str
    unit: str  # as written in YAML: "m", "m/s", "deg", "deg/s", ...

    @property
    def scale(self) -> float:
        """Factor from the YAML unit to SI."""
        return math.pi / 180.0 if self.unit.startswith("deg") else 1.0


@dataclass
class Reading:
    """What a model measured at one sample, before the fault pipeline."""

    ideal: list[float]  # noise-free values of the fault fields
    noise: list[float]  # one noise draw per fault field, at the sensor's own std
    true: tuple[float, ...]  # the true values logged beside the measurement
    context: Any = None  # model-specific data build() needs (geometry, beam ranges)
    travel_time: float = 0.0  # s, added to the latency (acoustic travel)
    available: bool = True  # False: the sensor produces no message this time (out of range)


@dataclass(frozen=True)
class Queued:
    """A message on its way to the control system."""

    t_arrival: float
    message: Measurement
    true: tuple[float, ...]
    wild: bool


C = TypeVar("C", bound=SensorConfigBase)


class Sensor(ABC, Generic[C]):
    """One sensor instance: schedule + model + fault pipeline (see the module docstring)."""

    kind: ClassVar[str]
    FIELDS: ClassVar[tuple[FieldSpec, ...]]  # fault fields, in the order of Reading.ideal
    MAIN: ClassVar[tuple[str, ...]]  # fields a fault without `field` acts on
    LOG_VALUES: ClassVar[tuple[str, ...]]  # message attributes logged as sensor.<name>.<attr>
    LOG_TRUE: ClassVar[tuple[str, ...]]  # names of Reading.true, logged as <name>_true

    def __init__(self, config: C, rng: np.random.Generator) -> None:
        self.config = config
        self.name = config.name
        self.rng, self.fault_rng = rng.spawn(2)
        self.period = 1.0 / config.rate
        self.next_t = config.phase
        self.faults: list[ActiveFault] = []
        self._field_index = {f.name: i for i, f in enumerate(self.FIELDS)}
        self._main = tuple(self._field_index[n] for n in self.MAIN)
        unit = self.FIELDS[self._main[0]].unit
        self._quantised = tuple(i for i, f in enumerate(self.FIELDS) if f.unit == unit)
        self.resolution = config.resolution * self.FIELDS[self._main[0]].scale
        self._last_values: list[float] | None = None
        self._last_message: Measurement | None = None
        self._last_arrival = -math.inf
        for i, spec in enumerate(config.behaviour):
            self.faults.append(self.activate(f"{self.name}.behaviour.{i}", spec, 0.0, True))

    # --- what a model provides -------------------------------------------------------
    @abstractmethod
    def measure(self, truth: VehicleTruth) -> Reading: ...

    @abstractmethod
    def build(
        self, t: float, t_arrival: float, valid: bool, values: list[float], reading: Reading
    ) -> Measurement: ...

    @property
    def last_output(self) -> Measurement | None:
        """The last message this sensor produced (delivered or still on its way)."""
        return self._last_message

    def sample_period(self) -> float:
        """s until the next sample; a model may lengthen it (the HiPAP's ping round trip)."""
        return self.period

    # --- faults ------------------------------------------------------------------------
    def field_names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.FIELDS)

    def check(self, spec: SensorFaultSpec) -> None:
        """Raise ValueError if the spec cannot act on this sensor."""
        if spec.field is not None and spec.field not in self._field_index:
            known = ", ".join(self.field_names())
            raise ValueError(
                f"sensor '{self.name}' ({self.kind}) has no field '{spec.field}'; "
                f"known fields are {known}"
            )

    def activate(
        self, handle: str, spec: SensorFaultSpec, t: float, background: bool = False
    ) -> ActiveFault:
        self.check(spec)
        if spec.field is None:
            every = spec.kind == "freeze"
            fields = tuple(range(len(self.FIELDS))) if every else self._main
            scale = self.FIELDS[self._main[0]].scale
        else:
            fields = (self._field_index[spec.field],)
            scale = self.FIELDS[fields[0]].scale
        t_end = math.inf if spec.duration is None else t + spec.duration
        return ActiveFault(
            handle=handle,
            spec=spec,
            fields=fields,
            scale=scale,
            t_start=t,
            t_end=t_end,
            rng=self.fault_rng.spawn(1)[0],
            background=background,
        )

    # --- one sample --------------------------------------------------------------------
    def sample(self, truth: VehicleTruth) -> list[Queued]:
        """Every message due at truth.t (usually none or one)."""
        out: list[Queued] = []
        t = truth.t
        while t + EPS_T >= self.next_t:
            q = self._one(truth)
            if q is not None:
                out.append(q)
            period = self.sample_period()  # after measuring: it may depend on this sample
            for f in self.faults:
                if f.spec.kind == "reduced_rate":
                    period *= f.spec.factor or 1.0
            self.next_t += period
        return out

    def _one(self, truth: VehicleTruth) -> Queued | None:
        t = truth.t
        faults = sorted((f for f in self.faults if f.engage(t)), key=_apply_order)
        if any(f.kind == "dropout" for f in faults):
            return None
        reading = self.measure(truth)
        if not reading.available:
            return None
        values = self._noisy(reading, faults)
        wild = False
        whole_freeze: ActiveFault | None = None
        for f in faults:
            if f.kind == "wild_points":
                self._wild_point(f, values)
                wild = True
            elif f.kind == "freeze" and f.spec.field is None:
                whole_freeze = f
            elif f.kind == "freeze":
                self._freeze_fields(f, values)
            else:
                _offset_or_replace(f, values, t)
        for f in self.faults:
            if f.kind == "freeze" and not f.engaged:
                f.held, f.held_message = None, None
        self._quantise(values)
        valid = not any(f.kind == "invalid_flag" for f in faults)
        extra = sum(f.spec.extra or 0.0 for f in faults if f.kind == "latency")
        t_arrival = max(  # per sensor FIFO: a serial line does not reorder
            t + self.config.latency + reading.travel_time + extra, self._last_arrival
        )
        self._last_arrival = t_arrival
        message = self.build(t, t_arrival, valid, values, reading)
        if whole_freeze is not None:
            message = self._freeze_message(whole_freeze, message, t, t_arrival, valid)
            wild = False  # the repeated message, not this sample's outlier, is delivered
        self._last_values = values
        self._last_message = message
        return Queued(t_arrival, message, reading.true, wild)

    def _noisy(self, reading: Reading, faults: list[ActiveFault]) -> list[float]:
        """ideal + gain * noise, gain the product of the engaged noise factors per field."""
        gain = [1.0] * len(self.FIELDS)
        for f in faults:
            if f.kind in ("noise_scale", "high_variance"):
                for i in f.fields:
                    gain[i] *= f.spec.factor or 1.0
        return [x + g * n for x, g, n in zip(reading.ideal, gain, reading.noise, strict=True)]

    def _quantise(self, values: list[float]) -> None:
        q = self.resolution
        if q > 0.0:
            for i in self._quantised:
                if math.isfinite(values[i]):  # NaN marks "no value" (DVL without bottom lock)
                    values[i] = round(values[i] / q) * q

    def _wild_point(self, f: ActiveFault, values: list[float]) -> None:
        """Add an outlier of length `magnitude` in a uniformly random direction."""
        direction = [float(f.rng.standard_normal()) for _ in f.fields]
        norm = math.sqrt(sum(d * d for d in direction)) or 1.0
        size = f.si(f.spec.magnitude)
        for i, d in zip(f.fields, direction, strict=True):
            values[i] += size * d / norm

    def _freeze_fields(self, f: ActiveFault, values: list[float]) -> None:
        if f.held is None:
            last = self._last_values if self._last_values is not None else values
            f.held = [last[i] for i in f.fields]
        for i, v in zip(f.fields, f.held, strict=True):
            values[i] = v

    def _freeze_message(
        self, f: ActiveFault, message: Measurement, t: float, t_arrival: float, valid: bool
    ) -> Measurement:
        """The last message again, with the new times; the valid flag stays as it was."""
        if f.held_message is None:
            f.held_message = self._last_message if self._last_message is not None else message
        held = f.held_message
        assert isinstance(held, Measurement)
        return dataclasses.replace(held, t=t, t_arrival=t_arrival, valid=held.valid and valid)


_ORDER = {"wild_points": 0, "bias": 1, "drift": 2, "stuck": 3, "random": 4, "freeze": 5}


def _apply_order(f: ActiveFault) -> int:
    """Faults act in the documented order whatever the order they were injected in."""
    return _ORDER.get(f.kind, -1)


def _offset_or_replace(f: ActiveFault, values: list[float], t: float) -> None:
    """bias, drift, stuck and random on the fault's fields (other kinds do not touch values)."""
    kind = f.kind
    for i in f.fields:
        if kind == "bias":
            values[i] += f.si(f.spec.value)
        elif kind == "drift":
            values[i] += f.si(f.spec.rate) * (t - f.t_start)
        elif kind == "stuck":
            values[i] = f.si(f.spec.value)
        elif kind == "random":
            values[i] = f.rng.uniform(f.si(f.spec.low), f.si(f.spec.high))
