"""What a test case's vehicle has and can do, read from its fixtures before the case runs.

A case's preconditions (`requires:`, hilbench.scenario.requires), its fixture-drawn matrix
(`matrix: {thruster: {from: thrusters, where: {axis: horizontal}}}`, hilbench.scenario.matrix)
and its capability placeholders (`${vessel.max_speed.surge}`) all read one `VehicleFacts`:
the vessel fixture (with the case's overrides), its propulsion and its sensor pack, resolved
as the simulator resolves them (hilbench.project). It is computed only for a case that
uses one of the three, so a case that names no vehicle property loads as before.

Capabilities are computed from the fixture's own numbers, never from a run:

- bollard thrust of thruster i, forward and reverse: T = rho D^4 K_T n_max^2 (thesis 3.2.2;
  the thruster model's stage 5 at J = 0, docs/thrusters.md);
- the vessel's bollard force in a DOF (surge, sway, heave): the largest force the thrusters
  can make in it while the other horizontal force, heave (or the horizontal forces for heave)
  and the yaw moment stay zero, a linear programme over the thrusts
  (tau = T(alpha) f, Fossen 2011 eq. 11.5; -T_rev <= f_i <= T_fwd); roll and pitch are left
  free, the hydrostatic restoring holds them;
- the steady speed through the water at that force, from the quadratic damping balance
  F = d_L u + d_NL u^2 (the vessel's D_L and D_NL diagonals, thesis eq. 3.10-3.11): it is
  both the vessel's top speed in that DOF and the strongest current it can hold in it
  (station keeping in a current U needs the damping force at relative speed U).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

DOFS = ("surge", "sway", "heave")
VEHICLE_PREFIX = "vessel."
GROUPS = ("horizontal", "vertical", "all")
VEHICLE_PLACEHOLDERS = (
    "vessel.name",
    "vessel.length",
    *(f"vessel.bollard.{d}" for d in DOFS),
    *(f"vessel.max_speed.{d}" for d in DOFS),
    *(f"vessel.thrusters.{g}" for g in GROUPS),
    *(f"vessel.max_abs_cmd.{g}" for g in GROUPS),
    *(f"vessel.total_abs_thrust.{g}" for g in GROUPS),
    *(f"vessel.any_thruster_alarm.{g}" for g in GROUPS),
)
HORIZONTAL_TOLERANCE = 0.05  # |d_z| below this: a horizontal thruster; above 1 - this: vertical


class VehicleError(ValueError):
    """The case's vehicle cannot be read (an unknown fixture, a bad override): the text says
    what and where, for a problem at the case's `vessel:` or `sensors:`."""


@dataclass(frozen=True)
class ThrusterFacts:
    id: str
    name: str
    axis: str  # horizontal, vertical or oblique
    bollard_forward: float  # N
    bollard_reverse: float  # N


@dataclass(frozen=True)
class SensorFacts:
    name: str
    kind: str
    max_altitude: float | None = None  # m, a DVL's bottom-lock range
    z: float = 0.0  # m, mounting below the body origin


@dataclass(frozen=True)
class VehicleFacts:
    vessel: str  # the vessel fixture's `name:`
    fixture: str  # as the case names it
    sensor_pack: str
    propulsion: str
    thrusters: tuple[ThrusterFacts, ...]
    sensors: tuple[SensorFacts, ...]
    bollard: dict[str, float] = field(default_factory=dict)  # N per DOF
    max_speed: dict[str, float] = field(default_factory=dict)  # m/s per DOF
    length: float = 0.0  # m
    redundant: bool = False  # the horizontal layout survives any single thruster loss

    def sensor_kinds(self) -> list[str]:
        return list(dict.fromkeys(s.kind for s in self.sensors))

    def placeholder_values(self) -> dict[str, str | float]:
        """`${vessel.…}` values a test case may write (docs/vehicles.md): numbers (N, m/s,
        m) rounded to four figures, and expression fragments over the thrusters."""
        values: dict[str, str | float] = {"vessel.name": self.vessel, "vessel.length": self.length}
        for dof in DOFS:
            values[f"vessel.bollard.{dof}"] = _rounded(self.bollard.get(dof, 0.0))
            values[f"vessel.max_speed.{dof}"] = _rounded(self.max_speed.get(dof, 0.0))
        # expression fragments over the vessel's own thrusters, for a criterion about "every
        # thruster" or "any horizontal one" (the thruster log columns, docs/signals.md)
        for group in GROUPS:
            ids = [t.id for t in self.thrusters if group == "all" or t.axis == group]
            values[f"vessel.thrusters.{group}"] = ", ".join(ids)
            commands = [f"abs(cmd.thruster.{i})" for i in ids] or ["0"]
            values[f"vessel.max_abs_cmd.{group}"] = (
                f"max({', '.join(commands)})" if len(commands) > 1 else commands[0]
            )
            thrusts = " + ".join(f"abs(thruster.{i}.thrust)" for i in ids) or "0"
            values[f"vessel.total_abs_thrust.{group}"] = f"({thrusts})"
            alarms = " or ".join(f"cs.alarm.thruster_failure_{i}" for i in ids) or "0"
            values[f"vessel.any_thruster_alarm.{group}"] = f"({alarms})"
        return values


