"""Shared pieces of the test-case schema: the strict base model and typed quantities."""

from __future__ import annotations

from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field

from hilbench.printable import first_unsafe
from hilbench.scenario import bounds
from hilbench.scenario.units import quantity

IDENTIFIER = r"^[A-Za-z_][A-Za-z0-9_]*$"


class Strict(BaseModel):
    """Unknown keys are errors; NaN and infinity are refused; defaults are validated too."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


# A YAML number in the documented unit, or a string with a unit of the same kind ("2 min").
Seconds = Annotated[float, *quantity("s")]
Meters = Annotated[float, *quantity("m")]
Degrees = Annotated[float, *quantity("deg")]
MetersPerSecond = Annotated[float, *quantity("m/s")]
DegreesPerSecond = Annotated[float, *quantity("deg/s")]

# where a vehicle, a setpoint or the ship may be, and how fast the vehicle may start
Position = Annotated[Meters, Field(ge=-bounds.MAX_DISTANCE, le=bounds.MAX_DISTANCE)]
Depth = Annotated[Meters, Field(ge=-bounds.MAX_DEPTH, le=bounds.MAX_DEPTH)]
Distance = Annotated[Meters, Field(gt=0, le=bounds.MAX_DISTANCE)]
Speed = Annotated[MetersPerSecond, Field(ge=-bounds.MAX_SPEED, le=bounds.MAX_SPEED)]
Rate = Annotated[DegreesPerSecond, Field(ge=-bounds.MAX_RATE, le=bounds.MAX_RATE)]

PositiveSeconds = Annotated[Seconds, Field(gt=0)]
NonNegativeSeconds = Annotated[Seconds, Field(ge=0)]
Identifier = Annotated[str, Field(pattern=IDENTIFIER)]


def plain_text(text: str) -> str:
    """An id or a name: no control character or bidirectional override (they would make
    the report and the console show other text than the file holds)."""
    found = first_unsafe(text)
    if found is not None:
        raise ValueError(
            f"holds the control or bidirectional character {found}; ids and names may not "
            "(write it without)"
        )
    return text


PlainText = Annotated[str, AfterValidator(plain_text)]
