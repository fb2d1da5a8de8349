"""The seabed under the vehicle: flat, or a plane with a constant slope (for the DVL)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, PositiveFloat


class SeabedConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    depth: PositiveFloat = Field(description="m, seabed depth below the NED origin")
    slope: tuple[float, float] = Field(
        (0.0, 0.0), description="d(depth)/d(north), d(depth)/d(east); 0.1 = 10 cm per metre"
    )

    def depth_at(self, north: float, east: float) -> float:
        """m, seabed depth (positive down) below a horizontal position.

        A plane: far enough up-slope it reaches the surface (depth <= 0); the sensor that
        samples it decides what that means (a DVL would report no bottom lock).
        """
        return self.depth + self.slope[0] * north + self.slope[1] * east
