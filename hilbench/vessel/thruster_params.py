"""Thruster and power-supply parameters as they appear in a vessel fixture (pure data).

The thrusters room owns the models that use these (thrusters.py, power.py); the vessel
fixture carries one `thrusters:` list and one `power:` block.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, field_validator


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ThrusterParams(_Strict):
    """One fixed thruster (thesis 3.2.2)."""

    id: str = Field(description="short id used in commands and logs, e.g. '1'")
    name: str = Field("", description="human name, e.g. 'port aft horizontal'")
    position: tuple[float, float, float] = Field(description="m, [x, y, z] in BODY")
    direction: tuple[float, float, float] = Field(
        description="force direction in BODY for positive thrust; normalised on load"
    )
    diameter: PositiveFloat = Field(description="m, propeller diameter D")
    K_T_forward: PositiveFloat = Field(description="bollard thrust coefficient, forward")
    K_T_reverse: PositiveFloat = Field(description="bollard thrust coefficient, reverse")
    K_Q_forward: PositiveFloat = Field(0.03, description="torque coefficient, forward")
    K_Q_reverse: PositiveFloat = Field(0.03, description="torque coefficient, reverse")
    inflow_slope: float = Field(
        0.3, ge=0, description="linear K_T loss per unit advance ratio J (K_T(J) = K_T0 - a J)"
    )
    max_speed: PositiveFloat = Field(description="rev/s, shaft-speed limit n_max")
    rate_limit: PositiveFloat = Field(description="rev/s^2, max |dn/dt| of the command")
    time_constant: PositiveFloat = Field(description="s, first-order shaft time constant T")
    dead_band: float = Field(0.0, ge=0, le=0.5, description="normalised command dead band")
    efficiency: float = Field(0.7, gt=0, le=1, description="electrical-to-shaft efficiency")
    notes: str = Field("", description="source of the numbers; 'assumed: <why>' where guessed")

    @field_validator("direction")
    @classmethod
    def _nonzero(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if sum(c * c for c in v) < 1e-12:
            raise ValueError("direction must be a non-zero vector")
        return v


class PowerParams(_Strict):
    """The surface supply's view (thesis 3.2.3)."""

    hotel_load: float = Field(1500.0, ge=0, description="W, lights, cameras, sensors")
    limit: PositiveFloat = Field(description="W, supply limit (the surface fuse)")
    trip_after: PositiveFloat = Field(2.0, description="s above the limit before the supply trips")
    notes: str = ""


class PropulsionParams(_Strict):
    """A vessel's thruster layout and supply: `fixtures/propulsion/<name>.yaml`.

    A vessel fixture names its propulsion fixture (`propulsion: minerva`), so the several
    Minerva parameter sets share one layout.
    """

    thrusters: list[ThrusterParams] = Field(min_length=1)
    power: PowerParams
    notes: str = ""

    @field_validator("thrusters")
    @classmethod
    def _unique_ids(cls, v: list[ThrusterParams]) -> list[ThrusterParams]:
        ids = [t.id for t in v]
        repeated = sorted({i for i in ids if ids.count(i) > 1})
        if repeated:
            raise ValueError(f"thruster ids must be unique; repeated: {', '.join(repeated)}")
        return v
