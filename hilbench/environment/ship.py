"""The surface ship that carries the HiPAP transducer and the GPS antenna (thesis 4.5.2).

Stationary (DP on its own position), or following a slow path of waypoints at a constant
speed over ground, then holding the last waypoint. Its heading is fixed, or the course of
the leg it is on. The umbilical's surface end and the HiPAP's reference are this ship.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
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


class ShipModel:
    """Ship state as a function of simulated time (pure: no internal state to step)."""

    def __init__(self, config: ShipConfig) -> None:
        self.config = config
        points = [(config.north, config.east)]
        if config.path is not None:
            points += list(config.path.waypoints)
        self._points = np.array(points, dtype=float)
        legs = np.diff(self._points, axis=0)
        self._leg_length = np.hypot(legs[:, 0], legs[:, 1])
        self._leg_start = np.concatenate([[0.0], np.cumsum(self._leg_length)])  # m along path
        self._speed = config.path.speed if config.path is not None else 0.0
        self._heading = math.radians(config.heading) % (2.0 * math.pi)

    def state(self, t: float) -> ShipState:
        """Position, heading and NED velocity at time t (s, from the start of the run)."""
        s = self._speed * max(t, 0.0)  # distance travelled if the path were endless
        moving_legs = np.flatnonzero(self._leg_length > 0.0)
        if moving_legs.size == 0 or s >= self._leg_start[-1]:
            north, east = self._points[-1]
            course = self._course(moving_legs[-1]) if moving_legs.size else self._heading
            return self._state(north, east, course, 0.0)
        # side="right" skips zero-length legs (repeated waypoints): they share the next start
        leg = int(np.searchsorted(self._leg_start, s, side="right") - 1)
        fraction = (s - self._leg_start[leg]) / self._leg_length[leg]
        north, east = self._points[leg] + fraction * (self._points[leg + 1] - self._points[leg])
        return self._state(north, east, self._course(leg), self._speed)

    def _course(self, leg: int) -> float:
        dn, de = self._points[leg + 1] - self._points[leg]
        return math.atan2(de, dn) % (2.0 * math.pi)

    def _state(self, north: float, east: float, course: float, speed: float) -> ShipState:
        heading = course if self.config.heading_mode == "along_path" else self._heading
        return ShipState(
            north=float(north),
            east=float(east),
            heading=heading,
            u=speed * math.cos(course),
            v=speed * math.sin(course),
        )
