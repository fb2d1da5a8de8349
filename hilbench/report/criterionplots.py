"""One figure per acceptance criterion: the judged signal, its limit, and its window.

A criterion is written in the criteria language (hilbench.scenario.criteria), e.g.

    rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 0.3 m

and the figure shows what the verdict was taken on: the signal inside the reduction (here
the horizontal distance to the setpoint) over the whole log, the window the criterion was
judged over shaded, the limit as a line, and for a reduction that is not a bound on every
sample (rms, mean, std, integral) the measured value drawn across the window beside it.
The temporal forms draw their condition's signal (always, eventually, holds_for), their
band (settles, settling_time) or the alarm (raised). The figure reads the expression from
the record and the signals from the log; it never re-judges: the verdict is the record's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from matplotlib.axes import Axes

from hilbench.report.canvas import (
    LABEL_SIZE,
    TICK_LABEL_SIZE,
    Figureish,
    Figures,
    Plot,
    Skipped,
    figure_legend,
    mark_events,
    to_svg,
)
from hilbench.report.rundir import ItemLog
from hilbench.report.series import decimate
from hilbench.runner.record import CriterionResult, EventRecord, ItemRecord
from hilbench.scenario.evaluate import RowContext, WindowContext, evaluate
from hilbench.scenario.expression import event_times, parse_expression
from hilbench.scenario.functions import REDUCTIONS, limit_sides, signals
from hilbench.scenario.syntax import Binary, Call, Compare, Name, Node, Num, Unary
from hilbench.scenario.tokens import ExpressionError
from hilbench.scenario.units import UNITS

BOUND_REDUCTIONS = frozenset({"max", "min", "final"})  # the limit bounds the samples too
MAX_CRITERION_FIGURES = 8  # per item; the criteria table lists them all
WINDOW_COLOUR = "#2ca02c"
LIMIT_COLOUR = "#d62728"
FAULT_COLOUR = "#9467bd"


@dataclass(frozen=True)
class Judged:
    """What a criterion's figure draws: a per-sample signal and the lines beside it."""

    node: Node  # the signal, one value per sample
    form: str  # "max", "rms", "always", "settles", "raised", ...
    limit: float | None = None  # SI, the limit as written
    band: float | None = None  # SI, settles / settling_time: |x| within band
    due: float | None = None  # s after the window start: settles' within


def judged_signals(expression: str) -> list[Judged]:
    """The drawable parts of a criterion, in the order written (`and`/`or` give several)."""
    try:
        node = parse_expression(expression).node
    except ExpressionError:
        return []
    return _parts(node)


def _parts(node: Node) -> list[Judged]:
    if isinstance(node, Binary) and node.op in ("and", "or"):
        return _parts(node.left) + _parts(node.right)
    if isinstance(node, Unary) and node.op == "not":
        return _parts(node.operand)
    if isinstance(node, Call):
        return _temporal(node)
    if isinstance(node, Compare):
        sides = limit_sides(node)
        if sides is None:
            return []
        measured, limit_node, _ = sides
        limit = _constant(limit_node)
        if isinstance(measured, Call) and measured.func in REDUCTIONS and measured.args:
            if measured.func == "settling_time" and len(measured.args) > 1:
                band = _constant(measured.args[1])
                return [Judged(measured.args[0], "settling_time", band=band)]
            if measured.func == "baseline":
                return []
            return [Judged(measured.args[0], measured.func, limit=limit)]
        if not signals(measured):
            return []
        reduced = _first_reduction(measured)
        return [Judged(reduced.args[0], reduced.func)] if reduced is not None else []
    return []


def _temporal(call: Call) -> list[Judged]:
    args = {**dict(zip(("first", "second"), call.args, strict=False)), **dict(call.kwargs)}
    first = args.get("first")
    if first is None:
        return []
    if call.func in ("always", "eventually", "holds_for"):
        sides = limit_sides(first) if isinstance(first, Compare) else None
        if sides is not None and signals(sides[0]):
            return [Judged(sides[0], call.func, limit=_constant(sides[1]))]
        if isinstance(first, Name):
            return [Judged(first, call.func)]
        return []
    if call.func == "settles":
        band = _constant(args["second"]) if "second" in args else None
        within = args.get("within")
        if within is None and len(call.args) > 2:
            within = call.args[2]
        return [Judged(first, "settles", band=band, due=_constant(within) if within else None)]
    if call.func == "raised" and isinstance(first, Name):
        return [Judged(first, "raised")]
    return []


def _first_reduction(node: Node) -> Call | None:
    if isinstance(node, Call) and node.func in REDUCTIONS and node.args:
        return node
    for child in _children(node):
        if (found := _first_reduction(child)) is not None:
            return found
    return None


