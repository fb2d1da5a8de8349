"""The sea around the vehicle as a test case writes it: current, waves, seabed, ship.

Directions are in degrees from north, clockwise (east = 90). The current's direction is the
one it flows toward; the waves' direction is the one they travel toward (both "going to").
These are the test-case side of the environment; the simulator maps them onto the models of
hilbench.environment.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from hilbench.scenario.base import Degrees, Meters, MetersPerSecond, Position, Seconds, Strict


class ConstantCurrent(Strict):
    """A current constant in NED."""

    model: Literal["constant"] = Field(description="constant speed and direction")
    speed: Annotated[MetersPerSecond, Field(ge=0, le=10)] = Field(description="m/s, >= 0")
    direction: Degrees = Field(0.0, description="deg from north toward which the water flows")


class GaussMarkovCurrent(Strict):
    """Speed as the 1st-order Gauss-Markov process dU/dt + mu U = w (thesis eq. 3.20),
    saturated to [min_speed, max_speed]; the direction may wander the same way."""

    model: Literal["gauss_markov"] = Field(description="first-order Gauss-Markov, eq. 3.20")
    speed: Annotated[MetersPerSecond, Field(ge=0, le=10)] = Field(description="m/s, initial speed")
    mu: float = Field(0.0, ge=0, description="1/s, the constant mu >= 0 of eq. 3.20")
    sigma: float = Field(0.0, ge=0, description="m/s per sqrt(s), intensity of the noise w")
    min_speed: Annotated[MetersPerSecond, Field(ge=0)] = Field(
        0.0, description="m/s, lower saturation"
    )
    max_speed: Annotated[MetersPerSecond, Field(ge=0, le=10)] = Field(
        2.0, description="m/s, upper saturation"
    )
    direction: Degrees = Field(0.0, description="deg from north toward which the water flows")
    direction_sigma: float = Field(
        0.0, ge=0, description="deg per sqrt(s), random walk of the direction (0: fixed)"
    )

    @model_validator(mode="after")
    def _speed_range(self) -> GaussMarkovCurrent:
        if not self.min_speed <= self.speed <= self.max_speed:
            raise ValueError("needs min_speed <= speed <= max_speed")
        return self


Current = Annotated[ConstantCurrent | GaussMarkovCurrent, Field(discriminator="model")]


class RegularWaves(Strict):
    """One linear (Airy) wave component."""

    model: Literal["regular"] = Field(description="a single sinusoidal wave")
    amplitude: Annotated[Meters, Field(ge=0, le=20)] = Field(description="m, half the height")
    period: Annotated[Seconds, Field(gt=0, le=40)] = Field(description="s")
    direction: Degrees = Field(0.0, description="deg from north toward which the waves travel")


class JonswapWaves(Strict):
    """Irregular waves from a JONSWAP spectrum."""

    model: Literal["jonswap"] = Field(description="JONSWAP spectrum")
    hs: Annotated[Meters, Field(gt=0, le=30)] = Field(description="m, significant wave height")
    tp: Annotated[Seconds, Field(gt=0, le=40)] = Field(description="s, peak period")
    gamma: float = Field(3.3, ge=1, le=7, description="peak enhancement factor (3.3 typical)")
    direction: Degrees = Field(0.0, description="deg from north toward which the waves travel")
    components: int = Field(100, ge=1, le=2000, description="number of frequency components summed")


Waves = Annotated[RegularWaves | JonswapWaves, Field(discriminator="model")]


class Seabed(Strict):
    depth: Annotated[Meters, Field(gt=0, le=12000)] = Field(
        500.0, description="m below the surface at the NED origin"
    )
    slope: Annotated[Degrees, Field(ge=0, lt=90)] = Field(0.0, description="deg, >= 0")
    slope_direction: Degrees = Field(
        0.0, description="deg from north in which the seabed gets deeper"
    )


class Ship(Strict):
    """The surface vessel: the HiPAP and GPS sit on it, the umbilical hangs from it."""

    north: Position = Field(0.0, description="m, NED")
    east: Position = Field(0.0, description="m, NED")
    heading: Degrees = Field(0.0, description="deg from north")
    speed: Annotated[MetersPerSecond, Field(ge=0, le=10)] = Field(
        0.0, description="m/s along the path (0: station keeping)"
    )
    path: list[tuple[Position, Position]] = Field(
        default_factory=list, description="m, [[north, east], ...] waypoints it follows"
    )


class Environment(Strict):
    current: Current | None = Field(None, description="none: still water")
    waves: Waves | None = Field(None, description="none: calm")
    seabed: Seabed = Field(default_factory=Seabed, description="depth and slope")
    ship: Ship = Field(default_factory=Ship, description="the surface vessel")


class EnvironmentChange(Strict):
    """An event's change of the sea: the new current and/or waves (null: remove them)."""

    current: Current | None = Field(None, description="the current from now on")
    waves: Waves | None = Field(None, description="the waves from now on")

    @model_validator(mode="after")
    def _something(self) -> EnvironmentChange:
        if not self.model_fields_set & {"current", "waves"}:
            raise ValueError("give current: and/or waves:")
        return self
