"""Events of a test case: a trigger (a time, or a condition) and exactly one action.

    - name: hipap_freeze
      at: 120 s                      # or  when: truth.depth > 50 m  [delay: 5 s] [edge: rising]
      sensor_fault: {sensor: hipap, kind: freeze, duration: 30 s}

The simulator (hilbench.sim.events) turns each into a ScheduledEvent; `when:` is evaluated
every control period on the latest values with Expression.evaluate_row.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from hilbench.scenario.base import (
    Degrees,
    Identifier,
    Meters,
    MetersPerSecond,
    NonNegativeSeconds,
    PositiveSeconds,
    Seconds,
    Strict,
)
from hilbench.scenario.environment import EnvironmentChange
from hilbench.scenario.expression import parse_expression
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
THRUSTER_FAILURE_PARAMETERS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    # mode: (required, optional); fractions of n_max, frequency in Hz, times in s
    "loss": ((), ()),
    "stuck": ((), ("speed_fraction",)),
    "reduced": (("fraction",), ()),
    "reversed": ((), ()),
    "slow": (("factor",), ()),
    "oscillating": (("amplitude", "frequency"), ()),
    "noisy": (("amplitude",), ("correlation_time",)),
    "ignores_commands": ((), ()),
}
LinkFaultKind = Literal["latency", "jitter", "loss", "corrupt", "drop", "silent"]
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
    setpoint: Setpoint | None = Field(None, description="north, east, depth (m), heading (deg)")
    waypoints: Waypoints | None = Field(None, description="a track to follow")
    path: PathPattern | None = Field(None, description="a survey pattern to follow")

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
    mean_interval: PositiveSeconds | None = Field(None, description="s, mean time between episodes")
    episode: NonNegativeSeconds | None = Field(
        None, description="s, episode length (0: one sample)"
    )
    magnitude: float | None = Field(None, ge=0, description="wild-point size, field unit")
    low: float | None = Field(None, description="random: lower bound, field unit")
    high: float | None = Field(None, description="random: upper bound, field unit")
    extra: NonNegativeSeconds | None = Field(None, description="s, added latency")
    duration: PositiveSeconds | None = Field(None, description="s until the fault clears itself")

    @model_validator(mode="after")
    def _parameters_fit_kind(self) -> SensorFault:
        common = {"sensor", "kind", "field", "duration"}
        given = {k for k in self.model_fields_set - common if getattr(self, k) is not None}
        _check_parameters(self.kind, given, SENSOR_FAULT_PARAMETERS)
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
    params: Params = Field(
        default_factory=dict,
        description="stuck: speed_fraction; reduced: fraction; slow: factor; oscillating: "
        "amplitude, frequency (Hz); noisy: amplitude, correlation_time (s)",
    )

    @model_validator(mode="after")
    def _parameters_fit_mode(self) -> ThrusterFailure:
        _check_parameters(self.mode, set(self.params), THRUSTER_FAILURE_PARAMETERS)
        return self


class RestoreThruster(Strict):
    thruster: str = Field(min_length=1, description="thruster id as in the vessel fixture")


class LinkFault(Strict):
    """A fault on the link to the control system (see hilbench.protocol)."""

    kind: LinkFaultKind = Field(
        description="latency: every message delayed; jitter: plus a random [0, jitter) each; "
        "loss: messages dropped with a probability; corrupt: a byte flipped with a "
        "probability; drop: connection closed until the fault clears; silent: the control "
        "system's telegrams discarded"
    )
    latency: Annotated[Seconds, Field(gt=0, le=60)] | None = Field(None, description="s")
    jitter: Annotated[Seconds, Field(gt=0, le=60)] | None = Field(None, description="s")
    probability: float | None = Field(None, gt=0, le=1, description="for loss and corrupt")
    duration: PositiveSeconds | None = Field(None, description="s until it clears itself")

    @model_validator(mode="after")
    def _parameters_fit_kind(self) -> LinkFault:
        given = {k for k in ("latency", "jitter", "probability") if getattr(self, k) is not None}
        _check_parameters(self.kind, given, LINK_FAULT_PARAMETERS)
        return self

    @property
    def params(self) -> dict[str, float]:
        """The kind's parameters that were given (latency, jitter, probability)."""
        names = ("latency", "jitter", "probability")
        return {k: getattr(self, k) for k in names if getattr(self, k) is not None}


