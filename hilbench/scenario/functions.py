"""The functions of the criteria language and the static checks of an expression tree.

Three kinds of function:
- pointwise: applied sample by sample (abs, sqrt, hypot, norm, wrap, deg, rad, and min/max
  with two or more arguments);
- reductions: one number from a signal over the criterion's window (max, min, mean, rms,
  final, std, integral, settling_time), and baseline, the mean of a signal over a stretch
  before an event (the pre-fault level), whatever the criterion's window;
- temporal forms: a verdict over the window (always, eventually, holds_for, settles, raised).

Parameters are "signal" (any expression, usually varying in time), "constant" (must not vary
in time: a duration, a band) or "event" (the name of an event of the test case).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Literal

from hilbench.scenario.syntax import Binary, Bool, Call, Compare, Name, Node, Num, Str, Unary
from hilbench.scenario.tokens import ExpressionError

Kind = Literal["pointwise", "reduction", "temporal"]
ParamKind = Literal["signal", "constant", "event"]


@dataclass(frozen=True)
class Param:
    name: str
    kind: ParamKind = "signal"
    optional: bool = False


@dataclass(frozen=True)
class Function:
    name: str
    kind: Kind
    params: tuple[Param, ...]
    variadic_min: int = 0  # > 0: any number of signal arguments, at least this many
    summary: str = ""


def _f(name: str, kind: Kind, *params: Param, summary: str = "") -> Function:
    return Function(name, kind, params, summary=summary)


def _variadic(name: str, least: int, summary: str) -> Function:
    return Function(name, "pointwise", (), least, summary)


_X = Param("x")
POINTWISE: dict[str, Function] = {
    "abs": _f("abs", "pointwise", _X, summary="absolute value"),
    "sqrt": _f("sqrt", "pointwise", _X, summary="square root"),
    "wrap": _f("wrap", "pointwise", _X, summary="angle wrapped to [-pi, pi), rad"),
    "deg": _f("deg", "pointwise", _X, summary="radians to degrees"),
    "rad": _f("rad", "pointwise", _X, summary="degrees to radians"),
    "hypot": _variadic("hypot", 2, "Euclidean norm sqrt(a^2 + b^2 + ...)"),
    "norm": _variadic("norm", 1, "Euclidean norm sqrt(a^2 + b^2 + ...)"),
    "max": _variadic("max", 2, "elementwise maximum of two or more signals"),
    "min": _variadic("min", 2, "elementwise minimum of two or more signals"),
}
REDUCTIONS: dict[str, Function] = {
    "max": _f("max", "reduction", _X, summary="largest value in the window"),
    "min": _f("min", "reduction", _X, summary="smallest value in the window"),
    "mean": _f("mean", "reduction", _X, summary="sample mean over the window"),
    "rms": _f("rms", "reduction", _X, summary="root mean square over the window"),
    "std": _f("std", "reduction", _X, summary="standard deviation (population) over the window"),
    "final": _f("final", "reduction", _X, summary="last defined value in the window"),
    "integral": _f("integral", "reduction", _X, summary="trapezoidal integral over time"),
    "settling_time": _f(
        "settling_time",
        "reduction",
        _X,
        Param("band", "constant"),
        summary="s from the window start until |x| stays within band",
    ),
    "baseline": _f(
        "baseline",
        "reduction",
        _X,
        Param("event", "event"),
        Param("span", "constant"),
        summary="mean of x over the span s before the event (the pre-fault level), "
        "independent of the criterion's window",
    ),
}
TEMPORAL: dict[str, Function] = {
    "always": _f("always", "temporal", Param("condition"), summary="true at every sample"),
    "eventually": _f(
        "eventually",
        "temporal",
        Param("condition"),
        Param("within", "constant", optional=True),
        summary="true at some sample (no later than the given time from the window start)",
    ),
    "holds_for": _f(
        "holds_for",
        "temporal",
        Param("condition"),
        Param("duration", "constant"),
        summary="true without a break for at least duration",
    ),
    "settles": _f(
        "settles",
        "temporal",
        _X,
        Param("band", "constant"),
        Param("within", "constant"),
        summary="|x| enters band and stays there within the given time",
    ),
    "raised": _f(
        "raised",
        "temporal",
        Param("alarm"),
        Param("within", "constant", optional=True),
        Param("after", "event", optional=True),
        summary="alarm not active before the event, active within the time after it",
    ),
}
FUNCTION_NAMES = sorted({*POINTWISE, *REDUCTIONS, *TEMPORAL})


def resolve(call: Call) -> Function:
    """The function a call names (min/max: a reduction with one argument, else pointwise)."""
    name, n = call.func, len(call.args) + len(call.kwargs)
    if name in ("min", "max"):
        if n == 0:
            raise ExpressionError(
                f"{name}() takes one signal (over the window) or two or more (elementwise)",
                call.pos,
            )
        return REDUCTIONS[name] if n == 1 else POINTWISE[name]
    for table in (POINTWISE, REDUCTIONS, TEMPORAL):
        if name in table:
            return table[name]
    raise ExpressionError(
        f"unknown function {name!r}; known functions are {', '.join(FUNCTION_NAMES)}", call.pos
    )


def bind(call: Call) -> dict[str, Node]:
    """Arguments by parameter name (positional first, then named), checked against the table."""
    fn = resolve(call)
    if fn.variadic_min:
        if call.kwargs:
            raise ExpressionError(f"{fn.name}() takes no named arguments", call.kwargs[0][1].pos)
        if len(call.args) < fn.variadic_min:
            raise ExpressionError(
                f"{fn.name}() needs at least {fn.variadic_min} argument(s)", call.pos
            )
        return {str(i): a for i, a in enumerate(call.args)}
    names = [p.name for p in fn.params]
    if len(call.args) > len(names):
        raise ExpressionError(
            f"{fn.name}() takes {len(names)} argument(s) ({', '.join(names)}), "
            f"got {len(call.args)}",
            call.args[len(names)].pos,
        )
    bound = dict(zip(names, call.args, strict=False))
    for key, value in call.kwargs:
        if key not in names:
            raise ExpressionError(
                f"{fn.name}() has no argument {key!r}; its arguments are {', '.join(names)}",
                value.pos,
            )
        if key in bound:
            raise ExpressionError(f"{fn.name}() got {key!r} twice", value.pos)
        bound[key] = value
    for p in fn.params:
        if p.name not in bound and not p.optional:
            raise ExpressionError(f"{fn.name}() needs its argument {p.name!r}", call.pos)
    return bound


def children(node: Node) -> Iterator[Node]:
    if isinstance(node, Unary):
        yield node.operand
    elif isinstance(node, Binary | Compare):
        yield node.left
        yield node.right
    elif isinstance(node, Call):
        yield from node.args
        yield from (v for _, v in node.kwargs)


def _event_params(call: Call) -> set[str]:
    fn = resolve(call)
    return {p.name for p in fn.params if p.kind == "event"}


def walk_names(node: Node) -> Iterator[tuple[Name, bool]]:
    """Every Name in the tree, with True if it stands for an event (an event parameter)."""
    if isinstance(node, Name):
        yield node, False
        return
    if isinstance(node, Call):
        events = _event_params(node)
        for key, arg in bind(node).items():
            if key in events and isinstance(arg, Name):
                yield arg, True
            else:
                yield from walk_names(arg)
        return
    for child in children(node):
        yield from walk_names(child)


def signals(node: Node) -> set[str]:
    return {n.name for n, is_event in walk_names(node) if not is_event}


def events(node: Node) -> set[str]:
    return {n.name for n, is_event in walk_names(node) if is_event}


def varies(node: Node) -> bool:
    """Whether the value changes sample by sample (a signal), or is one number."""
    if isinstance(node, Name):
        return True
    if isinstance(node, Num | Str | Bool):
        return False
    if isinstance(node, Call) and resolve(node).kind != "pointwise":
        return False
    return any(varies(c) for c in children(node))


def window_functions(node: Node) -> list[Call]:
    """Reductions and temporal forms in the tree (they need a window of the log)."""
    found: list[Call] = []
    if isinstance(node, Call) and resolve(node).kind != "pointwise":
        found.append(node)
    for child in children(node):
        found.extend(window_functions(child))
    return found


def check(node: Node) -> None:
    """Static checks: known functions, arguments, constants where needed, strings compared."""
    if isinstance(node, Str):
        raise ExpressionError("a string can only be compared with == or !=", node.pos)
    if isinstance(node, Compare):
        strings = [s for s in (node.left, node.right) if isinstance(s, Str)]
        if strings and node.op not in ("==", "!="):
            raise ExpressionError("a string can only be compared with == or !=", strings[0].pos)
        for side in (node.left, node.right):
            if not isinstance(side, Str):
                check(side)
        return
    if isinstance(node, Call):
        fn = resolve(node)
        kinds = {p.name: p.kind for p in fn.params}
        for key, arg in bind(node).items():
            kind = kinds.get(key, "signal")
            if kind == "event":
                if not isinstance(arg, Name) or "." in arg.name:
                    raise ExpressionError(
                        f"{fn.name}(): {key} must be the name of an event", arg.pos
                    )
                continue
            check(arg)
            if kind == "constant" and varies(arg):
                raise ExpressionError(
                    f"{fn.name}(): {key} must be a constant (like 10 s or 0.5 m), not a signal",
                    arg.pos,
                )
        return
    for child in children(node):
        check(child)


FLIP = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "==": "==", "!=": "!="}
TIME_FORMS = frozenset({"settles", "holds_for", "raised", "eventually"})


def limit_sides(node: Compare) -> tuple[Node, Node, str] | None:
    """(measured side, limit side, op as `measured op limit`) when one side is constant."""
    if node.op in ("==", "!="):
        return None
    if not signals(node.right) or signals(node.left):
        return node.left, node.right, node.op
    return node.right, node.left, FLIP[node.op]


def measures_time(node: Node) -> bool:
    """Whether the criterion's value is a time (settling time, delay, duration)."""
    return isinstance(node, Call) and node.func in TIME_FORMS


def written_unit(node: Node) -> str | None:
    """The unit written on the limit: `rms(e) < 0.3 m` -> "m"; `always(abs(x) < 5 deg)` -> "deg"."""
    if isinstance(node, Call) and node.func == "always" and node.args:
        node = node.args[0]
    if not isinstance(node, Compare):
        return None
    sides = limit_sides(node)
    if sides is None:
        return None
    limit = sides[1]
    if isinstance(limit, Unary) and limit.op in ("-", "+"):
        limit = limit.operand
    return limit.unit if isinstance(limit, Num) else None
