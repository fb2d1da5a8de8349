"""Linear (Airy) waves in deep water: regular, or irregular from a JONSWAP spectrum.

The sea is a sum of long-crested components i with amplitude a_i, frequency omega_i, wave
number k_i (deep water, omega^2 = g k), propagation direction beta_i (toward, from north,
clockwise) and phase phi_i. The binding convention, shared with the plant kernel:

    theta_i = omega_i t - k_i (N cos beta_i + E sin beta_i) + phi_i
    surface elevation (up)          zeta   = sum a_i cos theta_i
    at depth d (positive down), with A_i = a_i e^{-k_i d}:
      horizontal velocity along beta_i   omega_i A_i cos theta_i
      vertical velocity (down positive)  omega_i A_i sin theta_i
      horizontal acceleration           -omega_i^2 A_i sin theta_i
      vertical acceleration (down)       omega_i^2 A_i cos theta_i

(Faltinsen 1990 table 2.1; Fossen 2011 section 8.2.) The e^{-k d} decay is why an ROV at
60 m does not feel a 5 s swell (k = 0.16 1/m, e^{-k d} = 6e-5) but one at 2 m does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, model_validator

from hilbench.frames import G, Vec3

Array = npt.NDArray[np.float64]

MAX_COMPONENTS = 2000


class WaveConfig(BaseModel):
    """Waves near the surface. YAML speaks metres, seconds and degrees.

    kind 'regular': amplitude, period, direction (and phase).
    kind 'jonswap': Hs, Tp, gamma, direction, components, optional omega range; the phases
    (and the frequencies within their bins) are drawn from the run's seeded generator.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    kind: Literal["regular", "jonswap"]
    direction: float = Field(0.0, description="deg, where the waves travel toward, from north")
    amplitude: PositiveFloat | None = Field(None, description="m, regular: crest height a")
    period: PositiveFloat | None = Field(None, description="s, regular: wave period")
    phase: float = Field(0.0, description="deg, regular: phase phi")
    Hs: PositiveFloat | None = Field(None, description="m, jonswap: significant wave height")
    Tp: PositiveFloat | None = Field(None, description="s, jonswap: peak period")
    gamma: float = Field(3.3, ge=1.0, le=7.0, description="jonswap peak enhancement")
    components: int = Field(100, ge=1, le=MAX_COMPONENTS, description="jonswap: number")
    omega_min: PositiveFloat | None = Field(None, description="rad/s; default 0.5 omega_p")
    omega_max: PositiveFloat | None = Field(None, description="rad/s; default 4 omega_p")
    spreading: float | None = Field(
        None,
        ge=1.0,
        le=50.0,
        description="jonswap: exponent n of the cos^n directional spreading about `direction` "
        "(DNV-RP-C205 3.5.8; 2-4 for wind sea); none: long-crested",
    )

    @model_validator(mode="after")
    def _fields_fit_kind(self) -> WaveConfig:
        regular = {"amplitude": self.amplitude, "period": self.period}
        jonswap = {"Hs": self.Hs, "Tp": self.Tp}
        bands = {"omega_min": self.omega_min, "omega_max": self.omega_max}
        bands["spreading"] = self.spreading
        if self.kind == "regular":
            need, refuse = regular, {**jonswap, **bands}
        else:
            need, refuse = jonswap, regular
        missing = [k for k, v in need.items() if v is None]
        if missing:
            raise ValueError(f"{self.kind} waves need {', '.join(missing)}")
        extra = [k for k, v in refuse.items() if v is not None]
        if extra:
            raise ValueError(f"{', '.join(extra)} do not apply to {self.kind} waves")
        if self.kind == "jonswap":
            lo, hi = self.omega_range()
            if lo >= hi:
                raise ValueError(f"omega_min ({lo:.3f}) must be below omega_max ({hi:.3f})")
        return self

    def omega_range(self) -> tuple[float, float]:
        """rad/s, the discretised band of a JONSWAP sea."""
        if self.Tp is None:
            raise ValueError("omega_range applies to jonswap waves")
        omega_p = 2.0 * math.pi / self.Tp
        lo = 0.5 * omega_p if self.omega_min is None else self.omega_min
        hi = 4.0 * omega_p if self.omega_max is None else self.omega_max
        return lo, hi


@dataclass(frozen=True)
class WaveComponents:
    """The discretised sea: one entry per component (SI units, radians)."""

    amplitude: Array  # m, a_i
    omega: Array  # rad/s
    k: Array  # rad/m, omega^2 / g
    direction: Array  # rad, propagation direction beta_i from north, clockwise
    phase: Array  # rad, phi_i