def _children(node: Node) -> list[Node]:
    if isinstance(node, Binary | Compare):
        return [node.left, node.right]
    if isinstance(node, Unary):
        return [node.operand]
    if isinstance(node, Call):
        return [*node.args, *(v for _, v in node.kwargs)]
    return []


def _constant(node: Node) -> float | None:
    if signals(node):
        return None
    try:
        value = evaluate(node, RowContext({}, 0.0))
    except ExpressionError:
        return None
    return float(value) if isinstance(value, int | float) and math.isfinite(value) else None


def _text_unit(node: Node) -> str | None:
    """The unit written on a number in the expression (`3 m` -> m), if any."""
    if isinstance(node, Num):
        return node.unit
    for child in _children(node):
        if (u := _text_unit(child)) is not None:
            return u
    return None


def needed_columns(criteria: Sequence[CriterionResult]) -> list[str]:
    """The log columns the criterion figures read."""
    out: list[str] = []
    for c in criteria[:MAX_CRITERION_FIGURES]:
        for j in judged_signals(c.expression):
            out += sorted(signals(j.node) - {"t"})
    return list(dict.fromkeys(out))


def _display_unit(c: CriterionResult, j: Judged) -> tuple[str, float]:
    """The unit the signal is drawn in and the SI factor of that unit: the criterion's
    report unit, unless it reports a time (a settling time) and the signal is not one."""
    unit = c.unit
    if unit in UNITS and UNITS[unit].dimension != "time":
        return unit, UNITS[unit].factor
    written = _text_unit(j.node) if j.band is None else None
    for candidate in (written, _band_unit(c)):
        if candidate and candidate in UNITS and UNITS[candidate].dimension != "time":
            return candidate, UNITS[candidate].factor
    return "", 1.0


def _band_unit(c: CriterionResult) -> str | None:
    try:
        node = parse_expression(c.expression).node
    except ExpressionError:
        return None
    if isinstance(node, Call) and node.func == "settles" and len(node.args) > 1:
        return _text_unit(node.args[1])
    if isinstance(node, Compare) and isinstance(node.left, Call) and len(node.left.args) > 1:
        return _text_unit(node.left.args[1])
    return None


def criterion_figure(
    figs: Figures,
    log: pd.DataFrame,
    c: CriterionResult,
    events: Sequence[EventRecord],
    faults: Sequence[tuple[str, float, float]],
    title: str,
) -> Figureish | None:
    """The criterion's signal with its limit and window, or None when nothing is drawable
    (a criterion on events only)."""
    parts = judged_signals(c.expression)
    if not parts:
        return None
    try:
        ctx = WindowContext.of(log, event_times(events), None, None)
        values = [np.asarray(evaluate(j.node, ctx), dtype=np.float64) for j in parts]
    except (ExpressionError, TypeError, ValueError) as exc:
        return Skipped(title, f"its signal could not be drawn ({exc})")
    t = ctx.t
    fig, axes = figs.stack(len(parts), height_in=1.0 + 1.25 * len(parts), left=0.11)
    for ax, j, y in zip(axes, parts, values, strict=True):
        unit, factor = _display_unit(c, j)
        if y.shape != t.shape:
            y = np.full(t.shape, float(y) if y.size == 1 else np.nan)
        y = y / factor
        _shade_faults(ax, faults)
        if c.window is not None:
            t0, t1 = c.window
            ax.axvspan(t0, t1, color=WINDOW_COLOUR, alpha=0.12, linewidth=0, label="window")
        ax.plot(*decimate(t, y), color="#1f77b4", linewidth=0.9, label="judged signal")
        _limit_lines(ax, c, j, factor, unit)
        shown = f" [{unit}]" if unit else ""
        ax.set_ylabel(_short_label(j) + shown, fontsize=LABEL_SIZE)
    axes[-1].set_xlabel("t [s]", fontsize=LABEL_SIZE)
    if len(t):
        axes[-1].set_xlim(float(t[0]), float(t[-1]))
    mark_events(axes, events)
    figure_legend(fig, ncol=4)
    return Plot(title, to_svg(fig))


def _short_label(j: Judged) -> str:
    names = sorted(signals(j.node) - {"t"})
    if len(names) == 1 and isinstance(j.node, Name):
        return names[0] if len(names[0]) <= 24 else "…" + names[0][-23:]
    return "judged signal"


