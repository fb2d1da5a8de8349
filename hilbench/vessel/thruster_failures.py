"""Thruster failure modes (issue #3): each a named mode with strict, documented parameters.

A failure acts on one stage of the thruster model (see thrusters.py for the stages):

  mode              stage it changes                      parameters
  loss              drive off: no thrust, no power         -
  stuck             shaft held at a speed                  speed_fraction (None = as it was)
  reduced           thrust times a fraction                fraction in [0, 1]
  reversed          commanded speed negated (wiring)       -
  slow              time constant times a factor           factor > 1
  oscillating       shaft speed + A n_max sin(2 pi f t)    amplitude (of n_max), frequency Hz
  noisy             shaft speed + Gauss-Markov noise       amplitude (std, of n_max),
                                                           correlation_time s
  ignores_commands  keeps the speed reference it had       -
                    (a drive that lost its command link)

One failure per thruster at a time; injecting another replaces it. Clearing restores the
nominal model from the state the thruster is in (no jump in shaft speed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal, get_args

from pydantic import BaseModel, ConfigDict, Field, ValidationError, ValidationInfo, field_validator

FailureMode = Literal[
    "loss", "stuck", "reduced", "reversed", "slow", "oscillating", "noisy", "ignores_commands"
]
FAILURE_MODES: tuple[str, ...] = get_args(FailureMode)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class LossParams(_Strict):
    pass


class StuckParams(_Strict):
    speed_fraction: float | None = Field(
        None, ge=-1, le=1, description="shaft speed as a fraction of n_max; None = as it was"
    )


class ReducedParams(_Strict):
    fraction: float = Field(ge=0, le=1, description="remaining thrust fraction")


class ReversedParams(_Strict):
    pass


class SlowParams(_Strict):
    factor: float = Field(gt=1, le=1000, description="time constant multiplier")


class OscillatingParams(_Strict):
    amplitude: float = Field(gt=0, le=1, description="fraction of n_max")
    frequency: float = Field(gt=0, le=50, description="Hz")


class NoisyParams(_Strict):
    amplitude: float = Field(gt=0, le=1, description="standard deviation, fraction of n_max")
    correlation_time: float = Field(0.5, gt=0, le=3600, description="s, 1/mu of the noise")


class IgnoresCommandsParams(_Strict):
    pass


PARAMS: dict[str, type[_Strict]] = {
    "loss": LossParams,
    "stuck": StuckParams,
    "reduced": ReducedParams,
    "reversed": ReversedParams,
    "slow": SlowParams,
    "oscillating": OscillatingParams,
    "noisy": NoisyParams,
    "ignores_commands": IgnoresCommandsParams,
}


def _explain(exc: ValidationError) -> str:
    return "; ".join(
        f"{'.'.join(str(p) for p in e['loc']) or 'params'}: "
        + ("unknown parameter" if e["type"] == "extra_forbidden" else e["msg"])
        for e in exc.errors(include_url=False)
    )


def parse_params(mode: str, params: dict[str, Any]) -> _Strict:
    """Validate a mode's parameters; ValueError names the mode and the bad parameter."""
    if mode not in PARAMS:
        raise ValueError(f"unknown failure mode {mode!r}; known modes are {', '.join(PARAMS)}")
    try:
        return PARAMS[mode].model_validate(params)
    except ValidationError as exc:
        raise ValueError(f"failure mode {mode!r}: {_explain(exc)}") from None


class ThrusterFailureSpec(_Strict):
    """A failure as a test case writes it: `{mode: stuck, params: {speed_fraction: 0.5}}`."""

    mode: FailureMode
    params: dict[str, float | None] = Field(default_factory=dict)

    @field_validator("params")
    @classmethod
    def _params_fit_mode(cls, v: dict[str, float | None], info: ValidationInfo) -> Any:
        mode = info.data.get("mode")
        if mode is not None:
            parse_params(mode, v)
        return v


@dataclass(frozen=True)
class Effect:
    """What a failure does to the stages of one thruster; the nominal value is no effect."""

    drive_off: bool = False  # no electrical power, reference 0, thrust 0
    stuck_speed: float = math.nan  # rev/s the shaft is held at (nan = free)
    thrust_factor: float = 1.0
    command_sign: float = 1.0
    time_constant_factor: float = 1.0
    hold_reference: float = math.nan  # rev/s reference kept instead of the command (nan = none)
    oscillation_amplitude: float = 0.0  # rev/s
    oscillation_frequency: float = 0.0  # Hz
    noise_std: float = 0.0  # rev/s
    noise_mu: float = 0.0  # 1/s


NOMINAL = Effect()


def effect_of(
    mode: str, params: _Strict, max_speed: float, speed: float, reference: float
) -> Effect:
    """The Effect of a failure injected while the shaft turns at `speed` toward `reference`."""
    if isinstance(params, StuckParams):
        held = speed if params.speed_fraction is None else params.speed_fraction * max_speed
        return Effect(stuck_speed=held)
    if isinstance(params, ReducedParams):
        return Effect(thrust_factor=params.fraction)
    if isinstance(params, SlowParams):
        return Effect(time_constant_factor=params.factor)
    if isinstance(params, OscillatingParams):
        return Effect(
            oscillation_amplitude=params.amplitude * max_speed,
            oscillation_frequency=params.frequency,
        )
    if isinstance(params, NoisyParams):
        return Effect(
            noise_std=params.amplitude * max_speed, noise_mu=1.0 / params.correlation_time
        )
    effects = {
        "loss": Effect(drive_off=True, thrust_factor=0.0),
        "reversed": Effect(command_sign=-1.0),
        "ignores_commands": Effect(hold_reference=reference),
    }
    return effects[mode]
