"""RDI Workhorse Navigator DVL (thesis 4.5.5): velocities in its own frame and four altitudes.

The DVL sits at r (lever arm) with its frame rotated by R_bs relative to BODY, so it measures
the velocity of its own point, in its own axes (rigid-body kinematics):

    v_point = v + omega x r                     bottom-fixed:  v_b = R_bs^T v_point
                                                water-fixed:   v_w = R_bs^T (v_point - R_nb^T v_c)

A forward-moving ROV therefore shows a constant sway offset -u sin(yaw_s) (figure 5.9) and a
turning ROV shows sway peaks r x_dvl (figure 5.21).

Four Janus beams leave the DVL at `beam_angle` from its z axis, at azimuths 0, 90, 180 and
270 deg in the DVL frame (beam 1 forward, 2 starboard, 3 aft, 4 port). Beam i, of direction
d_i in NED, meets the seabed plane z = D + s_n (n - n_0) + s_e (e - e_0) at range

    lambda_i = (D + s_n (p_n - n_0) + s_e (p_e - e_0) - p_z) / (d_z - s_n d_n - s_e d_e)

and reports lambda_i cos(beam_angle), the range projected on the DVL axis, as RDI does.
A beam is good when it hits the bottom within [min_altitude, max_altitude] at an incidence
no steeper than `max_incidence`; with fewer than three good beams the DVL loses bottom lock
and only water track is valid: u_b, v_b, w_b are then NaN and a bad beam's altitude is 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field, NonNegativeFloat, PositiveFloat

from hilbench.frames import Rzyx
from hilbench.sensors.base import Degrees, FieldSpec, Reading, Sensor, SensorConfigBase
from hilbench.sensors.messages import DvlReading
from hilbench.sensors.truth import VehicleTruth

_AZIMUTHS = (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi)


class DvlConfig(SensorConfigBase):
    kind: Literal["dvl"] = "dvl"
    noise: NonNegativeFloat = Field(0.004, description="m/s, bottom-track std ([34]: < 0.4 cm/s)")
    water_noise: NonNegativeFloat = Field(0.01, description="m/s, water-track std")
    altitude_noise: NonNegativeFloat = Field(0.02, description="m, std of each beam altitude")
    beam_angle: Degrees = Field(30.0, gt=0, lt=90, description="deg, beam from the DVL z axis")
    min_altitude: NonNegativeFloat = Field(0.7, description="m, closest bottom it can track")
    max_altitude: PositiveFloat = Field(90.0, description="m, bottom lock lost above this")
    max_incidence: Degrees = Field(
        65.0, gt=0, le=90, description="deg, beam-to-seabed-normal angle beyond which it fails"
    )
    min_beams: int = Field(3, ge=1, le=4, description="good beams needed for bottom lock")


@dataclass(frozen=True)
class _Beams:
    altitudes: tuple[float, float, float, float]  # m, measured (with noise), 0.0 for a bad beam
    ideal_mean: float  # m, mean noise-free altitude of the good beams (0.0: none)
    noise_mean: float  # m, mean noise of the good beams
    bottom_lock: bool


def beam_directions(beam_angle: float) -> list[tuple[float, float, float]]:
    """Unit beam vectors in the DVL frame (z down)."""
    sb, cb = math.sin(beam_angle), math.cos(beam_angle)
    return [(sb * math.cos(a), sb * math.sin(a), cb) for a in _AZIMUTHS]


def beam_range(
    p: tuple[float, float, float],
    d: tuple[float, float, float],
    origin_ne: tuple[float, float],
    seabed_depth: float,
    slope: tuple[float, float],
) -> float:
    """Slant range lambda from p along d (NED) to the seabed plane; inf if it never gets there."""
    s_n, s_e = slope
    denominator = d[2] - s_n * d[0] - s_e * d[1]
    height = seabed_depth + s_n * (p[0] - origin_ne[0]) + s_e * (p[1] - origin_ne[1]) - p[2]
    if denominator <= 1e-12 or height <= 0.0:
        return math.inf
    return height / denominator


class Dvl(Sensor[DvlConfig]):
    kind = "dvl"
    FIELDS = (
        FieldSpec("u_b", "m/s"),
        FieldSpec("v_b", "m/s"),
        FieldSpec("w_b", "m/s"),
        FieldSpec("u_w", "m/s"),
        FieldSpec("v_w", "m/s"),
        FieldSpec("w_w", "m/s"),
        FieldSpec("altitude", "m"),
    )
    MAIN = ("u_b", "v_b", "w_b")
    LOG_VALUES = ("u_b", "v_b", "w_b", "u_w", "v_w", "w_w", "altitude", "bottom_lock")
    LOG_TRUE = ("u_b", "v_b", "w_b", "u_w", "v_w", "w_w", "altitude")

    def __init__(self, config: DvlConfig, rng: np.random.Generator) -> None:
        super().__init__(config, rng)
        self._r = np.asarray(config.position, dtype=float)
        self._R_sb = Rzyx(*config.orientation).T
        # beam directions in BODY, one per column: R_bs b_i (fixed by the mounting)
        beams_s = np.array(beam_directions(config.beam_angle)).T
        self._beams_b = Rzyx(*config.orientation) @ beams_s
        self._cos_incidence_min = math.cos(config.max_incidence)

    def measure(self, truth: VehicleTruth) -> Reading:
        c = self.config
        eta, nu = truth.eta, truth.nu
        R_nb = Rzyx(float(eta[3]), float(eta[4]), float(eta[5]))
        v_point = np.asarray(nu[:3], dtype=float) + _cross(nu[3:6], self._r)  # v + omega x r
        v_c_body = R_nb.T @ np.asarray(truth.current_ned, dtype=float)
        v_bottom = [float(x) for x in self._R_sb @ v_point]
        v_water = [float(x) for x in self._R_sb @ (v_point - v_c_body)]
        w = self.rng.standard_normal(6)
        sd = (c.noise,) * 3 + (c.water_noise,) * 3
        noise = [s * float(x) for s, x in zip(sd, w, strict=True)]
        p = np.asarray(eta[:3], dtype=float) + R_nb @ self._r  # the DVL point in NED
        beams = self._beams(truth, p, R_nb @ self._beams_b)
        noise.append(beams.noise_mean)
        bottom = v_bottom if beams.bottom_lock else [math.nan] * 3
        true = (*v_bottom, *v_water, _height_above_seabed(truth, p))
        return Reading(
            ideal=[*bottom, *v_water, beams.ideal_mean],
            noise=noise,
            true=true,
            context=beams,
        )

    def _beams(self, truth: VehicleTruth, p: np.ndarray, d_ned: np.ndarray) -> _Beams:
        """The four beams from the DVL point p along the columns of d_ned (NED)."""
        c = self.config
        p3 = (float(p[0]), float(p[1]), float(p[2]))
        origin = (float(truth.eta[0]), float(truth.eta[1]))
        s_n, s_e = truth.seabed_slope
        k = 1.0 / math.sqrt(s_n * s_n + s_e * s_e + 1.0)  # seabed normal k (-s_n, -s_e, 1)
        cb = math.cos(c.beam_angle)
        w = self.rng.standard_normal(4)
        measured: list[float] = []
        ideal_good: list[float] = []
        noise_good: list[float] = []
        for i in range(4):
            d3 = (float(d_ned[0, i]), float(d_ned[1, i]), float(d_ned[2, i]))
            a = beam_range(p3, d3, origin, truth.seabed_depth, truth.seabed_slope) * cb
            cos_incidence = k * (d3[2] - s_n * d3[0] - s_e * d3[1])
            if (
                math.isfinite(a)
                and c.min_altitude <= a <= c.max_altitude
                and (cos_incidence >= self._cos_incidence_min)
            ):
                e = c.altitude_noise * float(w[i])
                ideal_good.append(a)
                noise_good.append(e)
                measured.append(a + e)
            else:
                measured.append(0.0)
        n = len(ideal_good)
        return _Beams(
            altitudes=(measured[0], measured[1], measured[2], measured[3]),
            ideal_mean=sum(ideal_good) / n if n else 0.0,
            noise_mean=sum(noise_good) / n if n else 0.0,
            bottom_lock=n >= c.min_beams,
        )

    def build(
        self, t: float, t_arrival: float, valid: bool, values: list[float], reading: Reading
    ) -> DvlReading:
        beams: _Beams = reading.context
        u_b, v_b, w_b, u_w, v_w, w_w, altitude = values
        return DvlReading(
            sensor=self.name,
            t=t,
            t_arrival=t_arrival,
            valid=valid,
            bottom_lock=beams.bottom_lock,
            u_b=u_b,
            v_b=v_b,
            w_b=w_b,
            u_w=u_w,
            v_w=v_w,
            w_w=w_w,
            altitudes=beams.altitudes,
            altitude=altitude,
        )


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for 3-vectors (np.cross costs tens of microseconds per call)."""
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def _height_above_seabed(truth: VehicleTruth, p: np.ndarray) -> float:
    """True height of the NED point p above the seabed plane, straight down."""
    s_n, s_e = truth.seabed_slope
    n0, e0 = float(truth.eta[0]), float(truth.eta[1])
    seabed = truth.seabed_depth + s_n * (float(p[0]) - n0) + s_e * (float(p[1]) - e0)
    return seabed - float(p[2])
