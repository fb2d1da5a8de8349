"""The contract every control system under test meets (in-process; the wire links serve it too).

Small and stable, like Gymnasium's reset/step:

    cs.reset(config)            once, before the first step
    out = cs.step(inp)          every control period

The control system sees only what a real one would: its configuration (a *nominal* vessel
model, the thruster layout, sensor mountings, rates), the sensor messages that arrived since
the last call, and operator commands. It never sees the simulator's truth. Everything it
returns is logged under `cs.*`.

What it returns is checked here, by the same functions on every link (in this process, and
at the far end of a TCP or serial link before anything is encoded): `checked_output`,
`checked_commands`, `checked_status`. A value the contract does not allow is a
`ContractError` ("control system sent ..."); the item is an ERROR blamed on the system.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Collection
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from hilbench.frames import Mat6, Vec3, Vec6
from hilbench.sensors.messages import AnyMeasurement


@dataclass(frozen=True)
class ThrusterInfo:
    """What the control system knows of one thruster (from the vessel fixture)."""

    id: str  # e.g. "1", "port_aft"
    position: Vec3  # m, BODY, from the body origin
    direction: Vec3  # unit force direction, BODY
    max_thrust_forward: float  # N at command +1
    max_thrust_reverse: float  # N (positive number) at command -1


@dataclass(frozen=True)
class SensorMounting:
    """Where a sensor sits, as documented to the control system (its installation data)."""

    name: str  # "hipap", "dvl", ...
    kind: str  # "hipap" | "gps" | "pressure" | "imu" | "dvl"
    position: Vec3  # m, BODY lever arm
    orientation: Vec3  # rad, roll/pitch/yaw of the sensor frame relative to BODY
    rate: float  # Hz, nominal


@dataclass(frozen=True)
class NominalModel:
    """The vessel model the control system may know (may differ from the plant's)."""

    name: str
    M_RB: Mat6
    M_A: Mat6
    D_L: Mat6
    D_NL: Vec6  # diagonal coefficients d_i of D_NL = diag(d_i |nu_i|)
    W: float  # N, weight
    B: float  # N, buoyancy
    r_g: Vec3  # m, CoG in BODY
    r_b: Vec3  # m, CoB in BODY


@dataclass(frozen=True)
class ControlConfig:
    vessel: NominalModel
    thrusters: tuple[ThrusterInfo, ...]
    sensors: tuple[SensorMounting, ...]
    control_period: float  # s, nominal period between step() calls
    origin_latitude: float = 0.0  # rad, geodetic origin of the NED frame
    origin_longitude: float = 0.0  # rad
    parameters: dict[str, Any] = field(default_factory=dict)  # free, from the test case


@dataclass(frozen=True)
class OperatorCommand:
    """A command from the test script or operator.

    kind and its payload keys (SI units, radians):
      "mode":            {"mode": "dp" | "idle" | "path" | "manual"}
      "setpoint":        {"north", "east", "depth", "heading"} (any subset)
      "waypoints":       {"points": [[north, east, depth], ...], "speed": m/s}
      "path":            {"pattern": "lawnmower", ...} (expanded by the bench into waypoints)
      "thruster_failed": {"id": str, "failed": bool}
      "parameter":       {"name": str, "value": float}
    """

    kind: str
    payload: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class ControlInput:
    t: float  # s, simulated time of this call
    measurements: tuple[AnyMeasurement, ...]  # arrived since the last call, in arrival order
    commands: tuple[OperatorCommand, ...] = ()


@dataclass
class ControlStatus:
    mode: str = "idle"
    eta_hat: Vec6 = field(default_factory=lambda: np.zeros(6))
    nu_hat: Vec6 = field(default_factory=lambda: np.zeros(6))
    alarms: dict[str, bool] = field(default_factory=dict)  # name -> active
    signals: dict[str, float] = field(default_factory=dict)  # free internal signals


@dataclass
class ControlOutput:
    """Thruster commands normalised to [-1, 1] (the thruster maps them to shaft speed)."""

    thruster_commands: dict[str, float]
    status: ControlStatus = field(default_factory=ControlStatus)


@runtime_checkable
class ControlSystem(Protocol):
    def reset(self, config: ControlConfig) -> None: ...

    def step(self, inp: ControlInput) -> ControlOutput: ...


@runtime_checkable
class TwoPhaseStep(Protocol):
    """Optional, for speed over a wire link: a step in two phases, the thruster commands
    first, then the rest of the period's work (monitoring, alarms, the status). The far end
    of a TCP or serial link sends the telegram between the two, so the bench steps its
    plant while the system finishes. step(inp) must give what the two give in turn."""

    def step_commands(self, inp: ControlInput) -> dict[str, float]: ...

    def step_status(self) -> ControlStatus: ...


def two_phase(cs: object) -> TwoPhaseStep | None:
    """`cs` as a TwoPhaseStep, or None: also None when a subclass overrides step() below
    the class that split it (the override changed what a step does; it runs in one piece)."""
    if not isinstance(cs, TwoPhaseStep):
        return None
    mro = type(cs).__mro__

    def depth(name: str) -> int:
        return next((i for i, c in enumerate(mro) if name in vars(c)), len(mro))

    return cs if depth("step") >= depth("step_commands") else None


# --- the contract's checks -----------------------------------------------------------------

MAX_TEXT = 200  # characters of a mode or of an alarm's or a signal's name
MAX_NAMES = 1000  # alarms, or signals, in one status
MAX_MESSAGE = 500  # characters of a raised exception's message kept in the item's reason


class ControlSystemError(Exception):
    """The system under test failed: it broke this contract, raised, or its process died.
    str() is the item's reason, worded the same whichever link the system is behind."""


class ContractError(ControlSystemError, ValueError):
    """The system returned what the contract does not allow ("control system sent ...")."""


def passes_through(exc: BaseException) -> bool:
    """An exception that is not the system's failure but the user's interruption: Ctrl-C
    goes to the runner. Everything else a system raises (SystemExit included) is its ERROR."""
    return isinstance(exc, KeyboardInterrupt)


def _bounded_str(value: object, limit: int) -> str:
    try:
        text = str(value)
    except Exception:  # a hostile __str__
        return "<unprintable>"
    return text if len(text) <= limit else text[:limit] + "..."


def raised_text(exc: BaseException, during: str = "") -> str:
    """'control system raised ValueError: ...' ('control system reset() raised ...')."""
    what = f"control system {during} raised" if during else "control system raised"
    return f"{what} {type(exc).__name__}: {_bounded_str(exc, MAX_MESSAGE)}"


def _show(value: object) -> str:
    """A value as the messages name it: its repr, bounded, and its type unless None."""
    try:
        shown = repr(value)
    except Exception:
        shown = "<unprintable>"
    shown = shown if len(shown) <= 60 else shown[:57] + "..."
    return shown if value is None else f"{shown} ({type(value).__name__})"


def _real(value: object) -> float | None:
    """value as a float if it is a real number (not a bool: True is no thrust), else None.
    numpy's numbers count; text never does, however numeric it looks."""
    if type(value) is float:
        return value
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        try:
            return float(value)
        except (OverflowError, ValueError, TypeError):
            return math.inf  # an integer beyond float range: not a finite number
    return None


def _not_finite(value: object, status: bool = True) -> str:
    if isinstance(value, numbers.Integral):
        return "a number too large for a float"
    return "not a finite number" + (" (NaN or None says 'not available')" if status else "")


def checked_commands(commands: object, ids: Collection[str]) -> dict[str, float]:
    """The thruster commands as {id: float}, or a ContractError. `ids`: the vessel's
    thruster ids in their order (a list, or a dict for a faster lookup).

    A dict whose keys are thruster ids of the vessel (text, as ThrusterInfo.id) and whose
    values are finite real numbers; a thruster left out gets no command (0). Values beyond
    [-1, 1] are allowed here: the thruster saturates them."""
    if not isinstance(commands, dict):
        raise ContractError(
            f"control system sent thruster_commands {_show(commands)}, "
            "not a dict of thruster id -> number"
        )
    unknown = [tid for tid in commands if tid not in ids]
    if unknown:
        names = ", ".join(repr(t) for t in unknown[:8]) + (", ..." if len(unknown) > 8 else "")
        known = ", ".join(repr(t) for t in ids)
        text = "" if all(isinstance(t, str) for t in unknown) else "; ids are text"
        raise ContractError(
            f"control system sent commands for unknown thrusters {names} "
            f"(the vessel's thrusters are {known}{text})"
        )
    checked: dict[str, float] = {}
    for tid, value in commands.items():
        v = _real(value)
        if v is None:
            raise ContractError(
                f"control system sent thruster {tid!r} command {_show(value)}, not a number"
            )
        if not math.isfinite(v):
            raise ContractError(
                f"control system sent thruster {tid!r} command {_show(value)}, "
                f"{_not_finite(value, status=False)}"
            )
        checked[tid] = v
    return checked


def _vector(value: object, name: str) -> np.ndarray:
    """Six numbers; NaN or None is 'not available' (NaN), infinity is refused."""
    if isinstance(value, np.ndarray) and value.dtype.kind in "fiu" and value.shape == (6,):
        vector = value.astype(float)  # a copy: the system may reuse its array
    elif (isinstance(value, list | tuple) and len(value) == 6) or (
        isinstance(value, np.ndarray) and value.shape == (6,)
    ):
        vector = np.empty(6)
        for i, item in enumerate(value):
            v = math.nan if item is None else _real(item)
            if v is None:
                raise ContractError(
                    f"control system sent status.{name}[{i}] {_show(item)}, not a number"
                )
            vector[i] = v
    else:
        raise ContractError(f"control system sent status.{name} {_show(value)}, not 6 numbers")
    if any(map(math.isinf, vector.tolist())):
        i = int(np.flatnonzero(np.isinf(vector))[0])
        raise ContractError(
            f"control system sent status.{name}[{i}] {_show(float(vector[i]))}, "
            f"{_not_finite(float(vector[i]))}"
        )
    return vector


_STR, _BOOL, _FLOAT = {str}, {bool, np.bool_}, {float}


def _names(value: object, name: str) -> dict[Any, Any]:
    if not isinstance(value, dict):
        raise ContractError(f"control system sent status.{name} {_show(value)}, not a dict")
    if len(value) > MAX_NAMES:
        raise ContractError(
            f"control system sent {len(value)} status.{name}, more than {MAX_NAMES}"
        )
    if set(map(type, value)) <= _STR and max(map(len, value), default=0) <= MAX_TEXT:
        return value  # the common case, in one sweep (C loops: a status is checked each step)
    for key in value:
        if not isinstance(key, str) or len(key) > MAX_TEXT:
            raise ContractError(
                f"control system sent a status.{name} name {_show(key)}, "
                f"not text of at most {MAX_TEXT} characters"
            )
    return value


def _alarms(value: object) -> dict[str, bool]:
    alarms = _names(value, "alarms")
    if set(map(type, alarms.values())) <= _BOOL:
        return dict(alarms)  # (numpy's bools as they are: they log and encode as bools)
    for key, active in alarms.items():
        if type(active) is not bool and not isinstance(active, np.bool_):
            raise ContractError(
                f"control system sent status.alarms[{key!r}] {_show(active)}, not True or False"
            )
    return {key: bool(active) for key, active in alarms.items()}


def _signals(value: object) -> dict[str, float]:
    signals = _names(value, "signals")
    values = list(signals.values())
    if set(map(type, values)) <= _FLOAT and not any(map(math.isinf, values)):
        return dict(signals)  # the common case, in one sweep
    checked: dict[str, float] = {}
    for key, item in signals.items():
        v = math.nan if item is None else _real(item)
        if v is None:
            raise ContractError(
                f"control system sent status.signals[{key!r}] {_show(item)}, not a number"
            )
        if math.isinf(v):
            raise ContractError(
                f"control system sent status.signals[{key!r}] {_show(item)}, {_not_finite(item)}"
            )
        checked[key] = v
    return checked


class _CheckedStatus(ControlStatus):
    """A status these checks made (a copy: the system's own objects are not kept). The bench
    does not mutate it, so passing it again through checked_status costs nothing."""


def checked_status(status: object) -> ControlStatus:
    """The status with numbers as floats (NaN where 'not available'), or a ContractError.

    mode: text; eta_hat, nu_hat: six numbers each; alarms: name -> True/False; signals:
    name -> number. A number may be NaN or None ('not available', logged as undefined);
    infinity, text, bools as numbers and other types are refused."""
    if type(status) is _CheckedStatus:
        return status
    if not isinstance(status, ControlStatus):
        raise ContractError(f"control system sent status {_show(status)}, not a ControlStatus")
    mode = status.mode
    if not isinstance(mode, str) or len(mode) > MAX_TEXT:
        raise ContractError(
            f"control system sent status.mode {_show(mode)}, "
            f"not text of at most {MAX_TEXT} characters"
        )
    return _CheckedStatus(
        mode=mode,
        eta_hat=_vector(status.eta_hat, "eta_hat"),
        nu_hat=_vector(status.nu_hat, "nu_hat"),
        alarms=_alarms(status.alarms),
        signals=_signals(status.signals),
    )


def checked_output(out: object, ids: Collection[str]) -> ControlOutput:
    """What step() returned, checked: its commands first, then its status."""
    if not isinstance(out, ControlOutput):
        raise ContractError(f"control system sent {_show(out)} from step(), not ControlOutput")
    return ControlOutput(checked_commands(out.thruster_commands, ids), checked_status(out.status))
