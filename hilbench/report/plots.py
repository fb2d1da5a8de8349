"""The report's figures: position and heading, track, velocities, thrust, forces, alarms and
faulted sensors, each from the log columns hilbench.report.signals documents.

Long logs are reduced to a min/max envelope per bucket (hilbench.report.series) so that a
wild point or a spike survives; figures come from a hilbench.report.canvas.Figures.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from numpy.typing import NDArray

from hilbench.report import signals
from hilbench.report.canvas import (
    Figureish,
    Figures,
    Plot,
    Skipped,
    figure_legend,
    mark_events,
    to_png,
)
from hilbench.report.series import (
    MAX_POINTS,
    FloatArray,
    active_intervals,
    circular_mean_deg,
    decimate,
    envelope_indices,
    wrap_degrees,
)
from hilbench.runner.record import EventRecord

STYLE: dict[str, dict[str, object]] = {
    "setpoint": {"color": "black", "linestyle": "--", "linewidth": 1.0, "label": "setpoint"},
    "desired": {"color": "#7f7f7f", "linestyle": "-.", "linewidth": 1.0, "label": "desired"},
    "raw": {"color": "#8a8a8a", "linewidth": 0.7, "label": "measured (raw)"},
    "filtered": {"color": "#2ca02c", "linewidth": 0.8, "label": "measured (processed)"},
    "estimated": {"color": "#1f77b4", "linewidth": 1.0, "label": "estimated"},
    "truth": {"color": "#d62728", "linewidth": 0.9, "label": "true"},
}
ROLE_ORDER = ("raw", "filtered", "truth", "estimated", "desired", "setpoint")

FORCE_TERMS_SHOWN_ELSEWHERE = frozenset({"thrust"})

POSE_LABELS = {
    "north": "north [m]",
    "east": "east [m]",
    "down": "depth [m]",
    "yaw": "heading [deg]",
}
VELOCITY_LABELS = {
    "u": "surge u [m/s]",
    "v": "sway v [m/s]",
    "w": "heave w [m/s]",
    "r": "yaw rate r [deg/s]",
}
FORCE_LABELS = {
    "x": "X [N]",
    "y": "Y [N]",
    "z": "Z [N]",
    "k": "K [N m]",
    "m": "M [N m]",
    "n": "N [N m]",
}


def _line(ax: Axes, t: FloatArray, y: FloatArray, role: str) -> None:
    td, yd = decimate(t, y)
    ax.plot(td, yd, **STYLE[role])  # type: ignore[arg-type]


def _column(frame: dict[str, FloatArray], name: str) -> FloatArray:
    return frame[name]


def dof_figure(
    figs: Figures,
    frame: dict[str, FloatArray],
    dofs: Sequence[str],
    labels: dict[str, str],
    events: Sequence[EventRecord],
    title: str,
) -> Figureish:
    """One row per degree of freedom: desired, raw, processed, estimated and true values."""
    cols = list(frame)
    rows = [(q, signals.roles(cols, q)) for q in dofs]
    rows = [(q, r) for q, r in rows if r]
    if not rows:
        return Skipped(title, "no desired, measured, estimated or true signal in the log")
    fig, axes = figs.stack(len(rows))
    t = frame["t"]
    for ax, (q, found) in zip(axes, rows, strict=True):
        angle = q in signals.ANGLES
        centre = circular_mean_deg(_column(frame, next(iter(found.values())))) if angle else 0.0
        for role in ROLE_ORDER:
            if role not in found:
                continue
            y = _column(frame, found[role])
            if angle:
                y = wrap_degrees(y, centre)
            elif q == "r":
                y = np.degrees(y)
            _line(ax, t, y, role)
        ax.set_ylabel(labels[q], fontsize=7)
        if q == "down":
            ax.invert_yaxis()
    axes[-1].set_xlabel("t [s]", fontsize=7)
    mark_events(axes, events)
    figure_legend(fig, ncol=5)
    return Plot(title, to_png(fig))


def track_figure(figs: Figures, frame: dict[str, FloatArray], title: str) -> Figureish:
    """The track in the north-east plane (east right, north up) with the desired path."""
    cols = list(frame)
    north, east = signals.roles(cols, "north"), signals.roles(cols, "east")
    common = [r for r in ROLE_ORDER if r in north and r in east]
    if not common:
        return Skipped(title, "no north/east pair of signals in the log")
    fig, ax = figs.square()
    for role in common:
        e, n = _column(frame, east[role]), _column(frame, north[role])
        keep = envelope_indices([e, n], MAX_POINTS)  # the same samples of both: points paired
        ax.plot(e[keep], n[keep], **STYLE[role])  # type: ignore[arg-type]
    ax.set_xlabel("east [m]", fontsize=7)
    ax.set_ylabel("north [m]", fontsize=7)
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=6, frameon=False)
    return Plot(title, to_png(fig))


def thrust_figure(
    figs: Figures, frame: dict[str, FloatArray], events: Sequence[EventRecord], title: str
) -> Figureish:
    """Commanded and actual thrust, one row per thruster.

    When the command is not in newtons (say a normalised -1..1), it goes on a right-hand
    axis of its own, so both traces stay readable.
    """
    found = signals.thrusters(frame)
    if not found:
        return Skipped(title, "no cmd.thruster.<id> or thruster.<id>.thrust column in the log")
    fig, axes = figs.stack(len(found), height_in=max(1.8, 1.05 * len(found) + 0.5))
    t = frame["t"]
    for ax, (tid, cols) in zip(axes, found.items(), strict=True):
        actual = cols.get("actual")
        commanded = cols.get("commanded")
        if actual:
            ax.plot(*decimate(t, frame[actual]), color="#1f77b4", linewidth=0.9, label="actual")
        if commanded:
            y = frame[commanded]
            target = ax
            if actual and not _same_scale(y, frame[actual]):
                target = ax.twinx()
                target.tick_params(labelsize=6)
                target.set_ylabel("command", fontsize=6)
                ax.set_zorder(target.get_zorder() + 1)  # the actual thrust on top
                ax.patch.set_visible(False)
            target.plot(
                *decimate(t, y),
                color="#555555",
                linestyle="--",
                linewidth=0.6,
                label="commanded",
            )
        ax.set_ylabel(f"thruster {tid}\n[N]" if actual else f"thruster {tid}", fontsize=7)
    axes[-1].set_xlabel("t [s]", fontsize=7)
    mark_events(axes, events)
    figure_legend(fig, ncol=2)
    return Plot(title, to_png(fig))


def _same_scale(a: FloatArray, b: FloatArray) -> bool:
    pa, pb = np.nanmax(np.abs(a), initial=0.0), np.nanmax(np.abs(b), initial=0.0)
    if pa == 0.0 or pb == 0.0:
        return True
    return 0.2 <= pa / pb <= 5.0


def force_terms(frame: dict[str, FloatArray]) -> dict[str, dict[str, str]]:
    """Axis -> {term: column} of the breakdown: no thrust, nothing zero throughout."""
    out: dict[str, dict[str, str]] = {}
    for axis, terms in signals.forces(frame).items():
        kept = {
            term: col
            for term, col in terms.items()
            if term not in FORCE_TERMS_SHOWN_ELSEWHERE and np.nan_to_num(frame[col]).any()
        }
        if kept:
            out[axis] = kept
    return out


def force_figure(
    figs: Figures, frame: dict[str, FloatArray], events: Sequence[EventRecord], title: str
) -> Figureish:
    """The force breakdown (thesis figures 5.25-5.28): per axis, one line per term.

    The thrust term is left out (the thrust figure shows it per thruster; beside the
    hydrodynamic terms it hides them), as are terms and axes that are zero throughout
    (waves in calm water, heave of a slack umbilical).
    """
    by_axis = force_terms(frame)
    if not by_axis:
        return Skipped(title, "no nonzero force.<term>.<axis> column in the log")
    fig, axes = figs.stack(len(by_axis), height_in=max(1.8, 1.2 * len(by_axis) + 0.5))
    t = frame["t"]
    # one colour per term on every axis, whichever terms an axis has
    names = sorted({term for terms in by_axis.values() for term in terms})
    colour = {term: f"C{i % 10}" for i, term in enumerate(names)}
    for ax, (axis, terms) in zip(axes, by_axis.items(), strict=True):
        for term, col in terms.items():
            ax.plot(*decimate(t, frame[col]), linewidth=0.8, color=colour[term], label=term)
        ax.set_ylabel(FORCE_LABELS[axis], fontsize=7)
    axes[-1].set_xlabel("t [s]", fontsize=7)
    mark_events(axes, events)
    figure_legend(fig, ncol=4)
    return Plot(title, to_png(fig))


def alarm_figure(
    figs: Figures,
    frame: dict[str, FloatArray],
    alarm_columns: dict[str, str],
    events: Sequence[EventRecord],
    title: str,
) -> Figureish:
    """When each alarm (cs.alarm.<name> columns) was active, one bar per alarm."""
    present = {n: c for n, c in alarm_columns.items() if c in frame}
    if not present:
        return Skipped(title, "no alarm was active")
    fig, (ax,) = figs.stack(1, height_in=0.9 + 0.28 * len(present), left=0.24)
    t = frame["t"]
    for row, col in enumerate(present.values()):
        bars = active_intervals(t, frame[col])
        ax.broken_barh(bars, (row - 0.35, 0.7), color="#d62728", alpha=0.8)
    names = [n if len(n) <= 28 else n[:27] + "…" for n in present]
    ax.set_yticks(range(len(present)), names, fontsize=6)
    ax.set_ylim(-0.6, len(present) - 0.4)
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.set_xlabel("t [s]", fontsize=7)
    mark_events([ax], events)
    return Plot(title, to_png(fig))


def _shade(
    ax: Axes,
    t: FloatArray,
    frame: dict[str, FloatArray],
    column: str | None,
    inside: NDArray[np.bool_],
    label: str,
    colour: str,
    invert: bool,
) -> None:
    """Shade the time axis where a status column is nonzero (or zero, with invert)."""
    if column is None or column not in frame:
        return
    x = np.nan_to_num(frame[column][inside])
    on = (x == 0) if invert else (x != 0)
    if on.any():
        ax.fill_between(
            t,
            0,
            1,
            where=on,
            transform=ax.get_xaxis_transform(),
            color=colour,
            alpha=0.35,
            linewidth=0,
            label=label,
        )


def sensor_fault_figure(
    figs: Figures,
    frame: dict[str, FloatArray],
    quantities: dict[str, str],
    valid_column: str | None,
    fault_column: str | None,
    window: tuple[float, float],
    events: Sequence[EventRecord],
    title: str,
) -> Figureish:
    """A faulted sensor's delivered values against the truth, around the fault window.

    The background is shaded where the fault is injected and where the sensor's own
    validity flag is down.
    """
    if not quantities:
        return Skipped(title, "the sensor has no delivered-value column in the log")
    t = frame["t"]
    inside = (t >= window[0]) & (t <= window[1])
    if not inside.any():
        return Skipped(title, "the log holds no samples in the fault window")
    tw = t[inside]
    fig, axes = figs.stack(len(quantities))
    for ax, (col, true_col) in zip(axes, quantities.items(), strict=True):
        angle = signals.is_angle(col)
        y = frame[col][inside]
        yt = frame[true_col][inside]
        if angle:
            centre = circular_mean_deg(yt)
            y = wrap_degrees(y, centre)
            yt = wrap_degrees(yt, centre)
        elif signals.is_rate(col):
            y, yt = np.degrees(y), np.degrees(yt)
        ax.plot(*decimate(tw, yt), **STYLE["truth"])  # type: ignore[arg-type]
        ax.plot(*decimate(tw, y), color="#ff7f0e", linewidth=0.8, label="delivered")
        _shade(ax, tw, frame, fault_column, inside, "fault injected", "#c5b0d5", invert=False)
        _shade(ax, tw, frame, valid_column, inside, "flagged invalid", "#ffbb78", invert=True)
        unit = signals.plot_unit(col)
        ax.set_ylabel(col.split(".", 1)[1] + (f" [{unit}]" if unit else ""), fontsize=7)
    axes[-1].set_xlabel("t [s]", fontsize=7)
    axes[-1].set_xlim(window)
    mark_events(axes, events, window)
    figure_legend(fig, ncol=2)
    return Plot(title, to_png(fig))
