"""The physical dimension of an expression, where its signals fix it.

A number's unit is converted to SI at parse time, so `max(abs(truth.east)) < 2 s` would
otherwise compare metres with 2 and print "6.05 s vs 2 s". Here every log column whose
dimension the bench knows (truth.*, cmd.setpoint.*, estimates, the common sensor fields,
forces, power) has it, and sums, differences, abs, hypot, reductions and the like carry it;
a product, a quotient, deg() and rad(), a text signal or an unknown column give "unknown"
and nothing is checked. A limit, a term of a sum, or an argument (`within=`, `duration`, a
band) with a unit of another dimension is refused at its position in the expression.
"""

from __future__ import annotations

import re

from hilbench.scenario.functions import bind, children
from hilbench.scenario.syntax import Binary, Call, Compare, Name, Node, Num, Unary
from hilbench.scenario.tokens import ExpressionError
from hilbench.scenario.units import UNITS

_ANGLES = r"(roll|pitch|yaw|heading|phi|theta|psi)"
SIGNAL_DIMENSIONS: tuple[tuple[re.Pattern[str], str], ...] = tuple(
    (re.compile(pattern), dimension)
    for pattern, dimension in (
        (r"t", "time"),
        (r"(truth|cs\.estimate)\.(north|east|down)", "length"),
        (rf"(truth|cs\.estimate)\.{_ANGLES}", "angle"),
        (r"(truth|cs\.estimate)\.[uvw]", "speed"),
        (r"(truth|cs\.estimate)\.[pqr]", "angular rate"),
        (r"cmd\.setpoint\.(north|east|depth)", "length"),
        (r"cmd\.setpoint\.heading", "angle"),
        (r"cmd\.path\.cross_track", "length"),
        (r"sensor\.\w+\.(north|east|down|depth|altitude|range)(_true)?", "length"),
        (rf"sensor\.\w+\.{_ANGLES}(_true)?", "angle"),
        (r"env\.current\.(north|east|speed)", "speed"),
        (r"ship\.(north|east)", "length"),
        (r"ship\.heading", "angle"),
        (r"force\.\w+\.[xyz]", "force"),
        (r"force\.\w+\.[kmn]", "moment"),
        (r"thruster\.\w+\.thrust", "force"),
        (r"power\.total", "power"),
    )
)
TRANSPARENT = frozenset({"abs", "hypot", "norm", "max", "min", "mean", "rms", "std", "final"})
TIME_PARAMETERS = {"within": "time", "duration": "time", "span": "time"}


def signal_dimension(name: str) -> str | None:
    for pattern, dimension in SIGNAL_DIMENSIONS:
        if pattern.fullmatch(name):
            return dimension
    return None


def dimension_of(node: Node) -> str | None:
    """The dimension of a value expression; None when the signals do not fix one."""
    if isinstance(node, Name):
        return signal_dimension(node.name)
    if isinstance(node, Num):
        return UNITS[node.unit].dimension if node.unit else None
    if isinstance(node, Unary) and node.op in ("-", "+"):
        return dimension_of(node.operand)
    if isinstance(node, Binary) and node.op in ("+", "-"):
        left, right = dimension_of(node.left), dimension_of(node.right)
        if left is None or right is None:
            return left or right
        return left if left == right else None
    if isinstance(node, Call):
        args = list(bind(node).values())
        if node.func == "wrap":
            return "angle"
        if node.func == "settling_time":
            return "time"
        if node.func == "baseline":
            return dimension_of(bind(node)["x"])
        if node.func in TRANSPARENT:
            dims = {dimension_of(a) for a in args}
            return dims.pop() if len(dims) == 1 else None
    return None


def check_dimensions(node: Node) -> None:
    """Raise ExpressionError at the first number whose unit contradicts what it meets."""
    if isinstance(node, Compare):
        _agree(node.left, node.right, "this comparison")
    if isinstance(node, Binary) and node.op in ("+", "-"):
        _agree(node.left, node.right, "this sum")
    if isinstance(node, Call):
        for key, arg in bind(node).items():
            wanted = TIME_PARAMETERS.get(key)
            if key == "band" and node.func in ("settles", "settling_time"):
                wanted = dimension_of(bind(node)["x"])
            if wanted is not None:
                _expect(arg, wanted, f"{node.func}()'s {key}")
    for child in children(node):
        check_dimensions(child)


def _agree(left: Node, right: Node, what: str) -> None:
    for value, limit in ((left, right), (right, left)):
        wanted = dimension_of(value)
        if wanted is not None:
            _expect(limit, wanted, what)


def _expect(node: Node, wanted: str, what: str) -> None:
    num = node.operand if isinstance(node, Unary) and isinstance(node.operand, Num) else node
    if isinstance(num, Num) and num.unit is not None:
        given = UNITS[num.unit].dimension
        if given != wanted:
            raise ExpressionError(
                f"{what} needs {_a(wanted)}; {num.text!r} is {_a(given)}", num.pos
            )


def _a(dimension: str) -> str:
    return f"an {dimension}" if dimension[0] in "aeiou" else f"a {dimension}"
