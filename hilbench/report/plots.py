"""The report's figures, drawn with matplotlib's Agg canvas and embedded as base64 PNG.

Figures are built on `matplotlib.figure.Figure` with an Agg canvas, not through pyplot, so
the report leaves no global state behind and needs no display. Long logs are reduced to a
min/max envelope per bucket (`decimate`) so that a wild point or a spike survives the
reduction. Every time axis carries the item's events as numbered markers (E1, E2...), the
numbers of the procedure timeline.

Which columns each figure reads is documented in hilbench.report.signals.
"""

from __future__ import annotations

import base64
import io
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator, ScalarFormatter
from numpy.typing import NDArray
from PIL import Image

from hilbench.report import signals
from hilbench.runner.record import EventRecord

FloatArray = NDArray[np.float64]

MAX_POINTS = 1000  # per line, about two per pixel column; the envelope keeps min and max
WIDTH_IN = 7.0
ROW_IN = 1.45
DPI = 72
PALETTE_COLOURS = 64
MAX_EVENT_MARKERS = 40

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


@dataclass(frozen=True)
class Plot:
    title: str
    png_base64: str


@dataclass(frozen=True)
class Skipped:
    title: str
    note: str


Figureish = Plot | Skipped


def envelope_indices(series: Sequence[FloatArray], max_points: int) -> NDArray[np.intp]:
    """Sample indices, in order, keeping each bucket's min and max of every series.

    The same indices serve all series, so points of several series stay paired (a track's
    north with its east), and a lone wild point in any of them survives the reduction.
    """
    n = len(series[0])
    if n <= max_points:
        return np.arange(n)
    buckets = max(1, max_points // (2 * len(series)))
    b = math.ceil(n / buckets)
    base = np.arange(buckets) * b
    picked = []
    for y in series:
        yp = np.concatenate([y, np.full(buckets * b - n, np.nan)]).reshape(buckets, b)
        nan = np.isnan(yp)
        picked.append(base + np.where(nan, np.inf, yp).argmin(axis=1))
        picked.append(base + np.where(nan, -np.inf, yp).argmax(axis=1))
    return np.unique(np.minimum(np.concatenate(picked), n - 1))


def decimate(
    t: FloatArray, y: FloatArray, max_points: int = MAX_POINTS
) -> tuple[FloatArray, FloatArray]:
    """At most about max_points samples: the min and the max of each bucket, in time order."""
    keep = envelope_indices([y], max_points)
    return t[keep], y[keep]


def wrap_degrees(y_rad: FloatArray, centre_deg: float) -> FloatArray:
    """Angle in degrees within centre ± 180, with NaN breaks where it wraps.

    Keeping the band centred on the typical heading avoids the 0/360 jumps of a heading
    that hovers around north (the artefact the thesis notes under figure 5.32).
    """
    deg = np.degrees(y_rad)
    w = (deg - centre_deg + 180.0) % 360.0 - 180.0 + centre_deg
    jumps = np.abs(np.diff(w)) > 180.0
    if not jumps.any():
        return w
    out = w.copy()
    out[1:][jumps] = np.nan
    return out


def circular_mean_deg(y_rad: FloatArray) -> float:
    finite = y_rad[np.isfinite(y_rad)]
    if finite.size == 0:
        return 0.0
    return math.degrees(math.atan2(np.sin(finite).mean(), np.cos(finite).mean()))


def to_png(fig: Figure) -> str:
    """The figure as base64 PNG with a 64-colour palette.

    A palette PNG is a quarter of the size of a true-colour one and no slower to write, so
    a report with hundreds of figures stays a few megabytes. Octree quantisation is
    deterministic: the same figure gives the same bytes.
    """
    canvas = FigureCanvasAgg(fig)
    fig.set_dpi(DPI)
    canvas.draw()
    image = Image.fromarray(np.asarray(canvas.buffer_rgba())).convert("RGB")
    buf = io.BytesIO()
    image.quantize(PALETTE_COLOURS, method=Image.Quantize.FASTOCTREE).save(buf, format="png")
    return base64.b64encode(buf.getvalue()).decode("ascii")


class Figures:
    """Where a plot gets its figure: a fresh one, or one kept from the previous item.

    Creating axes and their ticks is about half the cost of a figure, so a report keeps
    one figure per shape (`reuse=True`) and replaces only what is drawn in it. A reused
    figure renders to the same PNG bytes as a fresh one (tests/report/test_plots.py).
    """

    def __init__(self, reuse: bool = False) -> None:
        self.reuse = reuse
        self._kept: dict[tuple[object, ...], tuple[Figure, list[Axes]]] = {}

    def stack(
        self, rows: int, height_in: float | None = None, left: float = 0.1
    ) -> tuple[Figure, list[Axes]]:
        """Stacked axes sharing the time axis, with fixed margins.

        Fixed margins rather than a layout engine: constrained layout costs a second full
        draw per figure.
        """
        height = height_in or max(1.8, ROW_IN * rows + 0.6)
        return self._get(("stack", rows, height, left), lambda: _new_stack(rows, height, left))

    def square(self) -> tuple[Figure, Axes]:
        fig, axes = self._get(("square",), _new_square)
        return fig, axes[0]

    def _get(
        self, key: tuple[object, ...], make: Callable[[], tuple[Figure, list[Axes]]]
    ) -> tuple[Figure, list[Axes]]:
        if not self.reuse:
            return make()
        if key in self._kept:
            fig, axes = self._kept[key]
            _clear(fig, axes)
        else:
            fig, axes = self._kept[key] = make()
        return fig, axes


def _new_stack(rows: int, height: float, left: float) -> tuple[Figure, list[Axes]]:
    fig = Figure(figsize=(WIDTH_IN, height))
    fig.subplots_adjust(
        left=left, right=0.93, top=1 - 0.42 / height, bottom=0.42 / height, hspace=0.12
    )
    axes = list(fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])
    for ax in axes:
        _style_axes(ax)
    return fig, axes


