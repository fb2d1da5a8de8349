"""An expression of the criteria language: parsed once, evaluated on a row or over a log.

e = parse_expression("rms(hypot(truth.north - cmd.setpoint.north, "
                     "truth.east - cmd.setpoint.east)) < 0.3 m")
e.signals()                   -> {"truth.north", "cmd.setpoint.north", ...}
e.evaluate_log(log, events)   -> True / False (or a number, or one value per sample)
parse_expression("truth.down > 50 m").evaluate_row({"truth.down": 51.0}, t=3.0) -> True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from hilbench.runner.record import EventRecord
from hilbench.scenario import functions
from hilbench.scenario.dimensions import check_dimensions
from hilbench.scenario.evaluate import RowContext, WindowContext, evaluate, truth
from hilbench.scenario.syntax import Node, parse
from hilbench.scenario.tokens import ExpressionError

if TYPE_CHECKING:
    import pandas as pd


def event_times(events: Sequence[EventRecord] | Mapping[str, float]) -> dict[str, float]:
    """Event name -> time of its first occurrence (s)."""
    if isinstance(events, Mapping):
        return {str(k): float(v) for k, v in events.items()}
    times: dict[str, float] = {}
    for ev in events:
        times.setdefault(ev.name, float(ev.t))
    return times


def _plain(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value
    if isinstance(value, np.bool_ | bool):
        return bool(value)
    if isinstance(value, str):
        return value
    return float(value)


@dataclass(frozen=True)
class Expression:
    text: str
    node: Node

    def signals(self) -> set[str]:
        """Log columns the expression reads (`t` included if used)."""
        return functions.signals(self.node)

    def events(self) -> set[str]:
        """Event names the expression refers to (e.g. raised(..., after=thruster_loss))."""
        return functions.events(self.node)

    @property
    def varies(self) -> bool:
        """True if the value is one per sample (not reduced to one number)."""
        return functions.varies(self.node)

    @property
    def window_functions(self) -> list[str]:
        """Names of the reductions and temporal forms used (empty: evaluable on a row)."""
        return [c.func for c in functions.window_functions(self.node)]

    def evaluate_row(self, values: Mapping[str, Any], t: float) -> float | bool | str:
        """The value on the latest values (for `when:` triggers); `t` is the time in s."""
        return _plain(evaluate(self.node, RowContext(values, t)))  # type: ignore[no-any-return]

    def holds_row(self, values: Mapping[str, Any], t: float) -> bool:
        """The value as a condition (non-zero is true, undefined is false), for triggers."""
        return bool(truth(evaluate(self.node, RowContext(values, t))))

    def evaluate_log(
        self,
        log: pd.DataFrame,
        events: Sequence[EventRecord] | Mapping[str, float] = (),
        window: tuple[float | None, float | None] = (None, None),
    ) -> Any:
        """The value over a window of the log (default: all of it).

        A number or boolean if the expression is reduced, else a numpy array with one value
        per sample in the window.
        """
        ctx = WindowContext.of(log, event_times(events), window[0], window[1])
        return _plain(evaluate(self.node, ctx))


@lru_cache(maxsize=4096)
def parse_expression(text: str) -> Expression:
    """Parse and statically check an expression; raises ExpressionError with the offset."""
    if not isinstance(text, str):
        raise ExpressionError("an expression must be a string")
    node = parse(text)
    functions.check(node)
    check_dimensions(node)
    return Expression(text, node)


__all__ = ["Expression", "ExpressionError", "event_times", "parse_expression"]
