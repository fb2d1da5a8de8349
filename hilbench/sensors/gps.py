"""Ship GPS and gyro (thesis 4.5.2): the antenna position as latitude/longitude, and heading.

The GPS is far less noisy than the HiPAP and updates once a second (figures 4.7-4.9). Its
error is a first-order Gauss-Markov process per axis (hilbench.sensors.noise), discretised
exactly so its statistics do not depend on the sample interval dt:

    x_k+1 = a x_k + sqrt(1 - a^2) sigma w_k,   a = exp(-dt / T)     (T = 0: white noise)

Latitude/longitude follow from the measured NED position by the flat-earth mapping about
the scenario's geodetic origin (hilbench.sensors.geodesy). `position` is the antenna in the
ship frame (x forward, y starboard, z down), not on the ROV.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field, NonNegativeFloat, PositiveFloat

from hilbench.frames import wrap_2pi
from hilbench.sensors.base import Degrees, FieldSpec, Reading, Sensor, SensorConfigBase
from hilbench.sensors.geodesy import GeodeticOrigin, ned_to_geodetic
from hilbench.sensors.messages import GpsFix
from hilbench.sensors.noise import GaussMarkov
from hilbench.sensors.truth import VehicleTruth


class GpsConfig(SensorConfigBase):
    """Ship GPS; `position` is the antenna in the ship frame."""

    kind: Literal["gps"] = "gps"
    noise: NonNegativeFloat = Field(0.3, description="m, std of the north and east errors")
    correlation_time: NonNegativeFloat = Field(
        0.0, description="s, Gauss-Markov time constant T of the error (0: white)"
    )
    heading_noise: Degrees = Field(0.05, ge=0, description="deg, ship gyro std")
    fix_quality: int = Field(2, ge=0, le=8, description="GGA quality: 1 GPS, 2 DGPS, 4 RTK")
    satellites: int = Field(9, ge=0, le=99)
    hdop: PositiveFloat = Field(0.9)


@dataclass(frozen=True)
class _Origin:
    lat0: float
    lon0: float
    h0: float


class Gps(Sensor[GpsConfig]):
    kind = "gps"
    FIELDS = (FieldSpec("north", "m"), FieldSpec("east", "m"), FieldSpec("heading", "deg"))
    MAIN = ("north", "east")
    LOG_VALUES = ("north", "east", "heading", "latitude", "longitude", "fix_quality")
    LOG_TRUE = ("north", "east", "heading")

    def __init__(self, config: GpsConfig, rng: np.random.Generator, origin: GeodeticOrigin) -> None:
        super().__init__(config, rng)
        self._origin = _Origin(origin.latitude, origin.longitude, origin.height)
        self._error_n = GaussMarkov(config.noise, config.correlation_time)
        self._error_e = GaussMarkov(config.noise, config.correlation_time)

    def measure(self, truth: VehicleTruth) -> Reading:
        c = self.config
        ship = truth.ship
        cs, ss = math.cos(ship.heading), math.sin(ship.heading)
        ax, ay, _ = c.position
        north = ship.north + cs * ax - ss * ay
        east = ship.east + ss * ax + cs * ay
        w = self.rng.standard_normal(2)
        error_n = self._error_n.step(truth.t, float(w[0]))
        error_e = self._error_e.step(truth.t, float(w[1]))
        heading_error = c.heading_noise * float(self.rng.standard_normal())
        heading = wrap_2pi(ship.heading)
        return Reading(
            ideal=[north, east, heading],
            noise=[error_n, error_e, heading_error],
            true=(north, east, heading),
        )

    def build(
        self, t: float, t_arrival: float, valid: bool, values: list[float], reading: Reading
    ) -> GpsFix:
        north, east, heading = values
        o = self._origin
        lat, lon, _ = ned_to_geodetic(north, east, self.config.position[2], o.lat0, o.lon0, o.h0)
        return GpsFix(
            sensor=self.name,
            t=t,
            t_arrival=t_arrival,
            valid=valid,
            latitude=lat,
            longitude=lon,
            north=north,
            east=east,
            heading=wrap_2pi(heading),
            fix_quality=self.config.fix_quality if valid else 0,
            satellites=self.config.satellites,
            hdop=self.config.hdop,
            utc_seconds=t,
        )
