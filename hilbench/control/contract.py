"""The contract every control system under test meets (in-process; the wire links serve it too).

Small and stable, like Gymnasium's reset/step:

    cs.reset(config)            once, before the first step
    out = cs.step(inp)          every control period

The control system sees only what a real one would: its configuration (a *nominal* vessel
model, the thruster layout, sensor mountings, rates), the sensor messages that arrived since
the last call, and operator commands. It never sees the simulator's truth. Everything it
returns is logged under `cs.*`.
"""

from __future__ import annotations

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
