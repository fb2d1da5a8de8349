"""The report's figures: position and heading, track, velocities, thrust, forces, alarms and
faulted sensors, each from the log columns hilbench.report.signals documents.

Long logs are reduced to a min/max envelope per bucket (hilbench.report.series) so that a
wild point or a spike survives; figures come from a hilbench.report.canvas.Figures.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib import rc_context
from matplotlib.axes import Axes
from numpy.typing import NDArray

from hilbench.report import signals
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
from hilbench.report.series import (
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
    "raw": {
        "color": "#6f6f6f",
        "linestyle": "none",
        "marker": ".",
        "markersize": 2.2,
        "label": "measured (raw, at its samples)",
    },
    "filtered": {"color": "#2ca02c", "linewidth": 0.8, "label": "measured (processed)"},
    "estimated": {"color": "#1f77b4", "linewidth": 1.0, "label": "estimated"},
    "truth": {"color": "#d62728", "linewidth": 0.9, "label": "true (plant)"},
    "path": {"color": "black", "linestyle": "--", "linewidth": 1.0, "label": "planned path"},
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


MAX_MARKERS = 400  # per series: at 0.5 mm apart on paper markers are a cloud already
MAX_TRACK_POINTS = 500  # per line of the track, whose axes are half the width of the others


def _samples(ax: Axes, t: FloatArray, y: FloatArray, rows: NDArray[np.intp], role: str) -> None:
    """A sensor's values as markers at its sample times only: a dropout is a visible gap."""
    keep = rows[envelope_indices([y[rows]], MAX_MARKERS)] if rows.size else rows
    dots(ax, t[keep], y[keep], **STYLE[role])  # type: ignore[arg-type]


def dots(ax: Axes, x: FloatArray, y: FloatArray, **style: object) -> None:
    """Round markers drawn as one path of zero-length strokes with round caps: in SVG a
    quarter of the bytes of matplotlib's one <use> element per marker."""
    style = dict(style)
    size = float(style.pop("markersize", 2.5))  # type: ignore[arg-type]
    style.pop("marker", None)
    label = style.pop("label", None)
    style["linestyle"] = "-"
    if label is not None:  # the legend shows a marker, not the strokes
        proxy = {k: v for k, v in style.items() if k == "color"}
        ax.plot([], [], linestyle="none", marker="o", markersize=size, label=label, **proxy)  # type: ignore[arg-type]
    n = x.size
    xs, ys = np.full(3 * n, np.nan), np.full(3 * n, np.nan)
    xs[0::3], xs[1::3], ys[0::3], ys[1::3] = x, x, y, y
    with rc_context({"path.simplify": False}):  # simplifying would drop zero-length strokes
        ax.plot(xs, ys, linewidth=size, solid_capstyle="round", **style)  # type: ignore[arg-type]


def _column(frame: dict[str, FloatArray], name: str) -> FloatArray:
    return frame[name]


def sample_rows(frame: dict[str, FloatArray], column: str) -> NDArray[np.intp]:
    """The log rows where a sensor delivered: the recorder holds a sensor's last message
    between deliveries, so a sample is a row where its value, or its true value at the
    sensor (`<column>_true`, which moves with every message, also a frozen one), changed."""
    y = frame[column]
    n = y.size
    if n == 0:
        return np.empty(0, dtype=np.intp)
    changed = np.zeros(n, dtype=bool)
    for c in (column, f"{column}_true"):
        if c in frame:
            v = frame[c]
            prev = np.concatenate([[np.nan], v[:-1]])
            changed |= ~((v == prev) | (np.isnan(v) & np.isnan(prev)))
    return np.flatnonzero(changed & np.isfinite(y))


def setpoint_series(frame: dict[str, FloatArray], q: str, column: str) -> FloatArray:
    """The operator's setpoint, and in path mode (cmd.path.leg defined) the nearest point of
    the planned path instead: there the DP setpoint is no longer what is commanded."""
    y = frame[column]
    path = f"cmd.path.{q}"
    if path in frame and "cmd.path.leg" in frame:
        on_path = np.isfinite(frame["cmd.path.leg"])
        if on_path.any():
            y = np.where(on_path, frame[path], y)
    return y


