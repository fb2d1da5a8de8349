"""Evaluating an expression tree: on one row of latest values, or over a window of the log.

A value is a number, a boolean, a string, or a numpy array with one entry per sample of the
window. Arithmetic and comparisons work sample by sample; reductions turn a signal into one
number; temporal forms turn a condition into a verdict (`Outcome`, in `temporal.py`).

Undefined samples (NaN, e.g. a setpoint not yet given) are skipped by reductions; a
comparison with NaN is false (IEEE 754), so `always(x < 1)` fails where x is undefined; as a
condition (an alarm column in `and`, `or`, `not`, a temporal form or a trigger) an undefined
sample is false.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from hilbench.scenario.functions import bind, resolve
from hilbench.scenario.suggest import did_you_mean
from hilbench.scenario.syntax import Binary, Bool, Call, Compare, Name, Node, Num, Str, Unary
from hilbench.scenario.tokens import ExpressionError

if TYPE_CHECKING:
    import pandas as pd

Value = Any  # float | bool | str | numpy.ndarray
TIME_EPS = 1e-6  # s: samples and event times closer than this are simultaneous


class EventMissingError(ExpressionError):
    """An event a criterion refers to did not happen in the run (the criterion fails)."""


class Context(Protocol):
    def signal(self, name: str, pos: int) -> Value: ...

    def event_time(self, name: str, pos: int) -> float: ...


@dataclass
class RowContext:
    """The latest values, for `when:` conditions evaluated every control period."""

    values: Mapping[str, Any]
    t: float

    def signal(self, name: str, pos: int) -> Value:
        if name == "t":
            return self.t
        try:
            value = self.values[name]
        except KeyError:
            raise ExpressionError(f"unknown signal {name!r}", pos) from None
        return value if isinstance(value, str) else float(value)

    def event_time(self, name: str, pos: int) -> float:
        raise ExpressionError("events are known only over a window of the log", pos)


@dataclass
class WindowContext:
    """The samples of a log with t0 <= t <= t1, and the first time of every event."""

    log: pd.DataFrame
    mask: np.ndarray
    t: np.ndarray
    t0: float  # s, nominal start of the window (may precede the first sample)
    t1: float  # s, nominal end
    events: Mapping[str, float]
    _cache: dict[str, np.ndarray] = field(default_factory=dict)

    @classmethod
    def of(
        cls, log: pd.DataFrame, events: Mapping[str, float], t0: float | None, t1: float | None
    ) -> WindowContext:
        if "t" not in log.columns:
            raise ExpressionError("the log has no column 't'")
        t_all = log["t"].to_numpy(dtype=float)
        if len(t_all) == 0:
            raise ExpressionError("the log has no rows")
        lo = float(t_all[0]) if t0 is None else t0  # default: from the first sample
        hi = float(t_all[-1]) if t1 is None else t1  # to the last
        mask = (t_all >= lo - TIME_EPS) & (t_all <= hi + TIME_EPS)
        return cls(log, mask, t_all[mask], float(lo), float(hi), events)

    def signal(self, name: str, pos: int) -> Value:
        if name == "t":
            return self.t
        if name not in self._cache:
            if name not in self.log.columns:
                hint = did_you_mean(name, [str(c) for c in self.log.columns])
                if name.startswith("cs.alarm.") and not hint:
                    hint = (
                        "; the control system publishes no such alarm (the shipped test "
                        "program asserts the alarm names listed in docs/control.md)"
                    )
                raise ExpressionError(f"unknown signal {name!r}: not in the log{hint}", pos)
            column = self.log[name].to_numpy()[self.mask]
            if column.dtype.kind in "biuf":
                column = column.astype(float)
            self._cache[name] = column
        return self._cache[name]

    def event_time(self, name: str, pos: int) -> float:
        if name not in self.events:
            raise EventMissingError(f"event {name!r} did not happen", pos)
        return self.events[name]


def evaluate(node: Node, ctx: Context) -> Value:
    """The value of the tree; any failure is an ExpressionError (never another exception)."""
    with np.errstate(all="ignore"):
        try:
            return _eval(node, ctx)
        except (TypeError, ValueError, ArithmeticError) as exc:
            if isinstance(exc, ExpressionError):
                raise
            raise ExpressionError(f"cannot evaluate: {exc}", node.pos) from None


def _eval(node: Node, ctx: Context) -> Value:
    if isinstance(node, Num):
        return node.value
    if isinstance(node, Bool | Str):
        return node.value
    if isinstance(node, Name):
        return ctx.signal(node.name, node.pos)
    if isinstance(node, Unary):
        v = _eval(node.operand, ctx)
        if node.op == "not":
            return np.logical_not(truth(v))
        return -v if node.op == "-" else v
    if isinstance(node, Binary):
        return _binary(node, ctx)
    if isinstance(node, Compare):
        return _compare(node.op, _eval(node.left, ctx), _eval(node.right, ctx))
    if isinstance(node, Call):
        return _call(node, ctx)
    raise ExpressionError(f"cannot evaluate {type(node).__name__}", node.pos)


def truth(v: Value) -> Value:
    """A value as a condition: non-zero is true; an undefined (NaN) sample is false."""
    if isinstance(v, bool | np.bool_) or (isinstance(v, np.ndarray) and v.dtype == bool):
        return v
    x = _number(v)
    return np.logical_and(x != 0, ~np.isnan(x))


def _binary(node: Binary, ctx: Context) -> Value:
    a = _eval(node.left, ctx)
    b = _eval(node.right, ctx)
    if node.op == "and":
        return np.logical_and(truth(a), truth(b))
    if node.op == "or":
        return np.logical_or(truth(a), truth(b))
    a, b = _number(a), _number(b)
    if node.op == "+":
        return a + b
    if node.op == "-":
        return a - b
    if node.op == "*":
        return a * b
    if node.op == "/":
        return np.divide(a, b)
    return np.power(a, b)


def _compare(op: str, a: Value, b: Value) -> Value:
    if op == "<":
        return np.less(a, b)
    if op == "<=":
        return np.less_equal(a, b)
    if op == ">":
        return np.greater(a, b)
    if op == ">=":
        return np.greater_equal(a, b)
    if op == "==":
        return np.equal(a, b) if not isinstance(a, str) else np.equal(b, a)
    return np.not_equal(a, b) if not isinstance(a, str) else np.not_equal(b, a)


def compare(op: str, a: float, b: float) -> bool:
    return bool(_compare(op, a, b))


def _call(node: Call, ctx: Context) -> Value:
    fn = resolve(node)
    if fn.kind == "pointwise":
        args = [_number(_eval(a, ctx)) for a in node.args]
        return _pointwise(fn.name, args)
    if not isinstance(ctx, WindowContext):
        raise ExpressionError(
            f"{fn.name}() needs a window of the log; a when: condition sees only the latest values",
            node.pos,
        )
    if fn.kind == "reduction":
        bound = bind(node)
        if fn.name == "baseline":
            return baseline(bound, ctx)
        x = _series(_number(_eval(bound["x"], ctx)), ctx)
        if fn.name == "settling_time":
            band = float(_eval(bound["band"], ctx))
            return settling_time(x, band, ctx.t, ctx.t0)
        return reduce(fn.name, x, ctx.t)
    from hilbench.scenario.temporal import temporal_outcome

    return temporal_outcome(node, ctx).passed


def _number(v: Value) -> Value:
    if isinstance(v, str) or (isinstance(v, np.ndarray) and v.dtype.kind == "O"):
        raise ExpressionError("a text signal can only be compared with == or !=")
    return np.asarray(v, dtype=float) if isinstance(v, np.ndarray) else np.float64(v)


def _series(v: Value, ctx: WindowContext) -> np.ndarray:
    """v as one value per sample of the window (a constant is repeated)."""
    return np.broadcast_to(np.asarray(v, dtype=float), ctx.t.shape)


def _pointwise(name: str, args: list[Value]) -> Value:
    if name == "abs":
        return np.abs(args[0])
    if name == "sqrt":
        return np.sqrt(args[0])
    if name == "wrap":  # to [-pi, pi), as hilbench.frames.wrap_pi
        return np.mod(args[0] + math.pi, 2.0 * math.pi) - math.pi
    if name == "deg":
        return np.degrees(args[0])
    if name == "rad":
        return np.radians(args[0])
    if name in ("hypot", "norm"):
        return np.sqrt(sum(np.square(a) for a in args))
    if name == "max":
        return np.maximum.reduce(np.broadcast_arrays(*args))
    return np.minimum.reduce(np.broadcast_arrays(*args))


def reduce(name: str, x: np.ndarray, t: np.ndarray) -> float:
    """One number from the samples of a window; NaN samples are skipped (NaN if none left)."""
    ok = ~np.isnan(x)
    if not ok.any():
        return math.nan
    v = x[ok]
    if name == "max":
        return float(v.max())
    if name == "min":
        return float(v.min())
    if name == "mean":
        return float(v.mean())
    if name == "rms":
        return float(np.sqrt(np.mean(np.square(v))))
    if name == "std":
        return float(v.std())
    if name == "final":
        return float(v[-1])
    # integral: trapezoids between neighbouring defined samples
    both = ok[:-1] & ok[1:]
    return float(np.sum(0.5 * (x[:-1] + x[1:])[both] * np.diff(t)[both]))


def baseline(bound: Mapping[str, Node], ctx: WindowContext) -> float:
    """baseline(x, E, span): the mean of x over [E - span, E), the level before event E.

    It looks at the log before E whatever the criterion's window, so that
    `max(e - baseline(e, fault, 20 s)) < 0.5 m` (with `after: fault`) measures what the fault
    added to the error e, not the error the system already had (start-up, a standing offset).
    """
    event, span = bound["event"], float(_eval(bound["span"], ctx))
    assert isinstance(event, Name)  # checked statically (functions.check)
    te = ctx.event_time(event.name, event.pos)
    if span <= 0:
        raise ExpressionError("baseline(): span must be positive", bound["span"].pos)
    before = WindowContext.of(ctx.log, ctx.events, te - span, te - 2 * TIME_EPS)
    x = _series(_number(_eval(bound["x"], before)), before)
    level = reduce("mean", x, before.t)
    if math.isnan(level):
        raise ExpressionError(
            f"baseline(): no defined sample of the log in [{te - span:g}, {te:g}) s",
            bound["x"].pos,
        )
    return level


def settling_time(x: np.ndarray, band: float, t: np.ndarray, t0: float) -> float:
    """Time from t0 until |x| enters the band for good (inf if it is outside at the end).

    The settling instant is the first sample after the last sample outside |x| <= band.
    """
    inside = np.abs(x) <= band
    if len(inside) == 0 or not inside[-1]:
        return math.inf
    outside = np.flatnonzero(~inside)
    settled = t[0] if len(outside) == 0 else t[outside[-1] + 1]
    return float(max(settled - t0, 0.0))