def _limit_lines(ax: Axes, c: CriterionResult, j: Judged, factor: float, unit: str) -> None:
    u = f" {unit}" if unit else ""
    op = c.sense or "≤"
    t0, t1 = c.window if c.window is not None else ax.get_xlim()
    if j.limit is not None and math.isfinite(j.limit):
        lim = j.limit / factor
        bound = j.form in BOUND_REDUCTIONS or j.form in ("always", "eventually", "holds_for")
        what = "limit" if bound else f"limit on {j.form}"
        ax.hlines(
            lim,
            t0,
            t1,
            colors=LIMIT_COLOUR,
            linestyles="--",
            linewidth=1.1,
            label=f"{what} {op} {lim:.4g}{u}",
            zorder=4,
        )
        if not bound and c.measured is not None and unit == c.unit:
            ax.hlines(
                c.measured,
                t0,
                t1,
                colors="#ff7f0e",
                linewidth=1.1,
                label=f"measured {j.form} = {c.measured:.4g}{u}",
                zorder=4,
            )
    if j.band is not None and math.isfinite(j.band):
        band = j.band / factor
        ax.axhline(
            band, color=LIMIT_COLOUR, linestyle="--", linewidth=1.0, label=f"band ±{band:.4g}{u}"
        )
        low = ax.dataLim.y0
        if j.form in ("settles", "settling_time") and math.isfinite(low) and low < 0:
            ax.axhline(-band, color=LIMIT_COLOUR, linestyle="--", linewidth=1.0)
    if j.due is not None and c.window is not None:
        ax.axvline(
            c.window[0] + j.due,
            color=LIMIT_COLOUR,
            linestyle="-.",
            linewidth=1.0,
            label=f"due ({j.due:g} s)",
        )
    if c.first_violation is not None:
        ax.axvline(c.first_violation, color="black", linewidth=1.0, label="first violation")
    ax.tick_params(labelsize=TICK_LABEL_SIZE)


def _shade_faults(ax: Axes, faults: Sequence[tuple[str, float, float]]) -> None:
    """Each fault window shaded and named at its start, below the event labels."""
    for k, (sensor, start, end) in enumerate(faults):
        ax.axvspan(
            start,
            end,
            color=FAULT_COLOUR,
            alpha=0.12,
            linewidth=0,
            label="fault injected" if k == 0 else None,
        )
        ax.annotate(
            f"{sensor} fault",
            (start, 0.02),
            xycoords=("data", "axes fraction"),
            xytext=(2, 0),
            textcoords="offset points",
            fontsize=TICK_LABEL_SIZE - 1,
            color=FAULT_COLOUR,
            va="bottom",
        )


OVERLAY_COLOURS = ("#1f77b4", "#d62728")


def overlay_figure(
    figs: Figures,
    runs: Sequence[tuple[str, ItemLog, ItemRecord, CriterionResult]],
    title: str,
) -> Figureish | None:
    """One criterion's judged signal from several runs on one axes (regression compare),
    each with its own window and limit; None when the criterion has no signal to draw."""
    parts = judged_signals(runs[0][3].expression)
    if not parts:
        return None
    j = parts[0]
    fig, (ax,) = figs.stack(1, height_in=2.4, left=0.11)
    unit, factor = _display_unit(runs[0][3], j)
    for (label, log, item, c), colour in zip(runs, OVERLAY_COLOURS, strict=False):
        columns = sorted(signals(j.node) - {"t"})
        if any(col not in log.columns for col in columns):
            return Skipped(title, f"the log of {label} lacks {', '.join(columns)}")
        try:
            frame = log.read(["t", *columns])
            ctx = WindowContext.of(frame, event_times(item.events), None, None)
            y = np.asarray(evaluate(j.node, ctx), dtype=np.float64)
        except (ExpressionError, TypeError, ValueError, OSError) as exc:
            return Skipped(title, f"its signal could not be drawn for {label} ({exc})")
        if y.shape != ctx.t.shape:
            continue
        ax.plot(*decimate(ctx.t, y / factor), color=colour, linewidth=0.9, label=label)
        if c.window is not None:
            ax.axvspan(*c.window, color=colour, alpha=0.06, linewidth=0)
        if c.limit is not None and j.limit is not None:
            lo, hi = c.window if c.window is not None else (float(ctx.t[0]), float(ctx.t[-1]))
            ax.hlines(
                j.limit / factor,
                lo,
                hi,
                colors=colour,
                linestyles="--",
                linewidth=1.0,
                label=f"limit {label.split()[0]} {c.sense} {j.limit / factor:.4g}"
                + (f" {unit}" if unit else ""),
            )
        if c.measured is not None and j.form not in BOUND_REDUCTIONS and unit == c.unit:
            lo, hi = c.window if c.window is not None else (float(ctx.t[0]), float(ctx.t[-1]))
            ax.hlines(c.measured, lo, hi, colors=colour, linewidth=0.8, linestyles=":")
    ax.set_ylabel(_short_label(j) + (f" [{unit}]" if unit else ""), fontsize=LABEL_SIZE)
    ax.set_xlabel("t [s]", fontsize=LABEL_SIZE)
    figure_legend(fig, ncol=4)
    return Plot(title, to_svg(fig))