PADDING = 0.06  # of the span, above and below the data
MIN_SPAN = {"north": 0.5, "east": 0.5, "down": 0.5, "yaw": 2.0}  # m, deg: noise is not drawn huge
ROBUST_ROLES = ("estimated", "desired", "filtered")  # may start at 0 before the system runs


def data_limits(
    exact: Sequence[FloatArray], robust: Sequence[FloatArray], min_span: float
) -> tuple[float, float] | None:
    """The y range of the data: every value of `exact` (truth, setpoint, sensors: a wild
    point stays in view), the 0.5-99.5 % range of `robust` (the control system's signals,
    whose first sample is 0 before it has run: that zero would squash a depth axis)."""
    lows, highs = [], []
    for y in exact:
        f = y[np.isfinite(y)]
        if f.size:
            lows.append(float(f.min()))
            highs.append(float(f.max()))
    for y in robust:
        f = y[np.isfinite(y)]
        if f.size:
            lo, hi = np.percentile(f, [0.5, 99.5])
            lows.append(float(lo))
            highs.append(float(hi))
    if not lows:
        return None
    lo, hi = min(lows), max(highs)
    if hi - lo < min_span:
        mid = 0.5 * (lo + hi)
        lo, hi = mid - 0.5 * min_span, mid + 0.5 * min_span
    pad = PADDING * (hi - lo)
    return lo - pad, hi + pad


def dof_figure(
    figs: Figures,
    frame: dict[str, FloatArray],
    dofs: Sequence[str],
    labels: dict[str, str],
    events: Sequence[EventRecord],
    title: str,
) -> Figureish:
    """One row per degree of freedom: setpoint, desired, raw, processed, estimated, true.

    The truth is the plant's state at every log row; raw sensor values are markers at their
    sample times. Each axis is scaled to its data (see data_limits); depth points down.
    """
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
        exact: list[FloatArray] = []
        robust: list[FloatArray] = []
        for role in ROLE_ORDER:
            if role not in found:
                continue
            y = _column(frame, found[role])
            if role == "setpoint":
                y = setpoint_series(frame, q, found[role])
            if angle:
                y = wrap_degrees(y, centre)
            elif q == "r":
                y = np.degrees(y)
            if role == "raw":
                _samples(ax, t, y, sample_rows(frame, found[role]), role)
            else:
                _line(ax, t, y, role)
            (robust if role in ROBUST_ROLES else exact).append(y)
        limits = data_limits(exact, robust, MIN_SPAN.get(q, 0.05))
        if limits is not None:
            ax.set_ylim(*(limits[::-1] if q == "down" else limits))
        elif q == "down":
            ax.invert_yaxis()
        ax.set_ylabel(labels[q], fontsize=LABEL_SIZE)
    axes[-1].set_xlabel("t [s]", fontsize=LABEL_SIZE)
    mark_events(axes, events)
    figure_legend(fig, ncol=4)
    return Plot(title, to_svg(fig))


def planned_legs(frame: dict[str, FloatArray]) -> list[tuple[float, float, float, float]]:
    """The legs of the commanded path, (north_from, east_from, north_to, east_to), in the
    order the log first meets them (cmd.path.from.* and cmd.path.to.*)."""
    names = ("cmd.path.from.north", "cmd.path.from.east", "cmd.path.to.north", "cmd.path.to.east")
    if not all(n in frame for n in names):
        return []
    ends = np.column_stack([frame[n] for n in names])
    ends = ends[np.isfinite(ends).all(axis=1)]
    if not ends.size:
        return []
    _, first = np.unique(ends, axis=0, return_index=True)
    return [tuple(float(v) for v in ends[i]) for i in sorted(first)]  # type: ignore[misc]


