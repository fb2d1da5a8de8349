"""Schema fields that hold text of the criteria language, checked when the YAML is loaded.

A mistake is reported with its character offset (pydantic error context `offset`), which the
loader turns into the column of the YAML file.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import AfterValidator, BeforeValidator, WithJsonSchema
from pydantic_core import PydanticCustomError

from hilbench.scenario.expression import Expression, parse_expression
from hilbench.scenario.finite import check_finite
from hilbench.scenario.functions import signals
from hilbench.scenario.syntax import Node, Num
from hilbench.scenario.tokens import ExpressionError
from hilbench.scenario.units import UNITS

TIME_REF_WORDS = frozenset({"start", "end"})


def _error(exc: ExpressionError) -> PydanticCustomError:
    return PydanticCustomError(
        "expression", "{message}", {"message": exc.message, "offset": exc.offset}
    )


def _parsed(text: str) -> Expression:
    """The parsed expression of a test case's field; its constants must be finite."""
    try:
        expr = parse_expression(text)
        check_finite(expr.node)
    except ExpressionError as exc:
        raise _error(exc) from None
    return expr


def _criterion(text: str) -> str:
    expr = _parsed(text)
    if expr.varies:
        raise PydanticCustomError(
            "expression",
            "{message}",
            {
                "message": "this condition varies over time; say always(...), eventually(...), "
                "or reduce it (max, rms, final, ...)",
                "offset": 0,
            },
        )
    return text


def _condition(text: str) -> str:
    expr = _parsed(text)
    if expr.window_functions:
        first = expr.window_functions[0]
        raise PydanticCustomError(
            "expression",
            "{message}",
            {
                "message": f"{first}() needs a window of the log; a when: condition sees "
                "only the latest values",
                "offset": text.find(first),
            },
        )
    return text


def _numbers(node: Any) -> list[Num]:
    """Every number literal of an expression tree."""
    if isinstance(node, Num):
        return [node]
    found: list[Num] = []
    for child in vars(node).values() if hasattr(node, "__dict__") else ():
        for item in child if isinstance(child, list | tuple) else (child,):
            if isinstance(item, Node):
                found += _numbers(item)
    return found


def _time_ref(value: Any) -> Any:
    """A time in s: a number, or text like "10 s", "thruster_loss + 5 s", "end - 30 s"."""
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise PydanticCustomError(
            "time_ref", "expected a time: seconds, or text like 'event_name + 10 s'"
        )
    if isinstance(value, int | float):
        return float(value)
    expr = _parsed(value)
    if expr.window_functions:
        raise PydanticCustomError(
            "expression",
            "{message}",
            {"message": "a time may not use functions", "offset": 0},
        )
    wrong = [n for n in _numbers(expr.node) if n.unit and UNITS[n.unit].dimension != "time"]
    if wrong:
        raise PydanticCustomError(
            "expression",
            "{message}",
            {
                "message": f"{wrong[0].text!r} is not a time: use s, ms, min or h",
                "offset": max(0, value.find(wrong[0].text)),
            },
        )
    dotted = sorted(n for n in signals(expr.node) if "." in n or n == "t")
    if dotted:
        raise PydanticCustomError(
            "expression",
            "{message}",
            {
                "message": f"{dotted[0]!r} is a signal; a time is a number of seconds or an "
                "event name (or start, end) plus or minus seconds",
                "offset": value.find(dotted[0]),
            },
        )
    return value


_TEXT = WithJsonSchema({"type": "string"})
CriterionText = Annotated[str, AfterValidator(_criterion), _TEXT]
ConditionText = Annotated[str, AfterValidator(_condition), _TEXT]
TimeRef = Annotated[
    float | str,
    BeforeValidator(_time_ref),
    WithJsonSchema({"anyOf": [{"type": "number"}, {"type": "string"}]}),
]


def time_ref_events(ref: float | str) -> set[str]:
    """Event names a time reference uses (start and end excluded)."""
    if not isinstance(ref, str):
        return set()
    return signals(parse_expression(ref).node) - TIME_REF_WORDS