def jonswap(omega: Array, Hs: float, Tp: float, gamma: float = 3.3) -> Array:
    """JONSWAP spectrum S(omega) [m^2 s/rad] (DNV-RP-C205 section 3.5.5).

    S = A_gamma S_PM gamma^exp(-(omega - omega_p)^2 / (2 s^2 omega_p^2)), s = 0.07 / 0.09,
    S_PM = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega/omega_p)^-4), A_gamma = 1 - 0.287 ln gamma.
    """
    omega = np.asarray(omega, dtype=float)
    omega_p = 2.0 * math.pi / Tp
    S_PM = 5.0 / 16.0 * Hs**2 * omega_p**4 * omega**-5.0 * np.exp(-1.25 * (omega / omega_p) ** -4)
    s = np.where(omega <= omega_p, 0.07, 0.09)
    peak = gamma ** np.exp(-((omega - omega_p) ** 2) / (2.0 * s**2 * omega_p**2))
    return (1.0 - 0.287 * math.log(gamma)) * S_PM * peak


def deep_water_wave_number(omega: Array) -> Array:
    """k = omega^2 / g (deep-water dispersion)."""
    return np.asarray(omega, dtype=float) ** 2 / G


def wave_components(config: WaveConfig, rng: np.random.Generator) -> WaveComponents:
    """Discretise the sea. A JONSWAP sea uses equal bins, one frequency drawn inside each
    (so the record does not repeat every 2 pi / d_omega), a_i = sqrt(2 S(omega_i) d_omega),
    and phases uniform on [0, 2 pi). A short-crested sea gives each component one direction
    drawn from the spreading function (one direction per frequency: no phase locking)."""
    beta = math.radians(config.direction)
    if config.kind == "regular":
        assert config.amplitude is not None and config.period is not None  # validated
        omega = np.array([2.0 * math.pi / config.period])
        return WaveComponents(
            amplitude=np.array([config.amplitude]),
            omega=omega,
            k=deep_water_wave_number(omega),
            direction=np.array([beta]),
            phase=np.array([math.radians(config.phase)]),
        )
    assert config.Hs is not None and config.Tp is not None  # validated
    lo, hi = config.omega_range()
    n = config.components
    d_omega = (hi - lo) / n
    omega = lo + d_omega * (np.arange(n) + rng.uniform(0.0, 1.0, n))
    amplitude = np.sqrt(2.0 * jonswap(omega, config.Hs, config.Tp, config.gamma) * d_omega)
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    direction = np.full(n, beta)
    if config.spreading is not None:  # drawn after the phases: long-crested seeds unchanged
        direction = beta + spreading_angles(config.spreading, n, rng)
    return WaveComponents(
        amplitude=amplitude,
        omega=omega,
        k=deep_water_wave_number(omega),
        direction=direction,
        phase=phase,
    )


def spreading_angles(exponent: float, count: int, rng: np.random.Generator) -> Array:
    """rad, angles from the mean direction drawn from D(theta) ~ cos^n(theta) on
    |theta| <= pi/2 (DNV-RP-C205 3.5.8), by inverting its cumulative distribution."""
    grid = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 2001)
    pdf = np.cos(grid) ** exponent
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (pdf[1:] + pdf[:-1]) * np.diff(grid))])
    return np.interp(rng.uniform(0.0, 1.0, count), cdf / cdf[-1], grid)


def _theta(c: WaveComponents, north: float, east: float, t: float) -> Array:
    x = north * np.cos(c.direction) + east * np.sin(c.direction)
    return c.omega * t - c.k * x + c.phase


def surface_elevation(c: WaveComponents, north: float, east: float, t: float) -> float:
    """m, zeta (up positive) at a horizontal position."""
    return float(np.sum(c.amplitude * np.cos(_theta(c, north, east, t))))


def particle_kinematics(
    c: WaveComponents, north: float, east: float, depth: float, t: float
) -> tuple[Vec3, Vec3]:
    """Water particle velocity and acceleration in NED at a point (the oracle, readable form).

    depth: m, positive down from the mean surface. Above the mean surface (depth < 0) the
    linear theory is not valid; the decay factor is capped at 1 there (no e^{+k z} blow-up).
    """
    theta = _theta(c, north, east, t)
    A = c.amplitude * np.exp(-c.k * max(depth, 0.0))
    u_h = c.omega * A * np.cos(theta)  # along beta_i
    a_h = -(c.omega**2) * A * np.sin(theta)
    velocity = np.array(
        [
            np.sum(u_h * np.cos(c.direction)),
            np.sum(u_h * np.sin(c.direction)),
            np.sum(c.omega * A * np.sin(theta)),
        ]
    )
    acceleration = np.array(
        [
            np.sum(a_h * np.cos(c.direction)),
            np.sum(a_h * np.sin(c.direction)),
            np.sum(c.omega**2 * A * np.cos(theta)),
        ]
    )
    return velocity, acceleration


def significant_wave_height(c: WaveComponents) -> float:
    """m, Hs = 4 sqrt(m0), m0 = sum a_i^2 / 2 (the discretised sea's zeroth moment)."""
    return 4.0 * math.sqrt(float(np.sum(c.amplitude**2)) / 2.0)
