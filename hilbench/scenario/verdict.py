"""Judging a test case's criteria on the log of its run.

Each criterion gives a CriterionResult: the measured value, the limit, pass / marginal /
fail (or error when it cannot be evaluated: an unknown signal, an empty window), and the
time of the first violation. The top of a criterion's expression decides what is measured:

- `x op limit` (op one of < <= > >=, one side constant): measured x, the limit;
  for `max(s) < limit` (or min) the first violation is the first sample of s past the limit;
- a temporal form: what it measures (see temporal.py);
- `a and b`, `a or b`, `not a`: the verdict of the logic, the evidence of the deciding part.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from hilbench.runner.record import CriterionResult, EventRecord, OverSeedsSpec, Verdict
from hilbench.scenario.criteria import Criterion
from hilbench.scenario.evaluate import (
    EventMissingError,
    RowContext,
    WindowContext,
    compare,
    evaluate,
    truth,
)
from hilbench.scenario.expression import event_times, parse_expression
from hilbench.scenario.functions import bind, limit_sides, resolve, signals, window_functions
from hilbench.scenario.syntax import Binary, Call, Compare, Node, Str, Unary
from hilbench.scenario.temporal import Outcome, temporal_outcome
from hilbench.scenario.testcase import TestCase
from hilbench.scenario.tokens import ExpressionError
from hilbench.scenario.units import UNITS

if TYPE_CHECKING:
    import pandas as pd

LIMITED_TEMPORAL = {"settles": ("<=", "within"), "holds_for": (">=", "duration")}


def _constant(node: Node) -> float | None:
    if signals(node) or window_functions(node):
        return None
    return float(evaluate(node, RowContext({}, 0.0)))


def limit_of(node: Node) -> tuple[str, float | None] | None:
    """(sense, constant limit or None) if the expression measures a value against a limit."""
    if (
        isinstance(node, Compare)
        and not isinstance(node.left, Str)
        and not isinstance(node.right, Str)
    ):
        sides = limit_sides(node)
        return None if sides is None else (sides[2], _constant(sides[1]))
    if not isinstance(node, Call) or resolve(node).kind != "temporal":
        return None
    args = bind(node)
    if node.func == "always" and isinstance(args["condition"], Compare):
        inner = limit_of(args["condition"])
        return inner if inner is not None and inner[1] is not None else None
    if node.func in LIMITED_TEMPORAL:
        sense, key = LIMITED_TEMPORAL[node.func]
        return sense, _constant(args[key])
    if node.func in ("raised", "eventually") and "within" in args:
        return "<=", _constant(args["within"])
    return None


def judge(node: Node, ctx: WindowContext) -> Outcome:
    """The verdict of a criterion's expression over a window, with its evidence."""
    if isinstance(node, Compare) and limit_of(node) is not None:
        return _judge_compare(node, ctx)
    if isinstance(node, Call) and resolve(node).kind == "temporal":
        return temporal_outcome(node, ctx)
    if isinstance(node, Binary) and node.op in ("and", "or"):
        parts = [judge(node.left, ctx), judge(node.right, ctx)]
        want = node.op == "or"
        passed = any(p.passed for p in parts) if want else all(p.passed for p in parts)
        deciding = next((p for p in parts if p.passed == want), parts[0])
        if not want and not passed:
            deciding = next(p for p in parts if not p.passed)
        detail = f" {node.op} ".join(
            f"({_word(p.passed)}{': ' + p.detail if p.detail else ''})" for p in parts
        )
        return Outcome(
            passed,
            deciding.measured,
            deciding.limit,
            deciding.sense,
            deciding.first_violation if not passed else None,
            detail,
            deciding.in_seconds,
        )
    if isinstance(node, Unary) and node.op == "not":
        inner = judge(node.operand, ctx)
        return Outcome(not inner.passed, detail=f"not ({_word(inner.passed)})")
    value = evaluate(node, ctx)
    if isinstance(value, np.ndarray):
        return temporal_outcome(Call(node.pos, "always", (node,), ()), ctx)
    return Outcome(bool(truth(value)))


def _word(passed: bool) -> str:
    return "true" if passed else "false"


def _judge_compare(node: Compare, ctx: WindowContext) -> Outcome:
    sides = limit_sides(node)
    assert sides is not None
    measured_side, limit_side, op = sides
    measured = float(np.asarray(evaluate(measured_side, ctx), dtype=float))
    limit = float(np.asarray(evaluate(limit_side, ctx), dtype=float))
    if not math.isfinite(limit):  # validation refuses such limits; never let one pass
        raise ExpressionError(f"the limit is {limit}, not a finite number", limit_side.pos)
    passed = compare(op, measured, limit)
    out = Outcome(passed, None if math.isnan(measured) else measured, limit, op)
    if math.isnan(measured):
        out.detail = "undefined: no valid samples in the window"
    if not passed and _is_extremum(measured_side):
        assert isinstance(measured_side, Call)
        x = np.asarray(evaluate(measured_side.args[0], ctx), dtype=float)
        bad = ~compare_array(op, np.broadcast_to(x, ctx.t.shape), limit)
        if bad.any():
            out.first_violation = float(ctx.t[np.argmax(bad)])
    return out


