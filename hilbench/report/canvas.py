"""The canvas the report's figures are drawn on: matplotlib's Agg, figures kept per shape.

Figures are built on `matplotlib.figure.Figure` with an Agg canvas, not through pyplot, so
the report leaves no global state behind and needs no display. Every time axis carries the
item's events as numbered markers (E1, E2...), the numbers of the procedure timeline.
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
from PIL import Image

from hilbench.runner.record import EventRecord

WIDTH_IN = 7.0
ROW_IN = 1.45
DPI = 72
PALETTE_COLOURS = 64
MAX_EVENT_MARKERS = 40
TICK_LABEL_SIZE = 7.0
EVENT_COLOUR = "#8c564b"


@dataclass(frozen=True)
class Plot:
    """A drawn figure, ready to embed."""

    title: str
    png_base64: str


@dataclass(frozen=True)
class Skipped:
    """A figure not drawn, and why (the report shows the note in its place)."""

    title: str
    note: str


Figureish = Plot | Skipped


def to_png(fig: Figure) -> str:
    """The figure as base64 PNG with a 64-colour palette.

    A palette PNG is a quarter of the size of a true-colour one and no slower to write, so
    a report with hundreds of figures stays a few megabytes. Octree quantisation is
    deterministic: the same figure gives the same bytes.
    """
    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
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


def _agg_figure(size_in: tuple[float, float]) -> Figure:
    """A figure with its own Agg canvas for good: the canvas keeps its renderer, and text
    metrics are cached per renderer, so a kept figure measures its labels only once."""
    fig = Figure(figsize=size_in, dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def _new_stack(rows: int, height: float, left: float) -> tuple[Figure, list[Axes]]:
    fig = _agg_figure((WIDTH_IN, height))
    fig.subplots_adjust(
        left=left, right=0.93, top=1 - 0.42 / height, bottom=0.42 / height, hspace=0.12
    )
    axes = list(fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])
    for ax in axes:
        _style_axes(ax)
    return fig, axes


def _new_square() -> tuple[Figure, list[Axes]]:
    fig = _agg_figure((4.2, 4.0))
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
        _reset_ticks(ax)
        ax.relim()
        ax.set_autoscale_on(True)


def _style_axes(ax: Axes) -> None:
    """Grid and tick style of a new axes (a reused one keeps them: see _reset_ticks)."""
    _reset_ticks(ax)
    ax.tick_params(labelsize=TICK_LABEL_SIZE)
    ax.grid(True, linewidth=0.3, alpha=0.6)


def _reset_ticks(ax: Axes) -> None:
    """Tick locators and formatters as new, so that a reused axes forgets fixed ticks.

    Few ticks: every tick is several artists, and they dominate the drawing time. The
    label size is restored only where a figure changed it (restyling every tick of every
    axes costs more than drawing a line of data).
    """
    ax.xaxis.set_major_locator(MaxNLocator(nbins=7))
    ax.yaxis.set_major_locator(MaxNLocator(nbins=4))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.yaxis.set_major_formatter(ScalarFormatter())
    for axis in (ax.xaxis, ax.yaxis):
        ticks = axis.majorTicks
        if ticks and ticks[0].label1.get_fontsize() != TICK_LABEL_SIZE:
            axis.set_tick_params(labelsize=TICK_LABEL_SIZE)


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
    shown = shown[:MAX_EVENT_MARKERS]
    if not shown:
        return
    times = [ev.t for _, ev in shown]
    for ax in axes:
        # one collection per axes, not a line per event: an artist each costs as much to
        # set up and draw as the data; zorder 2 draws them over the data lines, as lines
        ax.vlines(
            times,
            0.0,
            1.0,
            transform=ax.get_xaxis_transform(),
            colors=EVENT_COLOUR,
            linestyles=":",
            linewidth=0.8,
            zorder=2,
        )
    top = axes[0]
    for i, ev in shown:
        top.annotate(
            f"E{i}",
            (ev.t, 1.0),
            xycoords=("data", "axes fraction"),
            fontsize=6,
            color=EVENT_COLOUR,
            ha="left",
            va="bottom",
        )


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
