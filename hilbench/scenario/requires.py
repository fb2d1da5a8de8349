"""`requires:`: what a test case needs of its vehicle, checked against the fixtures.

    requires:
      sensors: [hipap, dvl]            # kinds the sensor pack must hold
      thrusters: {horizontal: 3}       # at least this many, by axis
      dvl_bottom_lock: true            # a DVL that reaches the seabed from the start depth
      vessel: [sf30k-berg]             # only on these vessels (the fixture's `name:`)
      because: the layout is the SF 30k's (thesis 5.3)

On a vehicle that lacks something the item is SKIPPED with the reason (`needs a HiPAP;
sensor pack bluerov2 has: pressure, imu, dvl`), recorded, shown and reported as a skip,
never a failure: the case does not apply to that vehicle (docs/vehicles.md).
"""

from __future__ import annotations

import fnmatch
from typing import Literal

from pydantic import Field

from hilbench.scenario.base import PlainText, Strict
from hilbench.scenario.vehicle import VehicleFacts

SENSOR_KINDS = ("hipap", "gps", "pressure", "imu", "dvl")
SENSOR_TITLES = {
    "hipap": "a HiPAP",
    "gps": "a ship GPS",
    "pressure": "a pressure gauge",
    "imu": "an IMU/compass",
    "dvl": "a DVL",
}
AXES = ("horizontal", "vertical")


class DrawnWhere(Strict):
    axis: Literal["horizontal", "vertical", "oblique"] | None = Field(
        None, description="thrusters: by the axis of their direction"
    )
    kind: Literal[SENSOR_KINDS] | None = Field(  # type: ignore[valid-type]
        None, description="sensors: by kind"
    )


class DrawnValues(Strict):
    """A matrix parameter drawn from the vehicle (hilbench.scenario.matrix): one item per
    thruster id or sensor name that matches `where`, sorted by value."""

    from_: Literal["thrusters", "sensors"] = Field(alias="from", description="what to draw")
    where: DrawnWhere = Field(
        default_factory=lambda: DrawnWhere.model_validate({}), description="which of them"
    )


class ThrusterCount(Strict):
    horizontal: int = Field(0, ge=0, le=64, description="at least this many horizontal thrusters")
    vertical: int = Field(0, ge=0, le=64, description="at least this many vertical thrusters")
    redundant: bool | None = Field(
        None,
        description="true: the horizontal thrusters still span surge, sway and yaw after "
        "any single loss; false: they do not (a loss costs a DOF); none: either",
    )


class Requires(Strict):
    """Preconditions on the vehicle; an unmet one makes the item SKIPPED with its reason."""

    sensors: list[Literal[SENSOR_KINDS]] = Field(  # type: ignore[valid-type]
        default_factory=list,
        description="sensor kinds the sensor pack must hold: " + ", ".join(SENSOR_KINDS),
    )
    thrusters: ThrusterCount = Field(
        default_factory=lambda: ThrusterCount.model_validate({}),
        description="at least so many thrusters by axis (a thruster is horizontal when its "
        "direction has no vertical part, vertical when it has only one)",
    )
    dvl_bottom_lock: bool | None = Field(
        None,
        description="true: a DVL whose bottom-lock range reaches the seabed from the initial "
        "depth; false: a DVL that does not (a case about water track only); none: either",
    )
    vessel: list[PlainText] = Field(
        default_factory=list,
        description="only on these vessels (their fixtures' name:, * matches any text: "
        "minerva-*); for a case about one vehicle, with the reason in `because`",
    )
    not_vessel: list[PlainText] = Field(
        default_factory=list,
        description="not on these vessels (patterns as for vessel): where no known-good "
        "system passes the case on that vehicle, its verdict would say nothing about the "
        "system under test; the reason in `because`",
    )
    because: PlainText = Field("", description="why; shown with a skip")

    @property
    def given(self) -> bool:
        return bool(
            self.sensors
            or self.thrusters.horizontal
            or self.thrusters.vertical
            or self.thrusters.redundant is not None
            or self.dvl_bottom_lock is not None
            or self.vessel
            or self.not_vessel
        )


def unmet(req: Requires, facts: VehicleFacts, seabed: float, depth: float) -> str:
    """The reason the vehicle does not meet `req` ("" when it does). seabed, depth: m, the
    case's seabed depth and initial depth (for the bottom-lock check)."""
    reasons: list[str] = []
    if req.vessel and not _vessel_matches(req, facts):
        why = f" ({req.because})" if req.because else ""
        reasons.append(f"written for vessel {' or '.join(req.vessel)}{why}; this is {facts.vessel}")
    excluded = _vessel_excluded(req, facts)
    if excluded:
        why = f" ({req.because})" if req.because else ""
        reasons.append(f"not qualified on vessel {facts.vessel}{why}")
    kinds = facts.sensor_kinds()
    missing = [k for k in req.sensors if k not in kinds]
    if missing:
        has = ", ".join(kinds) if kinds else "no sensors"
        needs = " and ".join(SENSOR_TITLES[k] for k in missing)
        reasons.append(f"needs {needs}; sensor pack {facts.sensor_pack} has: {has}")
    for axis in AXES:
        need = getattr(req.thrusters, axis)
        ids = [t.id for t in facts.thrusters if t.axis == axis]
        if len(ids) < need:
            has = f"{len(ids)} ({', '.join(ids)})" if ids else "none"
            reasons.append(
                f"needs {need} {axis} thrusters; propulsion {facts.propulsion} has {has}"
            )
    redundant = req.thrusters.redundant
    if redundant is not None and redundant != facts.redundant:
        need = (
            "that keeps surge, sway and yaw after any single thruster loss"
            if redundant
            else "that a single thruster loss leaves short of surge, sway or yaw"
        )
        has = "is" if facts.redundant else "is not"
        reasons.append(
            f"needs a horizontal layout {need}; propulsion {facts.propulsion} {has} redundant"
        )
    if req.dvl_bottom_lock is not None and "dvl" not in missing:
        reasons += _bottom_lock(facts, seabed, depth, req.dvl_bottom_lock)
    if not reasons:
        return ""
    text = "; ".join(reasons)
    said = excluded or (req.vessel and not _vessel_matches(req, facts))
    if req.because and not said:
        text += f" ({req.because})"
    return text


def _vessel_excluded(req: Requires, facts: VehicleFacts) -> bool:
    return any(fnmatch.fnmatchcase(facts.vessel, pattern) for pattern in req.not_vessel)


def _vessel_matches(req: Requires, facts: VehicleFacts) -> bool:
    return any(fnmatch.fnmatchcase(facts.vessel, pattern) for pattern in req.vessel)


def _bottom_lock(facts: VehicleFacts, seabed: float, depth: float, lock: bool) -> list[str]:
    dvls = [s for s in facts.sensors if s.kind == "dvl"]
    if not dvls:
        return [f"needs a DVL; sensor pack {facts.sensor_pack} has none"]
    # the DVL's height above the seabed at the start, against its bottom-lock range
    locks = [s.max_altitude is None or seabed - depth - s.z <= s.max_altitude for s in dvls]
    if any(locks) == lock:
        return []
    ranges = ", ".join(f"{s.max_altitude:g} m" for s in dvls if s.max_altitude is not None)
    what = "with bottom lock" if lock else "without bottom lock (water track only)"
    return [
        f"needs a DVL {what}: the seabed is {seabed - depth:g} m below the start and the DVL "
        f"of sensor pack {facts.sensor_pack} locks to {ranges or 'any altitude'}"
    ]
