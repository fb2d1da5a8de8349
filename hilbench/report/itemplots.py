"""The figures of one test item: which to draw, and the columns they need from its log.

Every item gets the pose figure (north, east, depth, heading: thesis figures 5.14-5.18) and
the north-east track (figure 5.16). A "full" set adds velocities, thrust per thruster, the
force breakdown (figures 5.25-5.28), the alarms that were active and, for each sensor fault
(a `sensor_fault` event naming the sensor, or a stretch of `sensor.<s>.fault`), the
delivered values against the truth around the fault. Items that failed, errored or had a
marginal or failed criterion always get the full set; big runs may limit the others to the
two main figures.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
from pandas.api.types import is_bool_dtype, is_numeric_dtype

from hilbench.report import criterionplots, plots, series, signals
from hilbench.report.canvas import Figureish, Figures, Skipped
from hilbench.report.rundir import ItemLog, open_log
from hilbench.report.series import FloatArray
from hilbench.report.workers import pool_map, worker_count
from hilbench.runner.record import AlarmRecord, EventRecord, ItemRecord

FAULT_PAD_S = 10.0  # shown before a fault and after it clears, at least
FAULT_KINDS = ("sensor_fault", "fault")  # the runner's event kinds, and a short synonym
CLEAR_KINDS = ("clear_sensor_fault", "clear", "sensor_fault_end")
MAX_FAULT_FIGURES = 6  # per item; the timeline lists every fault
READ_COLUMNS = 8  # log columns read at once for the figures (memory, for long logs)


@dataclass(frozen=True)
class FaultWindow:
    sensor: str
    start: float
    end: float  # the clearing event's time, or inf when it never cleared


def needs_full_set(item: ItemRecord) -> bool:
    """Failed, errored and marginal items are never limited."""
    bad = item.status in ("failed", "error")
    return bad or any(c.verdict in ("fail", "marginal", "error") for c in item.criteria)


def fault_windows(events: Sequence[EventRecord], sensors: Sequence[str]) -> list[FaultWindow]:
    """Sensor fault events, each paired with the first later clear event naming its sensor.

    An event names a sensor when the sensor's name appears as a word in its name or detail.
    """
    windows: list[FaultWindow] = []
    for i, ev in enumerate(events):
        if ev.kind not in FAULT_KINDS:
            continue
        for s in _named_sensors(ev, sensors):
            end = next(
                (
                    e.t
                    for e in events[i + 1 :]
                    if e.kind in CLEAR_KINDS and s in _named_sensors(e, sensors) and e.t >= ev.t
                ),
                math.inf,
            )
            windows.append(FaultWindow(s, ev.t, end))
    return windows


def _named_sensors(ev: EventRecord, sensors: Sequence[str]) -> list[str]:
    words = set(re.findall(r"[A-Za-z0-9_]+", f"{ev.name} {ev.detail}".lower()))
    return [s for s in sensors if s.lower() in words]


@dataclass(frozen=True)
class Drawn:
    """What the log of one item gave the report."""

    figures: list[Figureish]
    note: str  # why there are no figures, if there are none
    full: bool  # the full figure set was drawn
    log_alarms: list[AlarmRecord]  # alarms in the log that the record does not list


def item_figures(
    figs: Figures, log: ItemLog, item: ItemRecord, full: bool
) -> tuple[list[Figureish], list[AlarmRecord]]:
    """The item's figures in report order and its unrecorded alarms, in one pass over the log."""
    events = sorted(item.events, key=lambda e: e.t)
    cols = log.columns
    alarm_cols = signals.alarms(cols)
    wanted = [*_role_columns(cols, signals.DOF_POSE), *alarm_cols.values()]
    wanted += [c for c in cols if c.startswith("cmd.path.")]  # the planned path (path mode)
    windows: list[FaultWindow] = []
    if full:
        wanted += _role_columns(cols, signals.DOF_VELOCITY)
        wanted += [c for d in signals.thrusters(cols).values() for c in d.values()]
        wanted += [c for d in signals.forces(cols).values() for c in d.values()]
        windows = fault_windows(events, signals.sensor_names(cols))
        suspects = {w.sensor for w in windows}
        suspects |= {s for s in signals.sensor_names(cols) if f"sensor.{s}.fault" in cols}
        for sensor in sorted(suspects):
            q = signals.sensor_quantities(cols, sensor)
            wanted += [c for pair in q.items() for c in pair]
            wanted += [p for c in q if (p := signals.plant_truth(cols, c))]
            wanted += [c for c in ("truth.u", "truth.v", "truth.w") if c in cols]
            wanted += [f"sensor.{sensor}.valid", f"sensor.{sensor}.fault"]
    frame = _as_arrays(log, wanted)
    if full:
        named = {w.sensor for w in windows}
        for col in sorted(c for c in frame if c.startswith("sensor.") and c.endswith(".fault")):
            sensor = col.split(".")[1]
            if sensor not in named:
                windows += windows_from_flag(sensor, frame["t"], frame[col])
    recorded = {a.name for a in item.alarms}
    from_log = [
        alarm_from_log(name, frame["t"], frame[col])
        for name, col in alarm_cols.items()
        if name not in recorded and col in frame
    ]
    unrecorded = [a for a in from_log if a.raised is not None]
    out: list[Figureish] = [
        plots.dof_figure(
            figs,
            frame,
            signals.DOF_POSE,
            plots.POSE_LABELS,
            events,
            "Position and heading: desired, measured, estimated, true",
        ),
        plots.track_figure(figs, frame, "Track in the north-east plane"),
    ]
    if not full:
        return out, unrecorded
    out += criterion_figures(figs, log, item, events, windows, frame["t"])
    out += [
        plots.dof_figure(
            figs, frame, signals.DOF_VELOCITY, plots.VELOCITY_LABELS, events, "Velocities (BODY)"
        ),
        plots.thrust_figure(figs, frame, events, "Thrust per thruster: commanded and actual"),
        plots.force_figure(figs, frame, events, "Force breakdown"),
        plots.alarm_figure(figs, frame, _ever_active(frame, alarm_cols), events, "Alarms active"),
    ]
    if len(windows) > MAX_FAULT_FIGURES:
        out.append(
            Skipped(
                f"{len(windows) - MAX_FAULT_FIGURES} more sensor faults",
                f"only the first {MAX_FAULT_FIGURES} are drawn",
            )
        )
    for w in windows[:MAX_FAULT_FIGURES]:
        until = "the end" if math.isinf(w.end) else f"{w.end:g} s"
        title = f"Sensor {w.sensor} around its fault ({w.start:g} s to {until})"
        quantities = signals.sensor_quantities(frame, w.sensor)
        valid, fault = f"sensor.{w.sensor}.valid", f"sensor.{w.sensor}.fault"
        window = _padded(w, frame["t"])
        out.append(
            plots.sensor_fault_figure(
                figs,
                frame,
                quantities,
                valid if valid in frame else None,
                fault if fault in frame else None,
                window,
                events,
                title,
            )
        )
    if not windows and any(e.kind in FAULT_KINDS for e in events):
        out.append(Skipped("Faulted sensor", "no fault event names a sensor found in the log"))
    return out, unrecorded


