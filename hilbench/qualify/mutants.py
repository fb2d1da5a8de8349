"""The mutant library: small, realistic bugs of control software that reach sea trials.

Each mutant is the reference DP system with one thing wrong, made by configuration (a
switch of ReferenceDPConfig turned the wrong way) or by a subclass that overrides one
method. None is a copy of the reference system. Every mutant is also a class in this module
(`hilbench.qualify.mutants:<class_name>`), so a separate-process control system started over
the SIL link can be the mutant too.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    OperatorCommand,
    ThrusterInfo,
)
from hilbench.control.reference import ReferenceDP
from hilbench.sensors.messages import DepthReading, DvlReading, HipapFix


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in over.items():
        both = isinstance(value, dict) and isinstance(out.get(key), dict)
        out[key] = _merge(out[key], value) if both else value
    return out


class ConfiguredMutant(ReferenceDP):
    """The reference system with configuration overrides merged over the test case's."""

    overrides: ClassVar[dict[str, Any]] = {}

    def reset(self, config: ControlConfig) -> None:
        params = dict(config.parameters)
        if "reference_dp" in params:
            params["reference_dp"] = _merge(dict(params["reference_dp"]), self.overrides)
        else:
            params = _merge(params, self.overrides)
        super().reset(dataclasses.replace(config, parameters=params))


# --- mutants that need code, one overridden method each ----------------------------------
class GainSignError(ReferenceDP):
    """The surge position gain entered with the wrong sign."""

    def build_blocks(self) -> None:
        super().build_blocks()
        gains = self.controller.gains
        Kp = np.array(gains.Kp, dtype=float)
        Kp[0] = -Kp[0]
        self.controller.gains = dataclasses.replace(gains, Kp=Kp)


class DegreesForRadians(ReferenceDP):
    """Heading setpoints taken as degrees although the contract gives radians."""

    def handle_command(self, cmd: OperatorCommand, t: float) -> None:
        if cmd.kind == "setpoint" and "heading" in cmd.payload:
            payload = dict(cmd.payload)
            payload["heading"] = math.radians(float(payload["heading"]))
            cmd = OperatorCommand(cmd.kind, payload)
        super().handle_command(cmd, t)


class SwappedNorthEast(ReferenceDP):
    """HiPAP north and east swapped when the string is parsed."""

    def fuse_hipap(self, m: HipapFix, mount: Any) -> None:
        swapped = dataclasses.replace(
            m, north=m.east, east=m.north, north_rel=m.east_rel, east_rel=m.north_rel
        )
        super().fuse_hipap(swapped, mount)


class WrongThrusterInAllocation(ReferenceDP):
    """The two aft thrusters' positions swapped in the allocation's configuration."""

    def reset(self, config: ControlConfig) -> None:
        thrusters = list(config.thrusters)
        horizontal = [i for i, th in enumerate(thrusters) if abs(th.direction[2]) < 0.5]
        if len(horizontal) >= 2:
            i, j = horizontal[-2], horizontal[-1]
            a, b = thrusters[i], thrusters[j]
            thrusters[i] = ThrusterInfo(
                a.id, b.position, b.direction, a.max_thrust_forward, a.max_thrust_reverse
            )
            thrusters[j] = ThrusterInfo(
                b.id, a.position, a.direction, b.max_thrust_forward, b.max_thrust_reverse
            )
        super().reset(dataclasses.replace(config, thrusters=tuple(thrusters)))


class DvlSwayInverted(ReferenceDP):
    """The DVL's sway axis read with the wrong sign (starboard taken as port)."""

    def fuse_dvl(self, m: DvlReading, mount: Any) -> None:
        super().fuse_dvl(dataclasses.replace(m, v_b=-m.v_b, v_w=-m.v_w), mount)


class DepthInFeetAsMetres(ReferenceDP):
    """A pressure gauge configured for feet, read as metres."""

    def fuse_depth(self, m: DepthReading, mount: Any) -> None:
        super().fuse_depth(dataclasses.replace(m, depth=m.depth / 0.3048), mount)


