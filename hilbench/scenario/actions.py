"""The actions an event can take, as a test case writes them: operator commands, sensor
faults, thruster failures, link faults. Units at this boundary: m, s, degrees; `payloads()`
and `spec()` give SI and radians for the simulator.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field, WithJsonSchema, field_validator, model_validator

from hilbench.scenario.base import (
    Degrees,
    Depth,
    Distance,
    MetersPerSecond,
    NonNegativeSeconds,
    Position,
    PositiveSeconds,
    Strict,
)
from hilbench.scenario.units import convert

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
LinkFaultKind = Literal[
    "latency", "jitter", "packet_loss", "corrupt", "disconnect", "silent", "overrun"
]


def _id_text(value: Any) -> Any:
    """Thruster ids are text; `thruster: 1` (a YAML integer) means "1"."""
    return str(value) if isinstance(value, int) and not isinstance(value, bool) else value


ThrusterId = Annotated[
    str,
    BeforeValidator(_id_text),
    Field(min_length=1),
    WithJsonSchema({"anyOf": [{"type": "string", "minLength": 1}, {"type": "integer"}]}),
]
_NUMBERS_OR_QUANTITIES = {
    "type": "object",
    "additionalProperties": {"anyOf": [{"type": "number"}, {"type": "string"}]},
}
Params = dict[str, float | int | bool | str]


class Setpoint(Strict):
    north: Position | None = Field(None, description="m, NED")
    east: Position | None = Field(None, description="m, NED")
    depth: Depth | None = Field(None, description="m, positive down")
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
    points: list[tuple[Position, Position, Depth]] = Field(
        min_length=1, description="m, [[north, east, depth], ...]"
    )
    speed: Annotated[MetersPerSecond, Field(gt=0, le=5)] = Field(description="m/s along the track")


class PathPattern(Strict):
    """A survey pattern the bench expands into waypoints (`lawnmower_points`)."""

    pattern: Literal["lawnmower"] = Field(description="parallel legs joined by short steps")
    legs: int = Field(ge=1, le=1000, description="number of parallel legs")
    spacing: Distance = Field(description="m between neighbouring legs")
    length: Distance = Field(description="m, length of each leg")
    speed: Annotated[MetersPerSecond, Field(gt=0, le=5)] = Field(description="m/s")
    heading: Degrees = Field(0.0, description="deg from north, direction of the first leg")
    turn: Literal["right", "left"] = Field("right", description="side the next leg lies on")
    depth: Depth | None = Field(None, description="m; none: the depth when the path starts")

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
    thruster: ThrusterId = Field(description="thruster id as in the vessel fixture (1 or '1')")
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
    thruster: ThrusterId = Field(description="thruster id as in the vessel fixture (1 or '1')")


class LinkFault(Strict):
    """A fault on the link to the control system (as hilbench.protocol names them)."""

    kind: LinkFaultKind = Field(
        description="latency: every message delayed by `extra`; jitter: each delayed by a "
        "further |N(0, std)|; packet_loss: each dropped with `probability`; corrupt: a byte "
        "flipped with `probability` (the checksum rejects it); disconnect: connection closed "
        "until the fault clears; silent: the control system's telegrams never arrive; "
        "overrun: the control system's period stretched by `extra` (an overloaded computer)"
    )
    params: Annotated[dict[str, float], WithJsonSchema(_NUMBERS_OR_QUANTITIES)] = Field(
        default_factory=dict,
        description="latency, overrun: extra (s); jitter: std (s); packet_loss, corrupt: "
        "probability",
    )

    @field_validator("params", mode="before")
    @classmethod
    def _units(cls, v: Any) -> Any:
        """Times may carry a unit ('200 ms'); a probability is in (0, 1]."""
        if not isinstance(v, dict):
            return v
        out = dict(v)
        for key in ("extra", "std"):
            if key in out:
                out[key] = convert(out[key], "s")
                if not 0 < out[key] <= 60:
                    raise ValueError(f"{key} is a time in (0, 60] s")
        p = out.get("probability")
        number = isinstance(p, int | float) and not isinstance(p, bool)
        if p is not None and not (number and 0 < p <= 1):
            raise ValueError("probability is a number in (0, 1]")
        return out

    @model_validator(mode="after")
    def _parameters_fit_kind(self) -> LinkFault:
        _check_parameters(self.kind, set(self.params), LINK_FAULT_PARAMETERS)
        return self


LINK_FAULT_PARAMETERS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "latency": (("extra",), ()),
    "jitter": (("std",), ()),
    "packet_loss": (("probability",), ()),
    "corrupt": (("probability",), ()),
    "disconnect": ((), ()),
    "silent": ((), ()),
    "overrun": (("extra",), ()),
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
