"""The canvas the report's figures are drawn on: matplotlib, written out as SVG.

Figures are built on `matplotlib.figure.Figure` with an Agg canvas (for text metrics), not
through pyplot, so the report leaves no global state behind and needs no display; they are
written with matplotlib's SVG backend, text kept as text, so that they stay sharp on paper
and their labels can be searched. Every time axis carries the item's events as numbered
markers (E1, E2...), the numbers of the procedure timeline, staggered so that they never
overlap.
"""

from __future__ import annotations

import io
import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from markupsafe import Markup
from matplotlib import rc_context
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator, ScalarFormatter

from hilbench.runner.record import EventRecord

WIDTH_IN = 7.0  # inches: the text width of an A4 page with 20 mm margins is 6.7 in
ROW_IN = 1.6
DPI = 72
MAX_EVENT_MARKERS = 40
TICK_LABEL_SIZE = 8.0  # points, at the figure's printed size (legible on A4)
LABEL_SIZE = 8.5
EVENT_COLOUR = "#8c564b"
SVG_RC: dict[str, Any] = {
    "svg.fonttype": "none",  # text as <text>, not outlines: a third of the size, searchable
    "svg.hashsalt": "hilbench",  # ids from the content: the same figure, the same bytes
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],  # the font metrics come from; one name per text
}


@dataclass(frozen=True)
class Plot:
    """A drawn figure, ready to embed inline: vector, its text searchable in the page."""

    title: str
    svg: str  # an <svg> element, made by to_svg from the bench's own drawing

    def inline(self, name: str) -> Markup:
        """The SVG for the page, its ids prefixed with `name` (unique within the page);
        matplotlib escapes every text it writes into the SVG."""
        prefix = re.sub(r"[^A-Za-z0-9_-]", "-", name) + "-"
        return Markup(self.svg.replace(ID_PLACEHOLDER, prefix))


@dataclass(frozen=True)
class Skipped:
    """A figure not drawn, and why (the report shows the note in its place)."""

    title: str
    note: str


Figureish = Plot | Skipped


def to_svg(fig: Figure) -> str:
    """The figure as an SVG element to put inline in the page.

    Deterministic: no date, ids from a fixed salt and the content (so two figures share an
    id only for the same definition, which keeps inline figures apart). Coordinates are
    rounded to 0.1 pt (0.04 mm on paper), the XML prolog, metadata and comments dropped:
    a third of matplotlib's bytes.
    """
    buf = io.BytesIO()
    with rc_context(SVG_RC):  # type: ignore[arg-type]
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None})
    text = buf.getvalue().decode("utf-8")
    text = text[text.index("<svg") :]
    text = _INDENT.sub("\n", _SVG_DROP.sub("", text))
    # inline in HTML the namespaces are implied, and SVG 2 spells xlink:href as href
    text = _NAMESPACE.sub("", text).replace("xlink:href=", "href=")
    text = _SVG_GEOMETRY.sub(_rounded_attribute, _GROUP_ID.sub("<g>", text))
    return _own_ids(text)


ID_PLACEHOLDER = "FIGURE-ID-"


def _own_ids(svg: str) -> str:
    """The figure's ids (clip paths, marker shapes) prefixed with a placeholder that the
    page replaces with the figure's own name (Plot.inline): figures inline in one page
    never share an id."""
    tag = ID_PLACEHOLDER
    svg = _ID.sub(lambda m: f'id="{tag}{m.group(1)}"', svg)
    return _ID_REF.sub(lambda m: f"{m.group(1)}#{tag}{m.group(2)}", svg)


_NAMESPACE = re.compile(r'\s+xmlns(:xlink)?="[^"]*"')
_GROUP_ID = re.compile(r'<g id="[^"]*">')  # matplotlib's labels of its groups, unreferenced
_ID = re.compile(r'\bid="([^"]+)"')
_ID_REF = re.compile(r'(url\(|href=")#([^)"]+)')