class StaleOutput(ReferenceDP):
    """Thruster commands computed but the previous period's sent (an off-by-one buffer)."""

    def step_commands(self, inp: ControlInput) -> dict[str, float]:
        commands = super().step_commands(inp)
        previous = getattr(self, "_previous", None)
        self._previous = dict(commands)
        return previous if previous is not None else commands


class HipapLatencyIgnored(ReferenceDP):
    """HiPAP fixes fused as if measured when they arrived: the acoustic and processing
    delay ignored, so at speed the fix is taken for a position the vehicle has left."""

    def fuse_hipap(self, m: HipapFix, mount: Any) -> None:
        super().fuse_hipap(dataclasses.replace(m, t=m.t_arrival), mount)


class AlarmSelfClearing(ReferenceDP):
    """A thruster-failure alarm that clears itself 2 s after it rose (an auto-acknowledge
    wired to the alarm's state), although the thruster is still failed."""

    def update_alarms(self, t: float, commands: dict[str, float]) -> None:
        super().update_alarms(t, commands)
        board = self.alarms
        cleared: set[str] = self.__dict__.setdefault("_auto_cleared", set())
        for name, on in board.active.items():
            if not name.startswith("thruster_failure_"):
                continue
            if on and name not in cleared and t - board.raised_at.get(name, t) > 2.0:
                cleared.add(name)
            if name in cleared:
                board.active[name] = False


class AlarmNeverClears(ReferenceDP):
    """Sensor-loss alarms latched: once raised they stay on after the sensor is back (a
    latch meant for the operator's acknowledge, left set)."""

    def update_alarms(self, t: float, commands: dict[str, float]) -> None:
        latched: set[str] = self.__dict__.setdefault("_latched", set())
        super().update_alarms(t, commands)
        board = self.alarms
        for name, on in board.active.items():
            if on and (name == "hipap_lost" or name.startswith("sensor_lost_")):
                latched.add(name)
        for name in latched:
            board.active[name] = True


class ModeNeverDegrades(ReferenceDP):
    """The alarms are raised but the mode never changes: with the position reference and
    velocity aiding gone the system goes on claiming full DP."""

    def update_mode(self, t: float) -> None:
        super().update_mode(t)
        if self.mode in ("dp_degraded", "heading_depth_hold"):
            self.mode = "dp"
        elif self.mode == "path_degraded":
            self.mode = "path"


@dataclass(frozen=True)
class Mutant:
    id: str
    description: str
    cls: type[ReferenceDP]

    @property
    def class_path(self) -> str:
        return f"{__name__}:{self.cls.__name__}"

    def build(self) -> ReferenceDP:
        return self.cls()


def _configured(name: str, overrides: dict[str, Any]) -> type[ReferenceDP]:
    cls = type(name, (ConfiguredMutant,), {"overrides": overrides, "__module__": __name__})
    globals()[name] = cls
    return cls


