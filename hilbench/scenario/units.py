"""Units at the user boundary: numbers in test cases may carry a unit, converted here.

Inside hilbench everything is SI with angles in radians. A test case may write `10 s`,
`2 min`, `0.3 m`, `5 deg`, `0.5 kn`; an expression converts its numbers to SI (so `5 deg`
becomes 0.0873 rad), and a YAML field converts to the unit its description states (a
heading field documented in degrees takes `45` or `"0.785 rad"` and holds 45).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from pydantic import BeforeValidator, WithJsonSchema


@dataclass(frozen=True)
class Unit:
    name: str
    dimension: str  # "time", "length", "angle", ...
    factor: float  # SI value of 1 of this unit (angles: radians)


_UNIT_LIST = (
    Unit("s", "time", 1.0),
    Unit("ms", "time", 1e-3),
    Unit("min", "time", 60.0),
    Unit("h", "time", 3600.0),
    Unit("m", "length", 1.0),
    Unit("cm", "length", 1e-2),
    Unit("mm", "length", 1e-3),
    Unit("km", "length", 1e3),
    Unit("rad", "angle", 1.0),
    Unit("deg", "angle", math.pi / 180.0),
    Unit("m/s", "speed", 1.0),
    Unit("kn", "speed", 1852.0 / 3600.0),
    Unit("rad/s", "angular rate", 1.0),
    Unit("deg/s", "angular rate", math.pi / 180.0),
    Unit("N", "force", 1.0),
    Unit("kN", "force", 1e3),
    Unit("Nm", "moment", 1.0),
    Unit("kNm", "moment", 1e3),
    Unit("W", "power", 1.0),
    Unit("kW", "power", 1e3),
    Unit("Hz", "frequency", 1.0),
)
UNITS: dict[str, Unit] = {u.name: u for u in _UNIT_LIST}
UNIT_NAMES = ", ".join(UNITS)

_QUANTITY = re.compile(
    r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*([A-Za-z][A-Za-z/]*)?\s*$"
)
QUANTITY_PATTERN = r"^\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\s*[A-Za-z/]*\s*$"


class UnitError(ValueError):
    pass


def unit(name: str) -> Unit:
    try:
        return UNITS[name]
    except KeyError:
        raise UnitError(f"unknown unit {name!r}; known units are {UNIT_NAMES}") from None


def to_si(value: float, unit_name: str) -> float:
    return value * unit(unit_name).factor


def from_si(value: float, unit_name: str) -> float:
    return value / unit(unit_name).factor


def convert(value: Any, target: str) -> float:
    """A YAML number (already in `target`) or a string "<number> <unit>" -> float in `target`."""
    if isinstance(value, bool):
        raise UnitError(f"expected a number in {target}, got a boolean")
    if isinstance(value, int | float):
        return _finite(value, value)
    if not isinstance(value, str):
        raise UnitError(f"expected a number in {target} or a string like '10 {target}'")
    m = _QUANTITY.match(value)
    if m is None:
        raise UnitError(
            f"expected a number with an optional unit, like '10 {target}'; got {value!r}"
        )
    number = _finite(float(m.group(1)), value)
    if m.group(2) is None:
        return number
    given, wanted = unit(m.group(2)), unit(target)
    if given.dimension != wanted.dimension:
        raise UnitError(
            f"unit {given.name!r} is {_a(given.dimension)}; expected {_a(wanted.dimension)}"
        )
    return _finite(number * given.factor / wanted.factor, value)


def _finite(number: float, written: Any) -> float:
    """number as a float, refused when it is infinite or NaN (or too large for a float)."""
    try:
        x = float(number)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        text = repr(written) if isinstance(written, str) else str(written)
        if isinstance(written, int):
            text = f"a number of {len(str(abs(written)))} digits"
        raise UnitError(f"{text} is not a finite number")
    return x


def _a(noun: str) -> str:
    return ("an " if noun[0] in "aeiou" else "a ") + noun


def _converter(target: str) -> Callable[[Any], float]:
    def check(value: Any) -> float:
        return convert(value, target)

    return check


def quantity(target: str) -> tuple[BeforeValidator, WithJsonSchema]:
    """Metadata for an Annotated float field held in `target` units: accepts 3 or "3 min"."""
    schema = {
        "anyOf": [
            {"type": "number"},
            {"type": "string", "pattern": QUANTITY_PATTERN},
        ]
    }
    return BeforeValidator(_converter(target)), WithJsonSchema(schema)


def parse_si(text: str) -> float:
    """'0.25 m' -> 0.25, '5 deg' -> 0.0873, '2 min' -> 120.0, '3' -> 3.0 (SI, radians)."""
    m = _QUANTITY.match(text)
    if m is None:
        raise UnitError(f"expected a number with an optional unit, like '0.25 m'; got {text!r}")
    number = _finite(float(m.group(1)), text)
    return number if m.group(2) is None else _finite(number * unit(m.group(2)).factor, text)


def quantity_unit(text: str) -> str | None:
    """The unit written in '0.25 m' ('m'), or None for a bare number."""
    m = _QUANTITY.match(text)
    return None if m is None else m.group(2)