_SVG_DROP = re.compile(r"<!--.*?-->\s*|\s*<metadata>.*?</metadata>", re.S)
_SVG_GEOMETRY = re.compile(r'\b(d|x|y|x1|x2|y1|y2|width|height|transform|points)="([^"]*)"')
_INDENT = re.compile(r"\n[ \t]+")
_SPACES = re.compile(r"\s+")
_IMPLICIT_L = re.compile(r"(?<=\d) L (?=[-\d])")
_LONG_DECIMAL = re.compile(r"(-?\d+\.\d)\d+")


def _rounded_attribute(m: re.Match[str]) -> str:
    value = _LONG_DECIMAL.sub(_round_1, m.group(2))
    if m.group(1) == "d":  # one line; after M or L, further pairs are implicit line-tos
        value = _IMPLICIT_L.sub(" ", _SPACES.sub(" ", value).strip())
    return f'{m.group(1)}="{value}"'


def _round_1(m: re.Match[str]) -> str:
    text = f"{float(m.group(0)):.1f}".removesuffix(".0")
    return "0" if text == "-0" else text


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
    fig = _agg_figure((6.4, 4.2))  # the legend to the right of the plot, not over the track
    fig.subplots_adjust(left=0.1, right=0.64, top=0.97, bottom=0.12)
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
    Events closer together than a label are labelled once ("E2, E3"), and the labels are
    staggered over EVENT_LEVELS rows inside the top axes so that no two overlap.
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
    lo, hi = top.get_xlim()
    fig_width_pt = WIDTH_IN * 72.0 * top.get_position().width
    for t, text, level in event_labels([(i, ev.t) for i, ev in shown], (lo, hi), fig_width_pt):
        top.annotate(
            text,
            (t, 1.0 - EVENT_LEVEL_STEP * level),
            xycoords=("data", "axes fraction"),
            xytext=(1.5, -1.5),
            textcoords="offset points",
            fontsize=EVENT_LABEL_SIZE,
            color=EVENT_COLOUR,
            ha="left",
            va="top",
            bbox={"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.8},
            zorder=5,
        )


EVENT_LABEL_SIZE = 7.0  # points
EVENT_LEVELS = 3
EVENT_LEVEL_STEP = 0.16  # axes fraction between label rows
_CHAR_PT = 0.62 * EVENT_LABEL_SIZE  # a digit's advance in DejaVu Sans, about 0.6 em


def event_labels(
    numbered: Sequence[tuple[int, float]], xlim: tuple[float, float], width_pt: float
) -> list[tuple[float, str, int]]:
    """(t, text, row) of each label: events that a label's width would not separate are
    joined ("E2, E3"), and each label goes to the first row where it clears the previous
    one (or, when every row is taken, the row that frees first)."""
    span = (xlim[1] - xlim[0]) or 1.0
    per_pt = span / max(width_pt, 1.0)  # data units per point
    groups: list[tuple[float, list[int]]] = []
    for i, t in sorted(numbered, key=lambda p: (p[1], p[0])):
        if groups and t - groups[-1][0] < 3.0 * _CHAR_PT * per_pt:
            groups[-1][1].append(i)
        else:
            groups.append((t, [i]))
    ends = [-math.inf] * EVENT_LEVELS
    out: list[tuple[float, str, int]] = []
    for t, ids in groups:
        text = _label_text(ids)
        width = (len(text) * _CHAR_PT + 4.0) * per_pt
        level = next((k for k, e in enumerate(ends) if e <= t), None)
        if level is None:
            level = min(range(EVENT_LEVELS), key=lambda k: ends[k])
        ends[level] = t + width
        out.append((t, text, level))
    return out


def _label_text(ids: list[int]) -> str:
    if len(ids) > 2 and ids == list(range(ids[0], ids[-1] + 1)):
        return f"E{ids[0]}–E{ids[-1]}"
    return ", ".join(f"E{i}" for i in ids)


def figure_legend(fig: Figure, ncol: int) -> None:
    """One legend above the axes, each label once (twin axes included)."""
    seen: dict[str, Artist] = {}
    for ax in fig.axes:
        handles, names = ax.get_legend_handles_labels()
        for h, n in zip(handles, names, strict=True):
            seen.setdefault(n, h)
    fig.legend(
        list(seen.values()),
        list(seen),
        loc="upper center",
        ncol=ncol,
        fontsize=LABEL_SIZE,
        frameon=False,
    )