_CONFIGURED: list[tuple[str, str, dict[str, Any]]] = [
    (
        "wild-point-filter-off",
        "HiPAP wild-point rejection disabled",
        {"signal": {"wild_point_gate": None}},
    ),
    (
        "sensor-timeout-never",
        "sensor timeouts never fire",
        {"signal": {"timeout_detection": False}},
    ),
    (
        "freeze-detection-off",
        "frozen sensors not detected",
        {"signal": {"freeze_detection": False}},
    ),
    (
        "observer-trusts-frozen",
        "a sensor flagged frozen is still fused",
        {"observer": {"reject_frozen": False}},
    ),
    (
        "stale-dvl-mounting",
        "DVL mounting angle and lever arm not corrected",
        {"signal": {"dvl_mounting_correction": False}},
    ),
    (
        "hipap-lever-arm-ignored",
        "HiPAP transponder lever arm not corrected",
        {"signal": {"hipap_lever_arm_correction": False}},
    ),
    (
        "heading-unwrap-off",
        "compass turns ignored: heading jumps at 0/360 deg",
        {"signal": {"unwrap_heading": False}},
    ),
    (
        "heading-error-not-wrapped",
        "heading differences (setpoint, error) not wrapped to [-180, 180) deg",
        {"controller": {"wrap_heading_error": False}},
    ),
    (
        "no-bias-estimation",
        "observer without force-bias states",
        {"observer": {"bias_estimation": False}},
    ),
    ("no-anti-windup", "integrator winds up in saturation", {"controller": {"anti_windup": False}}),
    (
        "no-buoyancy-feedforward",
        "net buoyancy not fed forward in heave",
        {"controller": {"buoyancy_feedforward": False}},
    ),
    (
        "integrator-not-reset",
        "integrator not reset on a mode change",
        {"controller": {"reset_integrator_on_mode_change": False}},
    ),
    (
        "control-period-assumed",
        "control period assumed instead of measured",
        {"controller": {"use_measured_period": False}},
    ),
    (
        "reallocation-not-triggered",
        "a failed thruster is not removed from the allocation",
        {"allocation": {"reallocate_on_failure": False}},
    ),
    (
        "thruster-failure-undetected",
        "no detection of a thruster that gives no thrust",
        {"alarms": {"failure_detection": False}},
    ),
    (
        "wrong-command-law",
        "thrust assumed linear in a shaft-speed command",
        {"allocation": {"command_law": "linear"}},
    ),
    (
        "hipap-timeout-too-long",
        "HiPAP declared lost only after 100 sample periods",
        {"signal": {"timeout_periods": 100.0}},
    ),
    (
        "position-alarm-never",
        "position error alarm threshold of 1 km",
        {"alarms": {"position_error": 1000.0}},
    ),
    (
        "reference-model-too-fast",
        "reference model five times faster than tuned",
        {"guidance": {"omega": (1.25, 1.25, 1.25, 1.5)}},
    ),
    (
        "no-damping-feedforward",
        "nominal damping not fed forward",
        {"controller": {"damping_feedforward": False}},
    ),
]

_CODED: list[tuple[str, str, type[ReferenceDP]]] = [
    ("gain-sign-error", "surge position gain with the wrong sign", GainSignError),
    ("degrees-for-radians", "heading setpoint read as degrees", DegreesForRadians),
    ("swapped-north-east", "HiPAP north and east swapped", SwappedNorthEast),
    (
        "wrong-thruster-in-allocation",
        "two aft thrusters swapped in the allocation",
        WrongThrusterInAllocation,
    ),
    ("dvl-sway-inverted", "DVL sway read with the wrong sign", DvlSwayInverted),
    ("depth-in-feet", "pressure gauge in feet read as metres", DepthInFeetAsMetres),
    ("stale-output", "the previous period's thruster commands sent", StaleOutput),
    ("hipap-latency-ignored", "HiPAP fixes fused at their arrival time", HipapLatencyIgnored),
    (
        "alarm-self-clearing",
        "a thruster-failure alarm clears itself 2 s after it rose",
        AlarmSelfClearing,
    ),
    ("alarm-never-clears", "sensor-loss alarms stay on after the sensor is back", AlarmNeverClears),
    ("mode-never-degrades", "alarms raised but the mode never degraded", ModeNeverDegrades),
]


def _class_name(mutant_id: str) -> str:
    return "Mutant_" + mutant_id.replace("-", "_")


MUTANTS: tuple[Mutant, ...] = (
    *(Mutant(i, d, _configured(_class_name(i), o)) for i, d, o in _CONFIGURED),
    *(Mutant(i, d, c) for i, d, c in _CODED),
)

_BY_ID: dict[str, Mutant] = {m.id: m for m in MUTANTS}


def mutant_by_id(mutant_id: str) -> Mutant:
    try:
        return _BY_ID[mutant_id]
    except KeyError:
        known = ", ".join(sorted(_BY_ID))
        raise KeyError(f"unknown mutant {mutant_id!r}; known: {known}") from None


Factory = Callable[[], ReferenceDP]