def _rounded(x: float) -> float:
    """Four significant figures: the number a reader finds in the record's criterion text."""
    return float(f"{x:.4g}")


def thruster_axis(direction: tuple[float, float, float]) -> str:
    d = np.asarray(direction, dtype=float)
    dz = abs(d[2]) / float(np.linalg.norm(d))
    if dz < HORIZONTAL_TOLERANCE:
        return "horizontal"
    if dz > 1 - HORIZONTAL_TOLERANCE:
        return "vertical"
    return "oblique"


def bollard_thrust(diameter: float, K_T: float, n_max: float, rho: float) -> float:
    """T = rho D^4 K_T n^2 at n = n_max, J = 0 (thesis 3.2.2; Fossen 2011 eq. 9.3)."""
    return rho * diameter**4 * K_T * n_max**2


def bollard_force(T: np.ndarray, f_max: np.ndarray, f_min: np.ndarray, dof: int) -> float:
    """The largest force in `dof` (0 surge, 1 sway, 2 heave) with the other translations and
    the yaw moment held at zero: max tau_dof s.t. tau_k = 0, f_min <= f <= f_max (tau = T f)."""
    from scipy.optimize import linprog

    held = [k for k in (0, 1, 2, 5) if k != dof]
    result = linprog(
        -T[dof],
        A_eq=T[held],
        b_eq=np.zeros(len(held)),
        bounds=list(zip(f_min, f_max, strict=True)),
        method="highs",
    )
    return float(-result.fun) if result.status == 0 else 0.0


def horizontally_redundant(T: np.ndarray, axes: list[str]) -> bool:
    """Whether the horizontal thrusters still span surge, sway and yaw (rank 3 in the rows
    X, Y, N of T(alpha)) after the loss of any one of them: then a single failure need not
    cost position (REQ-THR-REDUNDANT), else it costs a horizontal DOF (REQ-THR-DRIFT)."""
    horizontal = [i for i, a in enumerate(axes) if a == "horizontal"]
    rows = T[[0, 1, 5]]
    for lost in horizontal:
        kept = [i for i in horizontal if i != lost]
        if not kept or np.linalg.matrix_rank(rows[:, kept], tol=1e-6) < 3:
            return False
    return bool(horizontal)


def steady_speed(force: float, d_l: float, d_nl: float) -> float:
    """u with d_L u + d_NL u^2 = F (u >= 0): the root of the damping balance."""
    if force <= 0:
        return 0.0
    if d_nl <= 0:
        return force / d_l if d_l > 0 else math.inf
    return (-d_l + math.sqrt(d_l * d_l + 4 * d_nl * force)) / (2 * d_nl)


@dataclass(frozen=True)
class VehicleRef:
    """How a case names its vehicle: the fixtures, the files they are written in, overrides."""

    vessel: str
    vessel_written_in: str | None
    vessel_overrides: str  # JSON, hashable for the cache
    sensors: str | None
    sensors_written_in: str | None
    sensor_overrides: str
    case_file: str | None


