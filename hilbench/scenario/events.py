"""Events of a test case: a trigger (a time, or a condition) and exactly one action.

    - name: hipap_freeze
      at: 120 s                      # or  when: truth.depth > 50 m  [delay: 5 s] [edge: rising]
      sensor_fault: {sensor: hipap, kind: freeze, duration: 30 s}

The simulator (hilbench.sim.events) turns each into a ScheduledEvent; `when:` is evaluated
every control period on the latest values with Expression.evaluate_row.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from hilbench.scenario.base import (
    Degrees,
    Identifier,
    Meters,
    MetersPerSecond,
    NonNegativeSeconds,
    Strict,
)
from hilbench.scenario.environment import EnvironmentChange
from hilbench.scenario.fields import ConditionText

# The kinds below mirror hilbench.sensors.faults, hilbench.vessel.thruster_failures and the
# link faults of hilbench.protocol; they are repeated here so that a mistake is reported with
# its line in the YAML, and this room imports none of those.
SENSOR_FAULT_PARAMETERS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    # kind: (required, optional); `field` and `duration` apply to every kind
    "dropout": ((), ("mean_interval", "episode")),
    "freeze": ((), ("mean_interval", "episode")),
    "bias": (("value",), ()),
    "drift": (("rate",), ()),
    "noise_scale": (("factor",), ("mean_interval", "episode")),
    "wild_points": (("mean_interval", "magnitude"), ()),
    "stuck": (("value",), ()),
    "random": (("low", "high"), ()),
    "latency": (("extra",), ()),
    "reduced_rate": (("factor",), ()),
    "invalid_flag": ((), ("mean_interval", "episode")),
    "high_variance": (("factor", "mean_interval", "episode"), ()),
}
SensorFaultKind = Literal[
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
ThrusterFailureMode = Literal[
    "loss", "stuck", "reduced", "reversed", "slow", "oscillating", "noisy", "ignores_commands"
]
LinkFaultKind = Literal["latency", "jitter", "packet_loss", "corrupt", "disconnect", "silent"]
ACTIONS = (
    "command",
    "environment",
    "sensor_fault",
    "clear_sensor_fault",
    "thruster_failure",
    "restore_thruster",
    "link_fault",
    "clear_link_fault",
    "power",
    "end",
)
Params = dict[str, float | int | bool | str]


class Setpoint(Strict):
    north: Meters | None = Field(None, description="m, NED")
    east: Meters | None = Field(None, description="m, NED")
    depth: Meters | None = Field(None, description="m, positive down")
    heading: Degrees | None = Field(None, description="deg from north")

    @model_validator(mode="after")
    def _something(self) -> Setpoint:
        if not self.model_fields_set:
            raise ValueError("give at least one of north, east, depth, heading")
        return self

    def payload(self) -> dict[str, float]:
        """The given components in m and rad."""
        out = {k: v for k, v in self.model_dump().items() if v is not None}
        if "heading" in out:
            out["heading"] = math.radians(out["heading"])
        return out


class Waypoints(Strict):
    points: list[tuple[Meters, Meters, Meters]] = Field(
        min_length=1, description="m, [[north, east, depth], ...]"
    )
    speed: Annotated[MetersPerSecond, Field(gt=0, le=5)] = Field(description="m/s along the track")


class PathPattern(Strict):
    """A survey pattern the bench expands into waypoints (`lawnmower_points`)."""

    pattern: Literal["lawnmower"] = Field(description="parallel legs joined by short steps")
    legs: int = Field(ge=1, le=1000, description="number of parallel legs")
    spacing: Annotated[Meters, Field(gt=0)] = Field(description="m between neighbouring legs")
    length: Annotated[Meters, Field(gt=0)] = Field(description="m, length of each leg")
    speed: Annotated[MetersPerSecond, Field(gt=0, le=5)] = Field(description="m/s")
    heading: Degrees = Field(0.0, description="deg from north, direction of the first leg")
    turn: Literal["right", "left"] = Field("right", description="side the next leg lies on")
    depth: Meters | None = Field(None, description="m; none: the depth when the path starts")

    def lawnmower_points(self, north: float, east: float, depth: float) -> list[list[float]]:
        """Waypoints [north, east, depth] in m, starting at (north, east)."""
        psi = math.radians(self.heading)
        along = (math.cos(psi), math.sin(psi))
        side = 1.0 if self.turn == "right" else -1.0
        across = (-math.sin(psi) * side, math.cos(psi) * side)
        d = depth if self.depth is None else self.depth
        points = [[north, east, d]]
        n, e = north, east
        for leg in range(self.legs):
            sign = 1.0 if leg % 2 == 0 else -1.0
            n, e = n + sign * self.length * along[0], e + sign * self.length * along[1]
            points.append([n, e, d])
            if leg < self.legs - 1:
                n, e = n + self.spacing * across[0], e + self.spacing * across[1]
                points.append([n, e, d])
        return points


class Command(Strict):
    """Operator commands to the control system; several may go together (mode + setpoint)."""

    mode: Literal["dp", "idle", "path", "manual"] | None = Field(None, description="DP mode")
    setpoint: Setpoint | None = None
    waypoints: Waypoints | None = None
    path: PathPattern | None = None

    @model_validator(mode="after")
    def _something(self) -> Command:
        if not self.model_fields_set & {"mode", "setpoint", "waypoints", "path"}:
            raise ValueError("give at least one of mode, setpoint, waypoints, path")
        return self

    def payloads(self) -> list[tuple[str, dict[str, Any]]]:
        """(OperatorCommand kind, payload in SI and radians), in the order mode, setpoint,
        waypoints, path."""
        out: list[tuple[str, dict[str, Any]]] = []
        if self.mode is not None:
            out.append(("mode", {"mode": self.mode}))
        if self.setpoint is not None:
            out.append(("setpoint", self.setpoint.payload()))
        if self.waypoints is not None:
            points = [list(p) for p in self.waypoints.points]
            out.append(("waypoints", {"points": points, "speed": self.waypoints.speed}))
        if self.path is not None:
            payload = self.path.model_dump()
            payload["heading"] = math.radians(self.path.heading)
            out.append(("path", payload))
        return out


class SensorFault(Strict):
    """A fault on one sensor (several may be active at once). Units: those of the field the
    fault acts on, degrees for angles; times in s."""

    sensor: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", description="sensor name: hipap, ...")
    kind: SensorFaultKind = Field(description="what goes wrong")
    field: str | None = Field(None, description="measured quantity, e.g. 'north'; none: main")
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
    def _parameters_fit_kind(self) -> SensorFault:
        required, optional = SENSOR_FAULT_PARAMETERS[self.kind]
        given = {k for k in self.model_fields_set if getattr(self, k) is not None}
        missing = [p for p in required if p not in given]
        if missing:
            raise ValueError(f"{self.kind} needs {', '.join(missing)}")
        allowed = {"sensor", "kind", "field", "duration", *required, *optional}
        stray = sorted(given - allowed)
        if stray:
            raise ValueError(f"{', '.join(stray)} does not apply to {self.kind}")
        return self

    def spec(self) -> dict[str, Any]:
        """The fault's fields without the sensor name and unset parameters."""
        return {k: v for k, v in self.model_dump(exclude={"sensor"}).items() if v is not None}