def criterion_figures(
    figs: Figures,
    log: ItemLog,
    item: ItemRecord,
    events: Sequence[EventRecord],
    windows: Sequence[FaultWindow],
    t: FloatArray,
) -> list[Figureish]:
    """One figure per criterion that has a signal to draw (hilbench.report.criterionplots),
    with the item's fault windows shaded."""
    columns = [c for c in criterionplots.needed_columns(item.criteria) if c in log.columns]
    missing = set(criterionplots.needed_columns(item.criteria)) - set(columns)
    frame = log.read(["t", *columns]) if columns or not missing else None
    faults = [
        (w.sensor, w.start, float(t[-1]) if math.isinf(w.end) and len(t) else w.end)
        for w in windows
    ]
    out: list[Figureish] = []
    criteria = item.criteria[: criterionplots.MAX_CRITERION_FIGURES]
    for k, c in enumerate(criteria, start=1):
        title = f"Criterion {k}: {c.name} ({c.verdict})"
        if frame is None:
            out.append(Skipped(title, "the log lacks its signals"))
            continue
        fig = criterionplots.criterion_figure(figs, frame, c, events, faults, title)
        if fig is not None:
            out.append(fig)
    if len(item.criteria) > len(criteria):
        more = len(item.criteria) - len(criteria)
        out.append(Skipped(f"{more} more criteria", "see the criteria table for their values"))
    return out


MAX_FLAG_WINDOWS = 3  # per sensor, from its fault column


def windows_from_flag(sensor: str, t: FloatArray, flag: FloatArray) -> list[FaultWindow]:
    """Fault windows of a sensor from its `sensor.<s>.fault` column (nonzero while injected),
    for faults that no event names; stretches closer than twice the padding are merged."""
    merged: list[list[float]] = []
    for start, length in series.active_intervals(t, flag):
        if merged and start - merged[-1][1] <= 2 * FAULT_PAD_S:
            merged[-1][1] = start + length
        else:
            merged.append([start, start + length])
    return [FaultWindow(sensor, a, b) for a, b in merged[:MAX_FLAG_WINDOWS]]


