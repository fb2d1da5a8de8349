"""The fault pipeline every sensor shares: what can go wrong, and how it is switched on.

A `SensorFaultSpec` is pure data (the test-case schema embeds it). The bench turns it into an
`ActiveFault` when it is injected; the sensor asks each active fault, once per sample,
whether it is engaged and applies it (see `hilbench.sensors.base`).

Episodes: a fault with `mean_interval` is not on all the time but in random episodes whose
starts arrive as a Poisson process with that mean interval, each lasting `episode` s (0: a
single sample). This is how the HiPAP's wild points, high-variance stretches and short
freezes of thesis section 4.5.2 (figures 4.7-4.10) are produced. Per sample, with dt the time
since the sensor's previous sample, an episode starts with probability 1 - exp(-dt /
mean_interval), which is exactly the probability of at least one Poisson arrival in dt.

Values are in the unit of the field they act on, as a person writes them: m, m/s, Pa, and
degrees or degrees per second for angle fields (converted to radians on injection).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, get_args

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

FaultKind = Literal[
    "dropout",
    "freeze",
    "bias",
    "drift",
    "noise_scale",
    "wild_points",
    "stuck",
    "random",
    "latency",
    "reduced_rate",
    "invalid_flag",
    "high_variance",
]

FAULT_KINDS: tuple[str, ...] = get_args(FaultKind)  # in the Literal's order (FAULT_BITS)

_EPISODIC = ("mean_interval", "episode")
# kind -> (required parameters, optional parameters); `field` and `duration` apply to all
_PARAMETERS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "dropout": ((), _EPISODIC),
    "freeze": ((), _EPISODIC),
    "bias": (("value",), ()),
    "drift": (("rate",), ()),
    "noise_scale": (("factor",), _EPISODIC),
    "wild_points": (("mean_interval", "magnitude"), ()),
    "stuck": (("value",), ()),
    "random": (("low", "high"), ()),
    "latency": (("extra",), ()),
    "reduced_rate": (("factor",), ()),
    "invalid_flag": ((), _EPISODIC),
    "high_variance": (("factor", "mean_interval", "episode"), ()),
}
_ALL_PARAMETERS: tuple[str, ...] = ("value", "rate", "factor", "mean_interval", "episode")
_ALL_PARAMETERS += ("magnitude", "low", "high", "extra")


class SensorFaultSpec(BaseModel):
    """One sensor fault: its kind, its named parameters, and which field it acts on.

    kind and its parameters (units of the field, degrees for angles):
      dropout        no messages at all                           [mean_interval, episode]
      freeze         the last value repeats, valid flag still set  [mean_interval, episode]
      bias           value: a step offset
      drift          rate: an offset growing at `rate` per s from the injection time
      noise_scale    factor: noise standard deviation multiplied  [mean_interval, episode]
      wild_points    mean_interval s between outliers, magnitude: outlier size
      stuck          value: the output stays at this constant
      random         low, high: the output is uniform random in [low, high]
      latency        extra: s added to the delivery delay
      reduced_rate   factor: the sample rate divided by factor (factor > 1 slows it)
      invalid_flag   valid flag cleared, data still flowing       [mean_interval, episode]
      high_variance  factor, mean_interval, episode: episodes of scaled-up noise
    field: which measured quantity (None: the sensor's main ones; freeze: the whole message).
    duration: s after injection when the fault clears itself (None: until cleared).
    """

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)

    kind: FaultKind
    field: str | None = Field(None, description="measured quantity, e.g. 'north'; None: main")
    value: float | None = Field(None, description="bias offset / stuck value, field unit")
    rate: float | None = Field(None, description="drift, field unit per s")
    factor: float | None = Field(None, gt=0, description="noise or rate factor")
    mean_interval: float | None = Field(None, gt=0, description="s, mean time between episodes")
    episode: float | None = Field(None, ge=0, description="s, episode length (0: one sample)")
    magnitude: float | None = Field(None, ge=0, description="wild-point size, field unit")
    low: float | None = Field(None, description="random: lower bound, field unit")
    high: float | None = Field(None, description="random: upper bound, field unit")
    extra: float | None = Field(None, ge=0, description="s, added latency")
    duration: float | None = Field(None, gt=0, description="s until the fault clears itself")

    @model_validator(mode="after")
    def _parameters_fit_kind(self) -> SensorFaultSpec:
        required, optional = _PARAMETERS[self.kind]
        missing = [p for p in required if getattr(self, p) is None]
        if missing:
            raise ValueError(f"{self.kind} needs {', '.join(missing)}")
        stray = [
            p
            for p in _ALL_PARAMETERS
            if getattr(self, p) is not None and p not in required and p not in optional
        ]
        if stray:
            raise ValueError(f"{', '.join(stray)} does not apply to {self.kind}")
        if self.low is not None and self.high is not None and self.high < self.low:
            raise ValueError("random needs low <= high")
        if self.kind == "reduced_rate" and self.factor is not None and self.factor < 1.0:
            raise ValueError("reduced_rate needs factor >= 1 (the rate is divided by it)")
        if self.episode is not None and self.mean_interval is None:
            raise ValueError("episode needs mean_interval")
        return self


@dataclass
class ActiveFault:
    """A fault switched on for one sensor: the spec in SI units plus its episode state."""

    handle: str
    spec: SensorFaultSpec
    fields: tuple[int, ...]  # indices into the sensor's fault fields
    scale: float  # field unit -> SI (pi/180 for degree fields, else 1)
    t_start: float
    t_end: float  # inf: until cleared
    rng: np.random.Generator
    background: bool = False  # part of the sensor's normal behaviour, not an injected fault
    engaged: bool = False  # on in the current sample
    _episode_end: float = -math.inf
    _last_t: float | None = None
    held: list[float] | None = field(default=None)  # freeze: the values being repeated
    held_message: object | None = None  # freeze of the whole message

    @property
    def kind(self) -> str:
        return self.spec.kind

    def engage(self, t: float) -> bool:
        """Whether the fault acts on the sample at t (advances the episode process)."""
        mean_interval = self.spec.mean_interval
        if mean_interval is None:
            self.engaged = True
            return True
        dt = t - (self.t_start if self._last_t is None else self._last_t)
        self._last_t = t
        if t < self._episode_end:
            self.engaged = True
            return True
        # P(at least one Poisson arrival in dt) = 1 - exp(-dt / mean_interval)
        if dt > 0.0 and self.rng.random() < -math.expm1(-dt / mean_interval):
            self._episode_end = t + (self.spec.episode or 0.0)
            self.engaged = True
            return True
        self.engaged = False
        return False

    def si(self, value: float | None) -> float:
        """A parameter of the spec in SI units of its field."""
        return 0.0 if value is None else value * self.scale


@dataclass(frozen=True)
class FaultEvent:
    """Start or end of an injected fault, for the run's event log."""

    t: float
    sensor: str
    handle: str
    kind: str
    action: Literal["start", "end"]


FAULT_BITS: dict[str, int] = {kind: 1 << i for i, kind in enumerate(FAULT_KINDS)}
"""Bit of each kind in the `sensor.<name>.fault_code` log column (dropout 1, freeze 2, ...)."""