def track_figure(figs: Figures, frame: dict[str, FloatArray], title: str) -> Figureish:
    """The track in the north-east plane (east right, north up) with the desired path."""
    cols = list(frame)
    north, east = signals.roles(cols, "north"), signals.roles(cols, "east")
    common = [r for r in ROLE_ORDER if r in north and r in east]
    if not common:
        return Skipped(title, "no north/east pair of signals in the log")
    fig, ax = figs.square()
    legs = planned_legs(frame)
    for role in common:
        if role == "setpoint" and legs:
            continue  # the planned path below is what was commanded
        e, n = _column(frame, east[role]), _column(frame, north[role])
        keep = envelope_indices([e, n], MAX_TRACK_POINTS)  # the same samples: points paired
        if role == "raw":
            rows = sample_rows(frame, north[role])
            keep = rows[envelope_indices([e[rows], n[rows]], MAX_MARKERS)]
            dots(ax, e[keep], n[keep], **STYLE[role])  # type: ignore[arg-type]
            continue
        ax.plot(e[keep], n[keep], **STYLE[role])  # type: ignore[arg-type]
    if legs:
        _draw_path(ax, legs)
    ax.set_xlabel("east [m]", fontsize=LABEL_SIZE)
    ax.set_ylabel("north [m]", fontsize=LABEL_SIZE)
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=TICK_LABEL_SIZE, frameon=False, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return Plot(title, to_svg(fig))


def _draw_path(ax: Axes, legs: list[tuple[float, float, float, float]]) -> None:
    """The planned path as a dashed polyline, its waypoints numbered WP0, WP1..."""
    points: list[tuple[float, float]] = []
    for n0, e0, n1, e1 in legs:
        if not points or points[-1] != (n0, e0):
            points.append((n0, e0))
        points.append((n1, e1))
    n, e = np.array([p[0] for p in points]), np.array([p[1] for p in points])
    ax.plot(e, n, **STYLE["path"])  # type: ignore[arg-type]
    ax.plot(e, n, "s", color="black", markersize=3.0, label="waypoint")
    for k, (nk, ek) in enumerate(points):
        ax.annotate(
            f"WP{k}",
            (ek, nk),
            xytext=(3, 3),
            textcoords="offset points",
            fontsize=TICK_LABEL_SIZE - 1,
        )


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
                target.tick_params(labelsize=TICK_LABEL_SIZE)
                target.set_ylabel("command", fontsize=TICK_LABEL_SIZE)
                ax.set_zorder(target.get_zorder() + 1)  # the actual thrust on top
                ax.patch.set_visible(False)
            target.plot(
                *decimate(t, y),
                color="#555555",
                linestyle="--",
                linewidth=0.6,
                label="commanded",
            )
        ax.set_ylabel(f"thruster {tid}\n[N]" if actual else f"thruster {tid}", fontsize=LABEL_SIZE)
    axes[-1].set_xlabel("t [s]", fontsize=LABEL_SIZE)
    mark_events(axes, events)
    figure_legend(fig, ncol=2)
    return Plot(title, to_svg(fig))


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
        ax.set_ylabel(FORCE_LABELS[axis], fontsize=LABEL_SIZE)
    axes[-1].set_xlabel("t [s]", fontsize=LABEL_SIZE)
    mark_events(axes, events)
    figure_legend(fig, ncol=4)
    return Plot(title, to_svg(fig))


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
    ax.set_yticks(range(len(present)), names, fontsize=TICK_LABEL_SIZE)
    ax.set_ylim(-0.6, len(present) - 0.4)
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.set_xlabel("t [s]", fontsize=LABEL_SIZE)
    mark_events([ax], events)
    return Plot(title, to_svg(fig))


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


