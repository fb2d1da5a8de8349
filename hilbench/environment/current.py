"""Ocean current: constant or first-order Gauss-Markov speed and direction (thesis eq. 3.20).

The thesis recommends U_dot + mu U = w (eq. 3.20; Fossen 2011 section 8.3) with a saturation
element. We apply it to the deviation of speed (and of direction) from a mean, so a mean of
zero gives eq. 3.20 verbatim and a non-zero mean gives a current that wanders around it:

    U = U_mean + x,   x_dot + mu x = w,   E[w(t) w(s)] = sigma^2 delta(t - s)

discretised exactly over a step h (not an Euler step, whose statistics change with h):

    x_{k+1} = e^{-mu h} x_k + sigma sqrt((1 - e^{-2 mu h}) / (2 mu)) N(0, 1)

which keeps the stationary variance sigma^2 / (2 mu) and the lag-1 autocorrelation
e^{-mu h} for every h. With mu = 0 the process is a random walk (variance sigma^2 h per
step) held inside its limits by the saturation. The direction is where the water flows
toward, measured from north, clockwise; the current is horizontal (thesis 3.1.8).
"""

from __future__ import annotations

import bisect
import itertools
import math
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    NonNegativeFloat,
    field_validator,
    model_validator,
)

from hilbench.frames import Vec3, wrap_2pi

Array = npt.NDArray[np.float64]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class GaussMarkov(_Strict):
    """A first-order Gauss-Markov process around a mean, with saturation (eq. 3.20).

    Units are those of the quantity it describes (m/s for speed, degrees for direction).
    """

    mean: float = Field(description="long-run mean (m/s or deg)")
    mu: NonNegativeFloat = Field(description="1/s, inverse correlation time; 0 = random walk")
    sigma: NonNegativeFloat = Field(description="white-noise intensity (unit / sqrt(s))")
    initial: float | None = Field(None, description="value at t = 0; default: the mean")
    min: float | None = Field(None, description="saturation lower limit")
    max: float | None = Field(None, description="saturation upper limit")

    @model_validator(mode="after")
    def _limits_contain_start(self) -> GaussMarkov:
        lo = -math.inf if self.min is None else self.min
        hi = math.inf if self.max is None else self.max
        if lo > hi:
            raise ValueError(f"min ({self.min}) is above max ({self.max})")
        start = self.mean if self.initial is None else self.initial
        if not lo <= start <= hi:
            raise ValueError(f"initial value {start} lies outside [{self.min}, {self.max}]")
        if self.mu == 0.0 and self.sigma > 0.0 and (self.min is None or self.max is None):
            raise ValueError("a random walk (mu = 0) needs both min and max to stay bounded")
        return self


class DepthProfile(_Strict):
    """Current over depth: pairs (depth m, value), linearly interpolated, constant beyond ends.

    kind 'factor': the value multiplies the process speed U(t).
    kind 'speed': the values are measured speeds in m/s; the model scales them by
    U(t) / U_mean, so a constant current reproduces the measured profile exactly.
    """

    kind: Literal["factor", "speed"] = "factor"
    points: list[tuple[float, NonNegativeFloat]] = Field(min_length=1, max_length=1000)

    @model_validator(mode="after")
    def _increasing_depth(self) -> DepthProfile:
        depths = [d for d, _ in self.points]
        if any(b <= a for a, b in itertools.pairwise(depths)):
            raise ValueError("profile depths must be strictly increasing")
        return self


def _number_or_process(schema: dict[str, Any]) -> None:
    """JSON Schema: the YAML may give a plain number where a process is expected."""
    ref = schema.pop("$ref", None)
    if ref is not None:
        schema["anyOf"] = [{"type": "number"}, {"$ref": ref}]


def _constant(value: float) -> GaussMarkov:
    return GaussMarkov(mean=value, mu=0.0, sigma=0.0)


class CurrentConfig(_Strict):
    """Current at the vehicle. YAML speaks m/s and degrees; the model works in radians.

    speed: a number (constant, m/s) or a Gauss-Markov process in m/s.
    direction: a number (constant, deg toward, from north clockwise) or a process in deg.
    A number is read as the constant process {mean: number, mu: 0, sigma: 0}, so an error
    inside a process points at its own key.
    """

    speed: GaussMarkov = Field(
        default_factory=lambda: _constant(0.0),
        description="m/s: a number (constant) or a Gauss-Markov process",
        json_schema_extra=_number_or_process,
    )
    direction: GaussMarkov = Field(
        default_factory=lambda: _constant(0.0),
        description="deg, where the current flows toward, from north clockwise: a number "
        "(constant) or a Gauss-Markov process",
        json_schema_extra=_number_or_process,
    )
    profile: DepthProfile | None = Field(None, description="optional variation over depth")

    @field_validator("speed", "direction", mode="before")
    @classmethod
    def _number_is_a_constant(cls, v: Any) -> Any:
        if isinstance(v, int | float) and not isinstance(v, bool):
            return {"mean": float(v), "mu": 0.0, "sigma": 0.0}
        if not isinstance(v, dict | GaussMarkov):
            raise ValueError(
                "expected a number (a constant) or a Gauss-Markov process "
                "{mean, mu, sigma, initial, min, max}"
            )
        return v

    @field_validator("speed")
    @classmethod
    def _speed_not_negative(cls, v: GaussMarkov) -> GaussMarkov:
        if is_constant(v) and v.mean < 0:
            raise ValueError("speed must be >= 0 (reverse the direction instead)")
        if not is_constant(v) and (v.min is None or v.min < 0):
            raise ValueError("a Gauss-Markov speed needs min >= 0 (a speed is not negative)")
        return v

    @model_validator(mode="after")
    def _profile_scale(self) -> CurrentConfig:
        if self.profile is not None and self.profile.kind == "speed" and self.speed.mean <= 0:
            raise ValueError("a 'speed' profile needs a mean speed > 0 to scale by")
        return self