def _ever_active(frame: dict[str, FloatArray], alarm_cols: dict[str, str]) -> dict[str, str]:
    return {n: c for n, c in alarm_cols.items() if c in frame and np.nan_to_num(frame[c]).any()}


def alarm_from_log(name: str, t: FloatArray, active: FloatArray) -> AlarmRecord:
    """First raise and the first clear after it, from a cs.alarm.<name> column."""
    on = np.nan_to_num(active) != 0
    if not on.any():
        return AlarmRecord(name=name, raised=None, cleared=None, expected=None)
    k = int(np.argmax(on))
    off = np.flatnonzero(~on[k:])
    return AlarmRecord(
        name=name,
        raised=float(t[k]),
        cleared=float(t[k + off[0]]) if off.size else None,
        expected=None,
    )


def draw_item(figs: Figures, run_dir: Path, item: ItemRecord, full: bool) -> Drawn:
    """The item's figures, or a note saying why there are none."""
    opened = open_log(run_dir, item)
    if isinstance(opened, str):
        return Drawn([], opened, full, [])
    try:
        figures, alarms = item_figures(figs, opened, item, full)
    except (OSError, ValueError, KeyError) as exc:  # a log that opens but holds bad data
        return Drawn([], f"figures not drawn: {type(exc).__name__}: {str(exc)[:300]}", full, [])
    note = "partial log: the item never finished; rows to its last flush" if opened.partial else ""
    return Drawn(figures, note, full, alarms)


def draw_items(
    run_dir: Path,
    items: Sequence[ItemRecord],
    fulls: Sequence[bool],
    workers: int | None = None,
) -> list[Drawn]:
    """Every item's figures, in item order: in worker processes when there are CPUs to spare.

    workers: at most this many processes (None: hilbench.report.workers.MAX_WORKERS; 1:
    serially, here). The figures are the same bytes whichever process draws them.
    """
    jobs = [(Path(run_dir), it, f) for it, f in zip(items, fulls, strict=True)]
    n = worker_count(sum(1 for it in items if it.log_file), workers)
    if n > 1 and (drawn := pool_map(_draw_job, jobs, n)) is not None:
        return drawn
    figs = Figures(reuse=True)
    return [draw_item(figs, *job) for job in jobs]


@functools.cache
def _worker_figures() -> Figures:
    """The figures a worker process keeps between the items it draws."""
    return Figures(reuse=True)


def _draw_job(job: tuple[Path, ItemRecord, bool]) -> Drawn:
    return draw_item(_worker_figures(), *job)


def _role_columns(cols: Sequence[str], dofs: Sequence[str]) -> list[str]:
    """The columns of every role, and a raw sensor's true value (it marks its samples)."""
    found = [c for q in dofs for c in signals.roles(cols, q).values()]
    present = set(cols)
    return found + [f"{c}_true" for c in found if f"{c}_true" in present]


def _as_arrays(log: ItemLog, wanted: list[str]) -> dict[str, FloatArray]:
    """Numeric columns as float arrays (booleans become 0/1); other columns are left out.

    Read READ_COLUMNS at a time, each column copied out of its read: all at once, an 8-hour
    log's Arrow and pandas copies of the 165 columns the figures draw would be about a
    gigabyte on top of the arrays kept (measured: 1.3 GB for the report of one item)."""
    out: dict[str, FloatArray] = {}
    names = list(dict.fromkeys(wanted))
    for k in range(0, max(len(names), 1), READ_COLUMNS):
        frame = log.read(names[k : k + READ_COLUMNS])
        for c in frame.columns:
            if c not in out and (is_numeric_dtype(frame[c]) or is_bool_dtype(frame[c])):
                # a copy of its own: a view would keep the whole read's buffers alive
                out[c] = np.array(frame[c].to_numpy(dtype=np.float64, na_value=np.nan))
        del frame
        pa.default_memory_pool().release_unused()  # the read's buffers, back to the system
    return out


def _padded(w: FaultWindow, t: FloatArray) -> tuple[float, float]:
    t_min, t_max = (float(t[0]), float(t[-1])) if len(t) else (w.start, w.start)
    end = min(w.end, t_max)
    pad = max(FAULT_PAD_S, 0.25 * (end - w.start))
    return max(t_min, w.start - pad), min(t_max, end + pad)