LINK_FAULT_PARAMETERS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "latency": (("latency",), ()),
    "jitter": (("jitter",), ()),
    "loss": (("probability",), ()),
    "corrupt": (("probability",), ()),
    "drop": ((), ()),
    "silent": ((), ()),
}


def _check_parameters(
    kind: str, given: set[str], table: dict[str, tuple[tuple[str, ...], tuple[str, ...]]]
) -> None:
    required, optional = table[kind]
    missing = [p for p in required if p not in given]
    if missing:
        raise ValueError(f"{kind} needs {', '.join(missing)}")
    stray = sorted(given - set(required) - set(optional))
    if stray:
        raise ValueError(f"{', '.join(stray)} does not apply to {kind}")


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
    command: Command | None = Field(None, description="operator commands")
    environment: EnvironmentChange | None = Field(None, description="new current and/or waves")
    sensor_fault: SensorFault | None = Field(None, description="inject a sensor fault")
    clear_sensor_fault: ClearSensorFault | None = Field(None, description="end sensor faults")
    thruster_failure: ThrusterFailure | None = Field(None, description="fail a thruster")
    restore_thruster: RestoreThruster | None = Field(None, description="end its failure")
    link_fault: LinkFault | None = Field(None, description="fault the link")
    clear_link_fault: ClearLinkFault | None = Field(
        None, description="{} (all) or {kind: ...}: clear link faults"
    )
    power: Literal["trip", "restore"] | None = Field(None, description="the surface supply")
    end: bool | str | None = Field(None, description="true, or the reason: end the test here")

    @model_validator(mode="before")
    @classmethod
    def _one_trigger_one_action(cls, data: Any) -> Any:
        # a key written as null counts as absent (so that a model_dump validates again)
        if not isinstance(data, dict):
            return data
        given = {k for k, v in data.items() if v is not None}
        triggers = [k for k in ("at", "when") if k in given]
        if len(triggers) != 1:
            raise ValueError(
                "give exactly one trigger, at: <seconds> or when: <condition>"
                + (" (found both)" if triggers else "")
            )
        if "at" in given:
            defaults = {"edge": "rising", "once": True}
            wrong = [k for k, d in defaults.items() if k in given and data[k] != d]
            if wrong:
                raise ValueError(f"{', '.join(wrong)} only go with when:")
        actions = [k for k in ACTIONS if k in given]
        if len(actions) != 1:
            found = ", ".join(actions) if actions else "none"
            raise ValueError(f"give exactly one action ({', '.join(ACTIONS)}); found {found}")
        if data.get("end") is False:
            raise ValueError("end: true ends the test (or give the reason as text)")
        return data

    @property
    def action(self) -> str:
        """Which action this event takes (one of ACTIONS)."""
        return next(k for k in ACTIONS if getattr(self, k) is not None)

    def condition(self) -> Callable[[Mapping[str, Any], float], bool] | None:
        """The `when:` condition as a callable (latest values, t) -> bool; None for `at:`."""
        if self.when is None:
            return None
        expr = parse_expression(self.when)

        def holds(values: Mapping[str, Any], t: float) -> bool:
            return bool(expr.evaluate_row(values, t))

        return holds

    @property
    def action_spec(self) -> Any:
        """The action's model (or 'trip'/'restore' for power, the reason for end)."""
        value = getattr(self, self.action)
        if self.action == "end":
            return "end of test" if value is True else str(value)
        return value
