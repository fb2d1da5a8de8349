"""The temporal forms of the criteria language, each giving a verdict with its evidence.

Over the samples t_0..t_n of a criterion's window (nominal start T0):

- always(c): c holds at every sample. First violation: the first sample where it does not.
  When c is `x < limit` (or <=, >, >=) the measured value is the worst x in the window.
- eventually(c, within=T): c holds at some sample (no later than T0 + T); measured: the time
  from T0 to the first such sample.
- holds_for(c, D): c holds at every sample of some stretch t_i..t_j with t_j - t_i >= D;
  measured: the longest such stretch.
- settles(x, band, within=T): |x| <= band from some sample on to the end of the window,
  reached no later than T0 + T; measured: the settling time (see `settling_time`).
- raised(alarm, within=T, after=E): the alarm is not active at any sample before E (in the
  window) and becomes active at a sample in [E, E + T]; measured: the delay after E.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hilbench.scenario.evaluate import (
    TIME_EPS,
    WindowContext,
    evaluate,
    settling_time,
    truth,
)
from hilbench.scenario.functions import bind, limit_sides, resolve, signals
from hilbench.scenario.syntax import Call, Compare, Name, Node
from hilbench.scenario.tokens import ExpressionError


@dataclass
class Outcome:
    passed: bool
    measured: float | None = None
    limit: float | None = None
    sense: str | None = None  # a passing measured value satisfies `measured <sense> limit`
    first_violation: float | None = None  # s
    detail: str = ""
    in_seconds: bool = False  # measured and limit are times, not values of the signal


def temporal_outcome(call: Call, ctx: WindowContext) -> Outcome:
    fn = resolve(call)
    args = bind(call)
    if fn.name == "always":
        return _always(args["condition"], ctx)
    if fn.name == "eventually":
        within = _constant(args["within"], ctx) if "within" in args else None
        return _eventually(args["condition"], within, ctx)
    if fn.name == "holds_for":
        return _holds_for(args["condition"], _constant(args["duration"], ctx), ctx)
    if fn.name == "settles":
        band, within = _constant(args["band"], ctx), _constant(args["within"], ctx)
        return _settles(args["x"], band, within, ctx)
    if fn.name == "raised":
        deadline = _constant(args["within"], ctx) if "within" in args else None
        after = args.get("after")
        te = ctx.t0 if after is None else ctx.event_time(_event_name(after), after.pos)
        return _raised(args["alarm"], deadline, te, ctx)
    raise ExpressionError(f"{fn.name}() is not a temporal form", call.pos)


def _constant(node: Node, ctx: WindowContext) -> float:
    return float(evaluate(node, ctx))


def _event_name(node: Node) -> str:
    assert isinstance(node, Name)
    return node.name


def _condition(node: Node, ctx: WindowContext) -> np.ndarray:
    value = truth(evaluate(node, ctx))
    return np.broadcast_to(np.asarray(value, dtype=bool), ctx.t.shape)


def _always(cond: Node, ctx: WindowContext) -> Outcome:
    ok = _condition(cond, ctx)
    if len(ok) == 0:
        raise ExpressionError("always(): the window holds no samples")
    passed = bool(ok.all())
    first = None if passed else float(ctx.t[np.argmin(ok)])
    out = Outcome(passed, first_violation=first)
    sides = limit_sides(cond) if isinstance(cond, Compare) else None
    if sides is not None and not signals(sides[1]):
        measured_side, limit_side, op = sides
        x = np.broadcast_to(np.asarray(evaluate(measured_side, ctx), dtype=float), ctx.t.shape)
        defined = x[~np.isnan(x)]
        worst = None
        if len(defined):
            worst = float(defined.max() if op in ("<", "<=") else defined.min())
        out.measured, out.limit, out.sense = worst, float(evaluate(limit_side, ctx)), op
    if not passed:
        out.detail = f"first violated at t = {first:.3f} s"
        if sides is not None and math.isnan(float(_at(sides[0], ctx, int(np.argmin(ok))))):
            out.detail += " (undefined there)"
    return out


def _at(node: Node, ctx: WindowContext, i: int) -> float:
    """The value of node at sample i of the window."""
    x = np.broadcast_to(np.asarray(evaluate(node, ctx), dtype=float), ctx.t.shape)
    return float(x[i])


def _eventually(cond: Node, within: float | None, ctx: WindowContext) -> Outcome:
    ok = _condition(cond, ctx)
    sense = None if within is None else "<="
    deadline = ctx.t1 if within is None else min(ctx.t0 + within, ctx.t1)
    if not ok.any():
        return Outcome(
            False, None, within, sense, deadline, "never true in the window", in_seconds=True
        )
    when = float(ctx.t[np.argmax(ok)])
    delay = when - ctx.t0
    passed = within is None or delay <= within + TIME_EPS
    out = Outcome(passed, delay, within, sense, None, f"true at t = {when:.3f} s", True)
    if not passed:
        out.first_violation = deadline
    return out


def _holds_for(cond: Node, duration: float, ctx: WindowContext) -> Outcome:
    ok = _condition(cond, ctx)
    longest = longest_run(ok, ctx.t)
    passed = longest >= duration - TIME_EPS
    out = Outcome(passed, longest, duration, ">=", in_seconds=True)
    out.detail = f"held for at most {longest:.3f} s" if ok.any() else "never true in the window"
    if not passed:
        out.first_violation = ctx.t1
    return out


def longest_run(ok: np.ndarray, t: np.ndarray) -> float:
    """Longest t_j - t_i over stretches where ok holds at every sample i..j (0 if none)."""
    if not ok.any():
        return 0.0
    padded = np.concatenate(([False], ok, [False]))
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    starts, ends = edges[0::2], edges[1::2] - 1
    return float(np.max(t[ends] - t[starts]))


def _settles(x_node: Node, band: float, within: float, ctx: WindowContext) -> Outcome:
    x = np.broadcast_to(np.asarray(evaluate(x_node, ctx), dtype=float), ctx.t.shape)
    ts = settling_time(x, band, ctx.t, ctx.t0)
    passed = ts <= within + TIME_EPS
    out = Outcome(passed, None if math.isinf(ts) else ts, within, "<=", in_seconds=True)
    if not passed:
        late = (ctx.t > ctx.t0 + within + TIME_EPS) & ~(np.abs(x) <= band)
        out.first_violation = float(ctx.t[np.argmax(late)]) if late.any() else ctx.t1
        out.detail = "did not settle in the window" if math.isinf(ts) else ""
    return out


def _raised(alarm: Node, within: float | None, te: float, ctx: WindowContext) -> Outcome:
    active = _condition(alarm, ctx)
    before = active & (ctx.t < te - TIME_EPS)
    if before.any():
        when = float(ctx.t[np.argmax(before)])
        return Outcome(
            False,
            limit=within,
            sense="<=",
            first_violation=when,
            detail=f"active at t = {when:.3f} s, before t = {te:.3f} s",
            in_seconds=True,
        )
    after = active & (ctx.t >= te - TIME_EPS)
    deadline = ctx.t1 if within is None else te + within
    if not after.any():
        return Outcome(
            False,
            limit=within,
            sense="<=",
            first_violation=min(deadline, ctx.t1),
            detail="never raised",
            in_seconds=True,
        )
    delay = float(ctx.t[np.argmax(after)]) - te
    passed = within is None or delay <= within + TIME_EPS
    out = Outcome(passed, delay, within, "<=" if within is not None else None, in_seconds=True)
    out.detail = f"raised {delay:.3f} s after t = {te:.3f} s"
    if not passed:
        out.first_violation = deadline
    return out


__all__ = ["Outcome", "longest_run", "temporal_outcome"]