def _new_square() -> tuple[Figure, list[Axes]]:
    fig = Figure(figsize=(4.2, 4.0))
    fig.subplots_adjust(left=0.16, right=0.97, top=0.97, bottom=0.12)
    ax = fig.subplots()
    _style_axes(ax)
    return fig, [ax]


def _clear(fig: Figure, axes: list[Axes]) -> None:
    """Back to the state of a new figure: no data, labels, legends, twins or fixed limits."""
    for extra in [a for a in fig.axes if a not in axes]:
        fig.delaxes(extra)
    for legend in list(fig.legends):
        legend.remove()
    for ax in axes:
        for artist in [*ax.lines, *ax.collections, *ax.texts, *ax.patches]:
            artist.remove()
        if ax.legend_ is not None:
            ax.legend_.remove()
        ax.set_xlabel("")
        ax.set_ylabel("")
        ax.set_aspect("auto")
        ax.yaxis.set_inverted(False)
        ax.set_zorder(0)
        ax.patch.set_visible(True)
        _style_axes(ax)
        ax.relim()
        ax.set_autoscale_on(True)


def _style_axes(ax: Axes) -> None:
    # Few ticks: every tick is several artists, and they dominate the drawing time.
    # Locators and formatters are set explicitly, so that a reused axes forgets fixed ticks.
    ax.xaxis.set_major_locator(MaxNLocator(nbins=7))
    ax.yaxis.set_major_locator(MaxNLocator(nbins=4))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.yaxis.set_major_formatter(ScalarFormatter())
    ax.tick_params(labelsize=7)
    ax.grid(True, linewidth=0.3, alpha=0.6)


def mark_events(
    axes: Sequence[Axes],
    events: Sequence[EventRecord],
    window: tuple[float, float] = (-math.inf, math.inf),
) -> None:
    """A dotted vertical line per event on every axis, numbered on the top axis.

    Numbers follow the item's whole timeline, also when a window shows only some events.
    At most MAX_EVENT_MARKERS are drawn (a long series of faults would bury the data);
    the timeline table lists them all.
    """
    shown = [(i, ev) for i, ev in enumerate(events, start=1) if window[0] <= ev.t <= window[1]]
    for i, ev in shown[:MAX_EVENT_MARKERS]:
        for ax in axes:
            ax.axvline(ev.t, color="#8c564b", linestyle=":", linewidth=0.8)
        top = axes[0]
        top.annotate(
            f"E{i}",
            (ev.t, 1.0),
            xycoords=("data", "axes fraction"),
            fontsize=6,
            color="#8c564b",
            ha="left",
            va="bottom",
        )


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


def figure_legend(fig: Figure, ncol: int) -> None:
    """One legend above the axes, each label once (twin axes included)."""
    seen: dict[str, Artist] = {}
    for ax in fig.axes:
        handles, names = ax.get_legend_handles_labels()
        for h, n in zip(handles, names, strict=True):
            seen.setdefault(n, h)
    fig.legend(
        list(seen.values()), list(seen), loc="upper center", ncol=ncol, fontsize=7, frameon=False
    )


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


def active_intervals(t: FloatArray, active: FloatArray) -> list[tuple[float, float]]:
    """(start, duration) of each stretch where the signal is nonzero; open ends run to t[-1]."""
    on = np.nan_to_num(active) != 0
    if not on.any():
        return []
    edges = np.diff(np.concatenate([[False], on, [False]]).astype(np.int8))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    ends = np.where(stops < len(t), t[np.minimum(stops, len(t) - 1)], t[-1])
    return [(float(t[a]), float(e - t[a])) for a, e in zip(starts, ends, strict=True)]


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
