"""Sensor health: timeout (nothing valid within its time) and freeze (repeated values).

A real sensor's noise never repeats its output to the last bit, so a run of identical valid
messages is a frozen sensor keeping its valid flag (docs/sensors.md, fault `freeze`). The
number of repeats per kind is set so that the chance of honest repeats at the fixtures'
resolution is negligible (e.g. pressure: 1 mm steps on 3 cm noise repeat with p ~ 0.01, eight
in a row ~ 1e-16).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hilbench.control.contract import SensorMounting
from hilbench.sensors.messages import (
    AnyMeasurement,
    DepthReading,
    DvlReading,
    GpsFix,
    HipapFix,
    ImuReading,
)


def signature(m: AnyMeasurement) -> tuple[float, ...]:
    """The values a freeze repeats: the sensor's main quantities."""
    if isinstance(m, HipapFix):
        return (m.north, m.east, m.depth)
    if isinstance(m, GpsFix):
        return (m.north, m.east)
    if isinstance(m, DepthReading):
        return (m.depth,)
    if isinstance(m, ImuReading):
        return (m.heading, m.roll, m.pitch, m.r)
    if isinstance(m, DvlReading):
        return (m.u_w, m.v_w, m.w_w, m.u_b, m.v_b, m.w_b)
    return ()


@dataclass
class SensorHealth:
    """Timeout and freeze bookkeeping of one sensor."""

    name: str
    timeout: float
    repeats_for_freeze: int
    last_valid: float = -math.inf  # s, arrival time of the last valid message
    last_signature: tuple[float, ...] = ()
    repeats: int = 0
    started: float = 0.0

    def observe(self, m: AnyMeasurement) -> bool:
        """Book one message; True when it is usable (valid and not frozen)."""
        if not m.valid:
            return False
        self.last_valid = m.t_arrival
        sig = signature(m)
        same = sig == self.last_signature and all(not math.isnan(v) for v in sig[:1])
        self.repeats = self.repeats + 1 if same else 0
        self.last_signature = sig
        return not self.frozen

    @property
    def frozen(self) -> bool:
        return self.repeats >= self.repeats_for_freeze

    def lost(self, t: float) -> bool:
        reference = self.last_valid if self.last_valid > -math.inf else self.started
        return t - reference > self.timeout


def make_health(
    mounting: SensorMounting, periods: float, minimum: float, repeats: dict[str, int]
) -> SensorHealth:
    rate = mounting.rate if mounting.rate > 0 else 1.0
    return SensorHealth(
        name=mounting.name,
        timeout=max(periods / rate, minimum),
        repeats_for_freeze=repeats.get(mounting.kind, 5),
    )
