"""The surface ship that carries the HiPAP transducer and the GPS antenna (thesis 4.5.2).

Stationary (DP on its own position), or following a slow path of waypoints at a constant
speed over ground, then holding the last waypoint. Its heading is fixed, or the course of
the leg it is on. The umbilical's surface end and the HiPAP's reference are this ship.
"""

from __future__ import annotations

import bisect
import itertools
import math
from dataclasses import dataclass
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, model_validator

from hilbench.sensors.truth import ShipState


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ShipPath(_Strict):
    waypoints: list[tuple[float, float]] = Field(
        min_length=1, max_length=10_000, description="m, [north, east] after the start"
    )
    speed: PositiveFloat = Field(le=10.0, description="m/s over ground along the path")


class ShipConfig(_Strict):
    """YAML: metres and degrees."""

    north: float = Field(0.0, description="m, start of the ship's reference point, NED")
    east: float = 0.0
    heading: float = Field(0.0, description="deg, used when heading_mode is 'fixed'")
    heading_mode: Literal["fixed", "along_path"] = "fixed"
    path: ShipPath | None = None

    @model_validator(mode="after")
    def _path_for_along(self) -> ShipConfig:
        if self.heading_mode == "along_path" and self.path is None:
            raise ValueError("heading_mode 'along_path' needs a path")
        return self


@dataclass(frozen=True)
class _Leg:
    s0: float  # m along the path where the leg starts
    length: float  # m
    course: float  # rad, from north, clockwise
    north0: float  # m, start point
    east0: float


class ShipModel:
    """Ship state as a function of simulated time (pure: no internal state to step).

    Called every plant step, so it works on plain floats (no small numpy arrays).
    """

    def __init__(self, config: ShipConfig) -> None:
        self.config = config
        points = [(config.north, config.east)]
        if config.path is not None:
            points += [(float(n), float(e)) for n, e in config.path.waypoints]
        self._legs: list[_Leg] = []
        s = 0.0
        for (n0, e0), (n1, e1) in itertools.pairwise(points):
            length = math.hypot(n1 - n0, e1 - e0)
            if length > 0.0:  # a repeated waypoint makes no leg
                course = math.atan2(e1 - e0, n1 - n0) % (2.0 * math.pi)
                self._legs.append(_Leg(s, length, course, n0, e0))
                s += length
        self._leg_starts = [leg.s0 for leg in self._legs]
        self._length = s
        self._speed = config.path.speed if config.path is not None else 0.0
        self._heading = math.radians(config.heading) % (2.0 * math.pi)
        final_course = self._legs[-1].course if self._legs else self._heading
        self._at_end = self._state(points[-1][0], points[-1][1], final_course, 0.0)

    def state(self, t: float) -> ShipState:
        """Position, heading and NED velocity at time t (s, from the start of the run)."""
        s = self._speed * max(t, 0.0)  # distance along the path
        if s >= self._length:
            return self._at_end  # holding the last waypoint (ShipState is immutable)
        leg = self._legs[bisect.bisect_right(self._leg_starts, s) - 1]
        along = s - leg.s0
        north = leg.north0 + along * math.cos(leg.course)
        east = leg.east0 + along * math.sin(leg.course)
        return self._state(north, east, leg.course, self._speed)

    def _state(self, north: float, east: float, course: float, speed: float) -> ShipState:
        heading = course if self.config.heading_mode == "along_path" else self._heading
        return ShipState(
            north=float(north),
            east=float(east),
            heading=heading,
            u=speed * math.cos(course),
            v=speed * math.sin(course),
        )