class ClearSensorFault(Strict):
    sensor: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", description="sensor name")
    kind: SensorFaultKind | None = Field(None, description="none: clear all its faults")


class ThrusterFailure(Strict):
    thruster: str = Field(min_length=1, description="thruster id as in the vessel fixture")
    mode: ThrusterFailureMode = Field(description="failure mode (see hilbench.vessel)")
    params: Params = Field(default_factory=dict, description="the mode's named parameters")


class RestoreThruster(Strict):
    thruster: str = Field(min_length=1, description="thruster id as in the vessel fixture")


class LinkFault(Strict):
    kind: LinkFaultKind = Field(description="what goes wrong on the link")
    params: Params = Field(default_factory=dict, description="named parameters (s, fraction)")


class ClearLinkFault(Strict):
    kind: LinkFaultKind | None = Field(None, description="none: clear all link faults")


class Event(Strict):
    """A trigger and exactly one action."""

    name: Identifier | None = Field(
        None,
        description="referred to by criteria (after:, raised(after=...)); default: "
        "<action>_<index>",
    )
    at: NonNegativeSeconds | None = Field(None, description="s, simulated time to fire at")
    when: ConditionText | None = Field(
        None, description="condition on the latest values, checked every control period"
    )
    delay: NonNegativeSeconds = Field(0.0, description="s from the trigger to the action")
    edge: Literal["rising", "falling"] = Field(
        "rising", description="when: fire as the condition becomes true (or false)"
    )
    once: bool = Field(True, description="when: fire only the first time")
    command: Command | None = None
    environment: EnvironmentChange | None = None
    sensor_fault: SensorFault | None = None
    clear_sensor_fault: ClearSensorFault | None = None
    thruster_failure: ThrusterFailure | None = None
    restore_thruster: RestoreThruster | None = None
    link_fault: LinkFault | None = None
    clear_link_fault: ClearLinkFault | None = Field(
        None, description="{} or {kind: ...}: clear link faults"
    )
    power: Literal["trip", "restore"] | None = Field(None, description="the surface supply")
    end: bool | str | None = Field(None, description="true, or the reason: end the test here")

    @model_validator(mode="before")
    @classmethod
    def _one_trigger_one_action(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        triggers = [k for k in ("at", "when") if k in data]
        if len(triggers) != 1:
            raise ValueError(
                "give exactly one trigger, at: <seconds> or when: <condition>"
                + (" (found both)" if triggers else "")
            )
        if "at" in data:
            wrong = [k for k in ("edge", "once") if k in data]
            if wrong:
                raise ValueError(f"{', '.join(wrong)} only go with when:")
        actions = [k for k in ACTIONS if k in data]
        if len(actions) != 1:
            found = ", ".join(actions) if actions else "none"
            raise ValueError(f"give exactly one action ({', '.join(ACTIONS)}); found {found}")
        if data.get("end") is False:
            raise ValueError("end: true ends the test (or give the reason as text)")
        return data

    @property
    def action(self) -> str:
        """Which action this event takes (one of ACTIONS)."""
        return next(k for k in ACTIONS if k in self.model_fields_set)

    @property
    def action_spec(self) -> Any:
        """The action's model (or 'trip'/'restore' for power, the reason for end)."""
        value = getattr(self, self.action)
        if self.action == "end":
            return "end of test" if value is True else str(value)
        if self.action == "clear_link_fault" and value is None:
            return ClearLinkFault()
        return value
