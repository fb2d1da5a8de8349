"""Xsens MTi-100 IMU / compass (thesis 4.5.4): attitude, heading and angular rates.

The IMU measures the attitude of its own frame s, mounted with a (small) misalignment
R_bs = R(orientation) relative to BODY, and the angular rate in that frame:

    R_ns = R_nb(Theta) R_bs          omega_s = R_bs^T omega_b,  omega_b = [p, q, r]

Heading, pitch and roll are the zyx Euler angles of R_ns. The noise is white, low in
amplitude and high in frequency, strongest in the yaw rate (figure 4.12); heading accuracy
about 0.4 deg [33]. An optional slowly wandering heading error (magnetic disturbance, bias
instability) is a Gauss-Markov process of std `heading_bias` and time constant `bias_time`.
The ROV string carries the heading as complete turns plus an angle,
psi_cont = 2 pi n_turns + phi_C with phi_C in [0, 2 pi), where psi_cont is the measured
heading unwrapped from its first sample (so n_turns starts at 0 and may go negative).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field, NonNegativeFloat

from hilbench.frames import Rzyx, wrap_2pi, wrap_pi
from hilbench.sensors.base import Degrees, FieldSpec, Reading, Sensor, SensorConfigBase
from hilbench.sensors.messages import ImuReading
from hilbench.sensors.noise import GaussMarkov
from hilbench.sensors.truth import VehicleTruth

TWO_PI = 2.0 * math.pi


class ImuConfig(SensorConfigBase):
    kind: Literal["imu"] = "imu"
    noise: Degrees = Field(0.4, ge=0, description="deg, heading std (MTi-100: 0.4 deg [33])")
    tilt_noise: Degrees = Field(0.2, ge=0, description="deg, roll and pitch std")
    rate_noise: Degrees = Field(0.3, ge=0, description="deg/s, yaw-rate r std")
    tilt_rate_noise: Degrees = Field(0.1, ge=0, description="deg/s, p and q std")
    heading_bias: Degrees = Field(
        0.0, ge=0, description="deg, std of a slowly wandering heading error (0: none)"
    )
    bias_time: NonNegativeFloat = Field(
        300.0, description="s, Gauss-Markov time constant of the heading error"
    )


def euler_zyx(R: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of a rotation matrix R = Rzyx(roll, pitch, yaw)."""
    pitch = -math.asin(max(-1.0, min(1.0, float(R[2, 0]))))
    roll = math.atan2(float(R[2, 1]), float(R[2, 2]))
    yaw = math.atan2(float(R[1, 0]), float(R[0, 0]))
    return roll, pitch, yaw


def split_turns(psi_cont: float) -> tuple[int, float]:
    """Continuous heading -> (n_turns, phi_C) with psi_cont = 2 pi n_turns + phi_C."""
    n = math.floor(psi_cont / TWO_PI)
    phi = psi_cont - n * TWO_PI
    if phi >= TWO_PI:  # rounding at an exact multiple
        n, phi = n + 1, phi - TWO_PI
    return n, phi


class Imu(Sensor[ImuConfig]):
    kind = "imu"
    FIELDS = (
        FieldSpec("heading", "deg"),
        FieldSpec("roll", "deg"),
        FieldSpec("pitch", "deg"),
        FieldSpec("p", "deg/s"),
        FieldSpec("q", "deg/s"),
        FieldSpec("r", "deg/s"),
    )
    MAIN = ("heading",)
    LOG_VALUES = ("heading", "roll", "pitch", "p", "q", "r", "n_turns", "phi_c")
    LOG_TRUE = ("heading", "roll", "pitch", "p", "q", "r")

    def __init__(self, config: ImuConfig, rng: np.random.Generator) -> None:
        super().__init__(config, rng)
        self._R_bs = Rzyx(*config.orientation)
        self._aligned = not any(config.orientation)
        self._psi_cont: float | None = None
        self._bias = GaussMarkov(config.heading_bias, config.bias_time)

    def measure(self, truth: VehicleTruth) -> Reading:
        c = self.config
        eta, nu = truth.eta, truth.nu
        if self._aligned:
            roll, pitch, yaw = float(eta[3]), float(eta[4]), float(eta[5])
            p, q, r = float(nu[3]), float(nu[4]), float(nu[5])
        else:
            R_ns = Rzyx(float(eta[3]), float(eta[4]), float(eta[5])) @ self._R_bs
            roll, pitch, yaw = euler_zyx(R_ns)
            p, q, r = (float(x) for x in self._R_bs.T @ np.asarray(nu[3:6], dtype=float))
        heading = wrap_2pi(yaw)
        w = self.rng.standard_normal(6)
        sd: tuple[float, ...] = (c.noise, c.tilt_noise, c.tilt_noise)
        sd += (c.tilt_rate_noise, c.tilt_rate_noise, c.rate_noise)
        noise = [s * float(x) for s, x in zip(sd, w, strict=True)]
        if c.heading_bias > 0.0:  # drawn only when configured: the white stream stays the same
            noise[0] += self._bias.step(truth.t, float(self.rng.standard_normal()))
        true = (heading, wrap_pi(roll), pitch, p, q, r)
        return Reading(ideal=list(true), noise=noise, true=true)

    def build(
        self, t: float, t_arrival: float, valid: bool, values: list[float], reading: Reading
    ) -> ImuReading:
        heading, roll, pitch, p, q, r = values
        heading = wrap_2pi(heading)
        if self._psi_cont is None:
            self._psi_cont = heading
        else:  # unwrap: the smallest turn from the previous reading
            self._psi_cont += wrap_pi(heading - wrap_2pi(self._psi_cont))
        n_turns, phi_c = split_turns(self._psi_cont)
        return ImuReading(
            sensor=self.name,
            t=t,
            t_arrival=t_arrival,
            valid=valid,
            heading=heading,
            n_turns=n_turns,
            phi_c=phi_c,
            roll=roll,
            pitch=pitch,
            p=p,
            q=q,
            r=r,
        )