def at_the_sensor(
    plant: FloatArray, true_at_sensor: FloatArray, rows: NDArray[np.intp], angle: bool
) -> FloatArray:
    """The plant's truth at every row, moved to the sensor: plus the offset between the
    sensor's true value and the plant's at its samples (its lever arm: a HiPAP transponder
    0.65 m from the CoG, a pressure gauge 0.2 m), interpolated between them."""
    d = true_at_sensor[rows] - plant[rows]
    if angle:
        d = (d + np.pi) % (2 * np.pi) - np.pi
    ok = np.isfinite(d)
    if not ok.any():
        return plant
    idx = np.arange(plant.size, dtype=np.float64)
    return plant + np.interp(idx, rows[ok].astype(np.float64), d[ok])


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

    The truth is the plant's (truth.<q>) at every log row, moved to the sensor (see
    at_the_sensor), where the log has the quantity in the sensor's frame, so the vehicle is
    seen moving on through a dropout; otherwise (a
    DVL's beams frame) the true value at the sensor at its own samples, and a first row
    shows the plant's velocity. Delivered values are markers at their sample times: a
    dropout is a gap. The background is shaded where the fault is injected and where the
    sensor's own validity flag is down.
    """
    if not quantities:
        return Skipped(title, "the sensor has no delivered-value column in the log")
    t = frame["t"]
    inside = (t >= window[0]) & (t <= window[1])
    if not inside.any():
        return Skipped(title, "the log holds no samples in the fault window")
    tw = t[inside]
    sub = {c: v[inside] for c, v in frame.items()}
    plant = {col: signals.plant_truth(frame, col) for col in quantities}
    motion = [c for c in ("truth.u", "truth.v", "truth.w") if c in frame]
    extra = bool(motion) and any(p is None for p in plant.values())
    fig, axes = figs.stack(len(quantities) + extra)
    if extra:
        ax0 = axes[0]
        for c, colour in zip(motion, ("#d62728", "#9467bd", "#8c564b"), strict=False):
            ax0.plot(*decimate(tw, sub[c]), color=colour, linewidth=0.9, label=f"plant {c[6:]}")
        ax0.set_ylabel("plant u, v, w\n[m/s]", fontsize=LABEL_SIZE)
    for ax, (col, true_col) in zip(axes[extra:], quantities.items(), strict=True):
        angle = signals.is_angle(col)
        rows = sample_rows(sub, col)
        y = sub[col]
        plant_col = plant[col]
        if plant_col is not None:
            yt = at_the_sensor(sub[plant_col], sub[true_col], rows, angle)
        else:
            yt = sub[true_col]
        if angle:
            centre = circular_mean_deg(yt)
            y, yt = wrap_degrees(y, centre), wrap_degrees(yt, centre)
        elif signals.is_rate(col):
            y, yt = np.degrees(y), np.degrees(yt)
        if plant_col is not None:
            ax.plot(*decimate(tw, yt), **STYLE["truth"])  # type: ignore[arg-type]
        else:
            keep = rows[envelope_indices([yt[rows]], MAX_MARKERS)] if rows.size else rows
            dots(
                ax,
                tw[keep],
                yt[keep],
                markersize=4.0,
                color="#f4a6a6",
                label="true at the sensor (its samples)",
            )
        keep = rows[envelope_indices([y[rows]], MAX_MARKERS)] if rows.size else rows
        dots(
            ax, tw[keep], y[keep], markersize=2.6, color="#ff7f0e", label="delivered (its samples)"
        )
        _shade(ax, tw, frame, fault_column, inside, "fault injected", "#c5b0d5", invert=False)
        _shade(ax, tw, frame, valid_column, inside, "flagged invalid", "#ffbb78", invert=True)
        unit = signals.plot_unit(col)
        ax.set_ylabel(col.split(".", 1)[1] + (f" [{unit}]" if unit else ""), fontsize=LABEL_SIZE)
    axes[-1].set_xlabel("t [s]", fontsize=LABEL_SIZE)
    axes[-1].set_xlim(window)
    mark_events(axes, events, window)
    figure_legend(fig, ncol=4)
    return Plot(title, to_svg(fig))