def _is_extremum(node: Node) -> bool:
    """max(x) or min(x): a reduction whose violation has a first sample."""
    return isinstance(node, Call) and node.func in ("max", "min") and len(node.args) == 1


def compare_array(op: str, x: np.ndarray, limit: float) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        return {
            "<": np.less,
            "<=": np.less_equal,
            ">": np.greater,
            ">=": np.greater_equal,
        }[op](x, limit)


class _Times:
    """Context for time references: event names, `start` and `end` of the log."""

    def __init__(self, events: Mapping[str, float], start: float, end: float) -> None:
        self.events = events
        self.start, self.end = start, end

    def signal(self, name: str, pos: int) -> float:
        if name == "start":
            return self.start
        if name == "end":
            return self.end
        if name not in self.events:
            raise EventMissingError(f"event {name!r} did not happen", pos)
        return self.events[name]

    def event_time(self, name: str, pos: int) -> float:
        return self.signal(name, pos)


def _time(ref: float | str, times: _Times) -> float:
    if isinstance(ref, int | float):
        return float(ref)
    return float(evaluate(parse_expression(ref).node, times))


def window_of(
    crit: Criterion, events: Mapping[str, float], start: float, end: float
) -> tuple[float, float]:
    """The criterion's window [t0, t1] in s (default: the whole log)."""
    times = _Times(events, start, end)
    if crit.during is not None:
        return _time(crit.during[0], times), _time(crit.during[1], times)
    if crit.after is None:
        return start, end
    t0 = _time(crit.after, times)
    if crit.within is not None:
        return t0, min(t0 + crit.within, end)
    if crit.until is not None:
        return t0, _time(crit.until, times)
    return t0, end


def evaluate_criterion(
    crit: Criterion, log: pd.DataFrame, events: Mapping[str, float]
) -> CriterionResult:
    base: dict[str, Any] = {
        "name": crit.name,
        "expression": crit.expect,
        "description": crit.description,
        "kind": crit.kind,
        "over_seeds": over_seeds_spec(crit),
    }
    if "t" not in log.columns or len(log) == 0:
        return CriterionResult(**base, verdict="error", detail="the log is empty")
    t = log["t"].to_numpy(dtype=float)
    try:
        t0, t1 = window_of(crit, events, float(t[0]), float(t[-1]))
        if t1 < t0:
            raise ExpressionError(f"the window ends ({t1:g} s) before it starts ({t0:g} s)")
        ctx = WindowContext.of(log, events, t0, t1)
        if len(ctx.t) == 0:
            raise ExpressionError(f"the window [{t0:g}, {t1:g}] s holds no samples of the log")
        base["window"] = (t0, t1)
        outcome = judge(parse_expression(crit.expect).node, ctx)
    except EventMissingError as exc:
        return CriterionResult(**base, verdict="fail", detail=exc.message)
    except ExpressionError as exc:
        return CriterionResult(**base, verdict="error", detail=exc.message)
    except (TypeError, ValueError, ArithmeticError) as exc:  # a log of unexpected shape
        return CriterionResult(**base, verdict="error", detail=f"cannot evaluate: {exc}")
    return _result(crit, outcome, base)


def _result(crit: Criterion, outcome: Outcome, base: dict[str, Any]) -> CriterionResult:
    marginal = crit.marginal_si()
    verdict: Verdict = "pass" if outcome.passed else "fail"
    measured, sense = outcome.measured, outcome.sense
    if outcome.passed and marginal is not None and measured is not None and sense:
        verdict = "pass" if compare(sense, measured, marginal) else "marginal"
    unit = crit.report_unit() or ""
    if outcome.in_seconds and (not unit or UNITS[unit].dimension != "time"):
        unit = "s"
    factor = UNITS[unit].factor if unit else 1.0

    def shown(v: float | None) -> float | None:
        return None if v is None or not math.isfinite(v) else v / factor

    return CriterionResult(
        **base,
        measured=shown(outcome.measured),
        limit=shown(outcome.limit),
        marginal=shown(marginal),
        sense=sense or "",
        unit=unit,
        verdict=verdict,
        first_violation=outcome.first_violation,
        detail=outcome.detail,
    )


def over_seeds_spec(crit: Criterion) -> OverSeedsSpec | None:
    """What a statistical criterion asks, for the record (None for an ordinary one)."""
    o = crit.over_seeds
    if o is None:
        return None
    return OverSeedsSpec(at_least=o.at_least, min_seeds=o.seeds_needed(), confidence=o.confidence)


def evaluate_criteria(
    case: TestCase, log: pd.DataFrame, events: Sequence[EventRecord] | Mapping[str, float]
) -> list[CriterionResult]:
    """Every criterion of the test case judged on the log of its run (in order)."""
    times = event_times(events)
    return [evaluate_criterion(c, log, times) for c in case.criteria]
