"""What a test case sets up: vessel, sensors, model uncertainty, link, control system and
initial state. Fixtures are named here and resolved by the simulator."""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, Field, field_validator, model_validator

from hilbench.scenario.base import (
    Degrees,
    DegreesPerSecond,
    Meters,
    MetersPerSecond,
    Strict,
)

FIXTURE_NAME = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"
MODULE_CLASS = r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*:[A-Za-z_][A-Za-z0-9_]*$"
UNCERTAIN_TERMS = ("added_mass", "damping_linear", "damping_nonlinear", "mass", "buoyancy")


def _fixture_shorthand(value: Any) -> Any:
    """`vessel: minerva` means `vessel: {fixture: minerva}`."""
    if isinstance(value, str):
        return {"fixture": value}
    if not isinstance(value, dict | BaseModel):
        raise ValueError("expected a fixture name, or {fixture: name, overrides: {...}}")
    return value


class VesselSetup(Strict):
    fixture: str = Field(pattern=FIXTURE_NAME, description="name of a fixtures/vessels/ file")
    overrides: dict[str, Any] = Field(
        default_factory=dict, description="fields of the vessel fixture replaced for this test"
    )


class SensorSetup(Strict):
    fixture: str | None = Field(
        None, pattern=FIXTURE_NAME, description="sensor suite fixture; none: the vessel's own"
    )
    overrides: dict[str, dict[str, Any]] = Field(
        default_factory=dict, description="per sensor name, fields replaced for this test"
    )


class Uncertainty(Strict):
    """Seeded multiplicative errors on the plant's model (the control system keeps nominal)."""

    enabled: bool = Field(False, description="draw factors for the plant's model")
    spread: tuple[float, float] = Field(
        (0.7, 1.3), description="[low, high], each factor uniform in it (thesis: 0.7-1.3)"
    )
    terms: list[Literal[UNCERTAIN_TERMS]] = Field(  # type: ignore[valid-type]
        default_factory=lambda: ["added_mass", "damping_linear", "damping_nonlinear"],
        description="which model terms get factors: " + ", ".join(UNCERTAIN_TERMS),
    )
    seed_offset: int = Field(
        0, ge=0, description="added to the test's seed for the factors' generator"
    )

    @field_validator("spread")
    @classmethod
    def _around_one(cls, v: tuple[float, float]) -> tuple[float, float]:
        if not 0 < v[0] <= 1 <= v[1]:
            raise ValueError("needs 0 < low <= 1 <= high")
        return v


class LinkSetup(Strict):
    kind: Literal["inprocess", "tcp", "serial"] = Field(
        "inprocess", description="how the control system is reached"
    )
    pacing: Literal["lockstep", "realtime"] = Field(
        "lockstep", description="lockstep: as fast as possible; realtime: wall-clock paced"
    )
    options: dict[str, Any] = Field(
        default_factory=dict, description="transport options (host, port, device, baud, ...)"
    )


class ControlSetup(Strict):
    """The control system under test: exactly one of reference, module or command."""

    reference: dict[str, Any] | None = Field(
        None, description="the reference DP control system, with these parameters"
    )
    module: str | None = Field(
        None, pattern=MODULE_CLASS, description="'package.module:Class' meeting the contract"
    )
    command: list[str] | None = Field(
        None, min_length=1, description="argv of an external process reached over the link"
    )
    parameters: dict[str, Any] = Field(
        default_factory=dict, description="given to the control system (module or command)"
    )

    @model_validator(mode="after")
    def _exactly_one(self) -> ControlSetup:
        given = [k for k in ("reference", "module", "command") if getattr(self, k) is not None]
        if len(given) != 1:
            found = ", ".join(given) if given else "none"
            raise ValueError(f"give exactly one of reference, module, command (found {found})")
        if self.reference is not None and self.parameters:
            raise ValueError("the reference system takes its parameters under reference:")
        return self

    @property
    def kind(self) -> str:
        return "reference" if self.reference is not None else "module" if self.module else "command"


class InitialState(Strict):
    north: Meters = Field(0.0, description="m, NED")
    east: Meters = Field(0.0, description="m, NED")
    depth: Meters = Field(0.0, description="m, positive down")
    heading: Degrees = Field(0.0, description="deg from north")
    roll: Degrees = Field(0.0, description="deg")
    pitch: Degrees = Field(0.0, description="deg")
    u: MetersPerSecond = Field(0.0, description="m/s, surge, BODY")
    v: MetersPerSecond = Field(0.0, description="m/s, sway, BODY")
    w: MetersPerSecond = Field(0.0, description="m/s, heave, BODY")
    p: DegreesPerSecond = Field(0.0, description="deg/s, roll rate, BODY")
    q: DegreesPerSecond = Field(0.0, description="deg/s, pitch rate, BODY")
    r: DegreesPerSecond = Field(0.0, description="deg/s, yaw rate, BODY")

    def eta(self) -> list[float]:
        """[north, east, down, roll, pitch, yaw] in m and rad."""
        angles = (math.radians(a) for a in (self.roll, self.pitch, self.heading))
        return [self.north, self.east, self.depth, *angles]

    def nu(self) -> list[float]:
        """[u, v, w, p, q, r] in m/s and rad/s."""
        rates = (math.radians(a) for a in (self.p, self.q, self.r))
        return [self.u, self.v, self.w, *rates]


Vessel = Annotated[VesselSetup, BeforeValidator(_fixture_shorthand)]
Sensors = Annotated[SensorSetup, BeforeValidator(_fixture_shorthand)]