def vehicle_ref(
    data: dict[str, Any], place: Callable[[tuple[str, ...]], str], case_file: str | None
) -> VehicleRef:
    """The vehicle a case's (merged) data names; `place(loc)` is the file loc is written in."""
    vessel = data.get("vessel")
    v = {"fixture": vessel} if isinstance(vessel, str) else vessel
    if not isinstance(v, dict) or not isinstance(v.get("fixture"), str):
        raise VehicleError("the case names no vessel fixture (vessel: name)")
    sensors = data.get("sensors")
    s = {"fixture": sensors} if isinstance(sensors, str) else sensors or {}
    if not isinstance(s, dict):
        raise VehicleError("sensors: expected a fixture name or {fixture, overrides}")
    fixture = s.get("fixture")
    return VehicleRef(
        vessel=v["fixture"],
        vessel_written_in=place(("vessel",)) or None,
        vessel_overrides=json.dumps(v.get("overrides") or {}, sort_keys=True, default=str),
        sensors=fixture if isinstance(fixture, str) else None,
        sensors_written_in=place(("sensors",)) or None,
        sensor_overrides=json.dumps(s.get("overrides") or {}, sort_keys=True, default=str),
        case_file=case_file or None,
    )


@lru_cache(maxsize=64)
def vehicle_facts(ref: VehicleRef) -> VehicleFacts:
    """The vehicle's facts (cached: a program names a handful of vehicles)."""
    from hilbench.frames import RHO_SEAWATER
    from hilbench.project import FixtureError, resolve_fixture
    from hilbench.sensors.config import load_sensor_suite
    from hilbench.vessel.params import load_vessel
    from hilbench.vessel.thrusters import load_propulsion, thrust_configuration
    from hilbench.yamlload import InputError

    try:
        vessel_file = resolve_fixture(
            "vessel", ref.vessel, case_file=ref.case_file, written_in=ref.vessel_written_in
        )
        overrides = json.loads(ref.vessel_overrides)
        vessel = load_vessel(vessel_file, overrides or None)
        prop_ref = vessel.propulsion
        prop_file = resolve_fixture(
            "propulsion",
            prop_ref,
            case_file=ref.case_file,
            written_in=ref.vessel_written_in if "propulsion" in overrides else vessel_file,
        )
        propulsion = load_propulsion(prop_file)
        if ref.sensors:
            sensor_file = resolve_fixture(
                "sensors", ref.sensors, case_file=ref.case_file, written_in=ref.sensors_written_in
            )
        else:
            sensor_file = resolve_fixture(
                "sensors", vessel.sensors, case_file=ref.case_file, written_in=vessel_file
            )
        sensor_overrides = json.loads(ref.sensor_overrides)
        suite = load_sensor_suite(
            sensor_file, {"sensors": sensor_overrides} if sensor_overrides else None
        )
    except FixtureError as exc:
        raise VehicleError(str(exc)) from None
    except InputError as exc:
        raise VehicleError("; ".join(str(p) for p in exc.problems)) from None

    thrusters = tuple(
        ThrusterFacts(
            id=t.id,
            name=t.name,
            axis=thruster_axis(t.direction),
            bollard_forward=bollard_thrust(t.diameter, t.K_T_forward, t.max_speed, RHO_SEAWATER),
            bollard_reverse=bollard_thrust(t.diameter, t.K_T_reverse, t.max_speed, RHO_SEAWATER),
        )
        for t in propulsion.thrusters
    )
    T = thrust_configuration(list(propulsion.thrusters))
    f_max = np.array([t.bollard_forward for t in thrusters])
    f_min = -np.array([t.bollard_reverse for t in thrusters])
    D_L = vessel.D_L_matrix()
    D_NL = vessel.D_NL_coefficients()
    bollard = {dof: bollard_force(T, f_max, f_min, k) for k, dof in enumerate(DOFS)}
    max_speed = {
        dof: steady_speed(bollard[dof], float(D_L[k, k]), float(D_NL[k]))
        for k, dof in enumerate(DOFS)
    }
    sensors = tuple(
        SensorFacts(
            name=s.name,
            kind=s.kind,
            max_altitude=getattr(s, "max_altitude", None),
            z=float(getattr(s, "position", (0.0, 0.0, 0.0))[2]),
        )
        for s in suite.sensors
    )
    return VehicleFacts(
        vessel=vessel.name,
        fixture=ref.vessel,
        sensor_pack=Path(sensor_file).stem,
        propulsion=Path(prop_file).stem,
        thrusters=thrusters,
        sensors=sensors,
        bollard=bollard,
        max_speed=max_speed,
        length=float(vessel.dimensions.length) if vessel.dimensions else 0.0,
        redundant=horizontally_redundant(T, [t.axis for t in thrusters]),
    )