def is_constant(p: GaussMarkov) -> bool:
    return p.mu == 0.0 and p.sigma == 0.0 and p.initial in (None, p.mean)


class _Process:
    """One scalar channel: eq. 3.20 on the deviation from the mean (constant if mu = sigma = 0)."""

    def __init__(self, spec: GaussMarkov, scale: float) -> None:
        # scale converts the YAML unit to SI (1 for m/s, pi/180 for degrees)
        self.mean = spec.mean * scale
        self.value = (spec.mean if spec.initial is None else spec.initial) * scale
        self.mu = spec.mu
        self.sigma = spec.sigma * scale
        self.lo = -math.inf if spec.min is None else spec.min * scale
        self.hi = math.inf if spec.max is None else spec.max * scale
        self._h = math.nan  # step of the cached transition
        self._phi, self._q = 1.0, 0.0

    def step(self, h: float, rng: np.random.Generator) -> None:
        if self.sigma == 0.0 and self.mu == 0.0:
            return
        if h != self._h:
            self._h = h
            self._phi, self._q = exact_gauss_markov(self.mu, self.sigma, h)
        x = self.value - self.mean
        x = self._phi * x + self._q * rng.standard_normal()
        self.value = min(max(self.mean + x, self.lo), self.hi)  # saturation element

    def set(self, value: float, what: str) -> None:
        if not self.lo <= value <= self.hi:
            raise ValueError(f"{what} {value} lies outside the limits [{self.lo}, {self.hi}]")
        self.mean = self.value = value


def exact_gauss_markov(mu: float, sigma: float, h: float) -> tuple[float, float]:
    """Transition e^{-mu h} and noise gain of eq. 3.20 integrated exactly over h."""
    if mu == 0.0:
        return 1.0, sigma * math.sqrt(h)  # random walk: the mu -> 0 limit
    phi = math.exp(-mu * h)
    return phi, sigma * math.sqrt(-math.expm1(-2.0 * mu * h) / (2.0 * mu))


class CurrentModel:
    """The current the plant and the umbilical see; advanced by the sim loop with step(h)."""

    def __init__(self, config: CurrentConfig, rng: np.random.Generator) -> None:
        self.config = config
        self._rng = rng
        self._speed = _Process(config.speed, 1.0)
        self._direction = _Process(config.direction, math.pi / 180.0)
        # the profile as depth factors f_i at depths d_i (a 'speed' profile divided by U_mean)
        points = config.profile.points if config.profile is not None else []
        scale = 1.0
        if config.profile is not None and config.profile.kind == "speed":
            scale = 1.0 / config.speed.mean  # validated > 0
        self._profile_depths = [float(d) for d, _ in points]
        self._profile_factors = [float(v) * scale for _, v in points]

    @property
    def speed(self) -> float:
        """m/s, the process speed U(t) (at the profile's reference, before the depth factor)."""
        return self._speed.value

    @property
    def direction(self) -> float:
        """rad in [0, 2 pi), where the current flows toward, from north clockwise."""
        return wrap_2pi(self._direction.value)

    def step(self, h: float) -> None:
        """Advance speed and direction over h seconds (eq. 3.20, exact discretisation)."""
        if h <= 0.0:
            raise ValueError(f"step h must be positive, got {h}")
        self._speed.step(h, self._rng)
        self._direction.step(h, self._rng)

    def set(self, speed: float | None = None, direction: float | None = None) -> None:
        """Scripted change (m/s, rad): the value and the mean it now wanders around."""
        if speed is not None:
            if speed < 0:
                raise ValueError(f"current speed must be >= 0, got {speed}")
            self._speed.set(float(speed), "current speed")
        if direction is not None:
            self._direction.set(float(direction), "current direction")

    def depth_factor(self, depth: float) -> float:
        """Multiplier f(depth) of U(t): linear between the profile's points, constant beyond
        its ends, 1 without a profile."""
        d, f = self._profile_depths, self._profile_factors
        if not d:
            return 1.0
        if depth <= d[0]:
            return f[0]
        if depth >= d[-1]:
            return f[-1]
        i = bisect.bisect_right(d, depth)
        w = (depth - d[i - 1]) / (d[i] - d[i - 1])
        return f[i - 1] + w * (f[i] - f[i - 1])

    def velocity_ned(self, depth: float) -> Vec3:
        """m/s, water velocity in NED at a depth (horizontal; thesis 3.1.8)."""
        U = self.speed * self.depth_factor(depth)
        beta = self._direction.value
        return np.array([U * math.cos(beta), U * math.sin(beta), 0.0])

    def profile_ned(self) -> tuple[Array, Array] | None:
        """The current over depth for the umbilical: depths (n,) and NED velocities (n, 3) at
        the profile's points, piecewise linear between them and constant beyond (exactly as
        velocity_ned); None without a profile (the same current at every depth)."""
        if not self._profile_depths:
            return None
        beta = self._direction.value
        U = self.speed * np.array(self._profile_factors)
        v = np.column_stack([U * math.cos(beta), U * math.sin(beta), np.zeros_like(U)])
        return np.array(self._profile_depths), v
