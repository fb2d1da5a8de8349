"""The constants of a test case's expressions must be finite: an infinite limit always passes.

`max(x) < 1e999` (a number too large for a float) is refused by the tokenizer; this refuses
what only evaluation shows: `1e300 * 1e300`, `1 / 0`, `sqrt(-1)`, and the words `inf` and
`nan`, which the language does not know as numbers (they would be read as signals).
Checked on the fields of a test case (hilbench.scenario.fields); the parser itself stays an
evaluator of any arithmetic (`0 / 0` is NaN there).
"""

from __future__ import annotations

import math

import numpy as np

from hilbench.scenario.evaluate import RowContext, evaluate
from hilbench.scenario.functions import children, signals, walk_names, window_functions
from hilbench.scenario.syntax import Bool, Name, Node, Str
from hilbench.scenario.tokens import ExpressionError

NOT_NUMBERS = frozenset({"inf", "infinity", "nan"})


def check_finite(node: Node) -> None:
    """Raise ExpressionError at the first constant part of node that is not finite."""
    for name, _ in walk_names(node):
        if name.name.lower() in NOT_NUMBERS:
            raise ExpressionError(
                f"{name.name!r} is not a number here: limits must be finite numbers (an "
                "infinite limit always passes)",
                name.pos,
            )
    _constants_finite(node)


def _constants_finite(node: Node) -> None:
    if isinstance(node, Str | Bool):
        return
    if isinstance(node, Name) or signals(node) or window_functions(node):
        for child in children(node):
            _constants_finite(child)
        return
    try:
        value = evaluate(node, RowContext({}, 0.0))
    except ExpressionError:
        return  # not a number (an event's time, a text): other checks speak of it
    if isinstance(value, bool | np.bool_ | str):
        return
    if not math.isfinite(float(value)):
        raise ExpressionError(
            f"this constant is {float(value)}: a limit must be a finite number (an infinite "
            "limit always passes)",
            _start(node),
        )


def _start(node: Node) -> int:
    """Offset of the first character of node's text (a binary operation's pos is its operator)."""
    return min([node.pos, *(_start(c) for c in children(node))])
