"""Valeport miniIPS pressure gauge (thesis 4.5.3): depth of the sensor from hydrostatic pressure.

    p = p_atm + rho g z          z = (p - p_atm) / (rho g)

z is the depth of the mounting point, z = (eta_1 + R(Theta) r)_down. The gauge's accuracy is
0.01 % of the reading and the noise stays under 10 cm (figure 4.11), so the depth error std is

    sigma_z = sqrt(noise^2 + (accuracy z)^2)

Faults act on the depth; the pressure in the message is the one that depth corresponds to, so
the two always agree as they do in a real gauge's output.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field, NonNegativeFloat, PositiveFloat

from hilbench.frames import P_ATM, RHO_SEAWATER, G, Rzyx
from hilbench.sensors.base import FieldSpec, Reading, Sensor, SensorConfigBase
from hilbench.sensors.messages import DepthReading
from hilbench.sensors.truth import VehicleTruth


class PressureConfig(SensorConfigBase):
    kind: Literal["pressure"] = "pressure"
    noise: NonNegativeFloat = Field(0.03, description="m, depth noise std (thesis: < 10 cm)")
    accuracy: NonNegativeFloat = Field(1e-4, description="fraction of the reading (0.01 %)")
    rho: PositiveFloat = Field(RHO_SEAWATER, description="kg/m^3, water density")
    g: PositiveFloat = Field(G, description="m/s^2")
    p_atm: PositiveFloat = Field(P_ATM, description="Pa, atmospheric pressure at the surface")


def pressure_from_depth(z: float, rho: float, g: float, p_atm: float) -> float:
    """Absolute hydrostatic pressure at depth z (Pa)."""
    return p_atm + rho * g * z


def depth_from_pressure(p: float, rho: float, g: float, p_atm: float) -> float:
    """Depth (m, positive down) from absolute pressure: the gauge's conversion."""
    return (p - p_atm) / (rho * g)


class PressureGauge(Sensor[PressureConfig]):
    kind = "pressure"
    FIELDS = (FieldSpec("depth", "m"),)
    MAIN = ("depth",)
    LOG_VALUES = ("depth", "pressure")
    LOG_TRUE = ("depth",)

    def __init__(self, config: PressureConfig, rng: np.random.Generator) -> None:
        super().__init__(config, rng)
        self._r = np.asarray(config.position, dtype=float)
        self._at_origin = not self._r.any()

    def measure(self, truth: VehicleTruth) -> Reading:
        c = self.config
        eta = truth.eta
        z = float(eta[2])
        if not self._at_origin:
            z += float(Rzyx(float(eta[3]), float(eta[4]), float(eta[5]))[2] @ self._r)
        sigma = math.hypot(c.noise, c.accuracy * z)
        return Reading(ideal=[z], noise=[sigma * float(self.rng.standard_normal())], true=(z,))

    def build(
        self, t: float, t_arrival: float, valid: bool, values: list[float], reading: Reading
    ) -> DepthReading:
        c = self.config
        p = pressure_from_depth(values[0], c.rho, c.g, c.p_atm)
        return DepthReading(
            sensor=self.name,
            t=t,
            t_arrival=t_arrival,
            valid=valid,
            pressure=p,
            depth=depth_from_pressure(p, c.rho, c.g, c.p_atm),
        )
