"""Comparing a test item's log with an external log, such as a sea trial (thesis section 5.3).

The external log is a CSV or Parquet file, or a raw log as it comes off the ship:
timestamped NMEA ($--GGA, $--RMC, $--HDT, $PSIMSSB), Navipac and ROV strings, read by
hilbench.report.rawlog (files ending .nmea, .log, .txt, .raw), whose columns are named there
(`time`, `gga.north`, `psimssb.x`, `hdt.heading`...). A small YAML mapping says which of its
columns is time and which columns correspond to which of our signals, in which unit:

    time:
      column: time_s        # the external time column
      unit: s               # s or ms
      offset: -12.5         # s added (after the unit) so external time lines up with our t
    signals:
      - column: hipap_north # external column
        signal: sensor.hipap.north   # our log column
        unit: m             # the external column's unit (converted to SI, as our logs are)
        scale: 1.0          # optional: multiply first ...
        offset: 0.0         # optional: ... then add, both in the external unit
      - column: heading
        signal: cs.estimate.yaw
        unit: deg

Each external value becomes x_SI = (raw * scale + offset) * unit factor. Our signal is
interpolated linearly to the external sample times within the time span both logs cover,
and the difference d = external - ours gives, per signal,

    RMS = sqrt(mean(d^2)),   bias = mean(d),   max |d|.

Angles (unit rad or deg) are unwrapped before interpolation and their differences wrapped
into [-pi, pi), so 359 deg against 1 deg differs by 2 deg; angle results are shown in degrees.

`--fail-above SIGNAL=LIMIT` (repeatable) makes the comparison a gate: exit 1 when the RMS
difference of SIGNAL exceeds LIMIT (in the signal's display unit, or with a unit of its
own: `sensor.hipap.north=0.5 m`, `cs.estimate.yaw=2 deg`), 0 when every one is within, 2
for bad input.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field, field_validator

from hilbench.report import canvas, series
from hilbench.report.canvas import Plot, Skipped
from hilbench.report.rawlog import RawLog, is_raw_log, read_raw_log
from hilbench.report.rundir import ItemLog, load_record, open_log
from hilbench.report.series import FloatArray
from hilbench.report.templating import render
from hilbench.report.views import Anchors
from hilbench.runner.record import ItemRecord, RunRecord
from hilbench.scenario.units import UNITS as UNIT_TABLE
from hilbench.scenario.units import UnitError, parse_si, quantity_unit
from hilbench.yamlload import InputError, LoadedYaml, Problem, read_yaml, validate

MAX_EXTERNAL_BYTES = 500_000_000

UNITS: dict[str, float] = {
    "1": 1.0,
    "m": 1.0,
    "cm": 0.01,
    "mm": 0.001,
    "km": 1000.0,
    "rad": 1.0,
    "deg": math.pi / 180.0,
    "m/s": 1.0,
    "cm/s": 0.01,
    "mm/s": 0.001,
    "knot": 1852.0 / 3600.0,
    "rad/s": 1.0,
    "deg/s": math.pi / 180.0,
    "N": 1.0,
    "kN": 1000.0,
    "N m": 1.0,
    "kN m": 1000.0,
}
ANGLE_UNITS = frozenset({"rad", "deg"})
SI_UNIT = {
    "cm": "m",
    "mm": "m",
    "km": "m",
    "deg": "rad",
    "cm/s": "m/s",
    "mm/s": "m/s",
    "knot": "m/s",
    "deg/s": "rad/s",
    "kN": "N",
    "kN m": "N m",
}


class TimeMapping(BaseModel):
    model_config = ConfigDict(extra="forbid")
    column: str = Field(min_length=1, description="the external time column")
    unit: Literal["s", "ms"] = Field(description="unit of the external time column")
    offset: float = Field(0.0, description="s added after the unit, to align with our t")


class SignalMapping(BaseModel):
    model_config = ConfigDict(extra="forbid")
    column: str = Field(min_length=1, description="the external column")
    signal: str = Field(min_length=1, description="our log column, e.g. sensor.hipap.north")
    unit: str = Field(description="the external column's unit; one of UNITS")
    scale: float = Field(1.0, description="multiplies the raw value, before the offset")
    offset: float = Field(0.0, description="added to the scaled value, in the external unit")

    @field_validator("unit")
    @classmethod
    def _known_unit(cls, v: str) -> str:
        if v not in UNITS:
            raise ValueError(f"unknown unit {v!r}; known units are {', '.join(UNITS)}")
        return v

    @property
    def angle(self) -> bool:
        return self.unit in ANGLE_UNITS

    def to_si(self, raw: FloatArray) -> FloatArray:
        return (raw * self.scale + self.offset) * UNITS[self.unit]


class Mapping(BaseModel):
    model_config = ConfigDict(extra="forbid")
    title: str = Field("", description="what the external log is, e.g. 'sea trial 2012-05-03'")
    time: TimeMapping
    signals: list[SignalMapping] = Field(min_length=1)


@dataclass(frozen=True)
class SignalDifference:
    signal: str
    column: str
    samples: int
    rms: float  # in display_unit
    bias: float  # mean(external - ours), display_unit
    max_abs: float
    display_unit: str  # deg for angles, else the SI unit


@dataclass(frozen=True)
class ExternalComparison:
    run_id: str
    item_id: str
    external: Path
    mapping: Path
    title: str
    overlap: tuple[float, float]
    signals: list[SignalDifference]
    page: Path
    raw: RawLog | None = None  # what a raw log gave (lines not decoded), None for CSV/Parquet


def load_mapping(path: Path) -> tuple[Mapping, LoadedYaml]:
    loaded = read_yaml(path)
    return validate(Mapping, loaded), loaded


def read_external(
    path: Path, columns: list[str], loaded: LoadedYaml, mapping: Mapping
) -> tuple[pd.DataFrame, RawLog | None]:
    """The mapped columns of the external file, numeric, and for a raw log what reading it
    gave (its lines not decoded); errors name the mapping's field."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise InputError([Problem(str(path), None, "", f"cannot read: {exc.strerror}")]) from None
    if size > MAX_EXTERNAL_BYTES:
        raise InputError([Problem(str(path), None, "", f"larger than {MAX_EXTERNAL_BYTES} B")])
    raw = read_raw_log(path) if is_raw_log(path) else None
    available = list(raw.frame.columns) if raw else _external_columns(path)
    missing = [
        loaded.problem(
            loc, f"no column {name!r} in {path.name}; its columns are {', '.join(available[:20])}"
        )
        for loc, name in _column_locs(mapping)
        if name not in available
    ]
    if missing:
        raise InputError(missing)
    try:
        if raw is not None:
            frame = raw.frame[list(dict.fromkeys(columns))]
        elif path.suffix.lower() == ".csv":
            frame = pd.read_csv(path, usecols=list(dict.fromkeys(columns)))
        else:
            frame = pd.read_parquet(path, columns=list(dict.fromkeys(columns)))
    except (ValueError, OSError) as exc:
        raise InputError([Problem(str(path), None, "", f"unreadable: {exc}")]) from None
    bad = [
        loaded.problem(loc, f"column {name!r} of {path.name} is not numeric")
        for loc, name in _column_locs(mapping)
        if not pd.api.types.is_numeric_dtype(frame[name])
    ]
    if bad:
        raise InputError(bad)
    return frame, raw


def _external_columns(path: Path) -> list[str]:
    suffix = path.suffix.lower()
    try:
        if suffix == ".csv":
            return list(pd.read_csv(path, nrows=0).columns)
        if suffix in (".parquet", ".pq"):
            import pyarrow.parquet as pq

            return list(pq.read_schema(path).names)
    except (ValueError, OSError) as exc:
        raise InputError([Problem(str(path), None, "", f"unreadable: {exc}")]) from None
    except Exception as exc:  # pyarrow's own error types for a damaged file
        raise InputError(
            [Problem(str(path), None, "", f"unreadable ({type(exc).__name__})")]
        ) from None
    raise InputError(
        [
            Problem(
                str(path),
                None,
                "",
                "expected a .csv or .parquet file, or a raw log ("
                + ", ".join(sorted(RAW_SUFFIXES_SHOWN))
                + ")",
            )
        ]
    )


RAW_SUFFIXES_SHOWN = (".nmea", ".log", ".txt", ".raw")


def _column_locs(mapping: Mapping) -> list[tuple[tuple[int | str, ...], str]]:
    locs: list[tuple[tuple[int | str, ...], str]] = [(("time", "column"), mapping.time.column)]
    locs += [(("signals", i, "column"), s.column) for i, s in enumerate(mapping.signals)]
    return locs


def differences(
    t_ext: FloatArray, x_ext: FloatArray, t_ours: FloatArray, x_ours: FloatArray, angle: bool
) -> FloatArray:
    """external - ours at the external sample times that both logs cover (NaNs dropped)."""
    ok = np.isfinite(t_ours) & np.isfinite(x_ours)
    t_ours, x_ours = t_ours[ok], x_ours[ok]
    if t_ours.size < 2:
        return np.empty(0)
    inside = np.isfinite(x_ext) & (t_ext >= t_ours[0]) & (t_ext <= t_ours[-1])
    te, xe = t_ext[inside], x_ext[inside]
    if angle:
        x_ours = np.unwrap(x_ours)
    d = xe - np.interp(te, t_ours, x_ours)
    if angle:
        d = (d + math.pi) % (2 * math.pi) - math.pi
    return d


def compare_external(
    run_dir: Path, item_id: str, external: Path, mapping: Path, out: Path | None = None
) -> ExternalComparison:
    """RMS differences per mapped signal and an HTML page with overlay plots."""
    run_dir = Path(run_dir)
    record = load_record(run_dir)
    item = _find_item(record, item_id, run_dir)
    log = open_log(run_dir, item)
    if isinstance(log, str):
        raise InputError([Problem(str(run_dir), None, "", f"item {item_id!r}: {log}")])
    spec, loaded = load_mapping(mapping)
    unknown = [
        loaded.problem(
            ("signals", i, "signal"),
            f"no signal {s.signal!r} in the log of {item_id!r}; it has "
            f"{', '.join([c for c in log.columns if c != 't'][:15])}...",
        )
        for i, s in enumerate(spec.signals)
        if s.signal not in log.columns or s.signal == "t"
    ]
    if unknown:
        raise InputError(unknown)
    frame, raw = read_external(
        external, [spec.time.column, *(s.column for s in spec.signals)], loaded, spec
    )
    if frame.empty:
        raise InputError([Problem(str(external), None, "", "holds no rows")])
    t_ext = (
        frame[spec.time.column].to_numpy(np.float64) * (1e-3 if spec.time.unit == "ms" else 1.0)
        + spec.time.offset
    )
    ours = _arrays(log, [s.signal for s in spec.signals])
    rows: list[SignalDifference] = []
    overlays: list[tuple[SignalMapping, FloatArray, FloatArray]] = []
    for s in spec.signals:
        x_ext = s.to_si(frame[s.column].to_numpy(np.float64))
        has = np.isfinite(x_ext) & np.isfinite(t_ext)  # a raw log: rows of other sentences
        overlays.append((s, t_ext[has], x_ext[has]))
        d = differences(t_ext[has], x_ext[has], ours["t"], ours[s.signal], s.angle)
        rows.append(_summary(s, d))
    overlap = (
        max(float(np.nanmin(t_ext)), float(ours["t"][0])),
        min(float(np.nanmax(t_ext)), float(ours["t"][-1])),
    )
    figures = overlay_figures(overlays, ours, overlap, item)
    page = Path(out) if out else run_dir / f"external-{Anchors()('item', item_id)}.html"
    result = ExternalComparison(
        record.run_id, item_id, Path(external), Path(mapping), spec.title, overlap, rows, page, raw
    )
    page.write_text(
        render("external.html", r=result, item=item, figures=figures, fmt=plots_fmt),
        encoding="utf-8",
    )
    return result


def plots_fmt(x: float) -> str:
    return f"{x:.4g}" if math.isfinite(x) else str(x)


def _summary(s: SignalMapping, d: FloatArray) -> SignalDifference:
    factor = 180.0 / math.pi if s.angle else 1.0
    unit = "deg" if s.angle else SI_UNIT.get(s.unit, s.unit)
    if d.size == 0:
        nan = math.nan
        return SignalDifference(s.signal, s.column, 0, nan, nan, nan, unit)
    return SignalDifference(
        s.signal,
        s.column,
        int(d.size),
        rms=float(np.sqrt(np.mean(d**2))) * factor,
        bias=float(np.mean(d)) * factor,
        max_abs=float(np.max(np.abs(d))) * factor,
        display_unit=unit,
    )


def _find_item(record: RunRecord, item_id: str, run_dir: Path) -> ItemRecord:
    for it in record.items:
        if it.id == item_id:
            return it
    ids = ", ".join(it.id for it in record.items[:20])
    raise InputError(
        [
            Problem(
                str(run_dir / "record.json"),
                None,
                "",
                f"no item {item_id!r} in the run; items are {ids}",
            )
        ]
    )


def _arrays(log: ItemLog, columns: list[str]) -> dict[str, FloatArray]:
    frame = log.read(columns)
    return {c: frame[c].to_numpy(np.float64, na_value=np.nan) for c in frame.columns}


def overlay_figures(
    overlays: list[tuple[SignalMapping, FloatArray, FloatArray]],
    ours: dict[str, FloatArray],
    overlap: tuple[float, float],
    item: ItemRecord,
) -> list[Plot | Skipped]:
    """Ours and theirs on one time axis per signal, over the span both logs cover, and in
    the north-east plane for each mapped pair `<x>.north`, `<x>.east` (figs. 5.4 and 5.16)."""
    if overlap[0] >= overlap[1]:
        return [Skipped("Overlay", "the two logs cover no common time span")]
    fig, axes = canvas.Figures().stack(len(overlays))
    for ax, (s, t_ext, x_ext) in zip(axes, overlays, strict=True):
        y_ours, y_ext = ours[s.signal], x_ext
        if s.angle:
            centre = series.circular_mean_deg(y_ours)
            y_ours, y_ext = series.wrap_degrees(y_ours, centre), series.wrap_degrees(y_ext, centre)
        ax.plot(
            *series.decimate(ours["t"], y_ours), color="#1f77b4", linewidth=0.9, label="hilbench"
        )
        ax.plot(*series.decimate(t_ext, y_ext), color="#d62728", linewidth=0.8, label="external")
        unit = "deg" if s.angle else SI_UNIT.get(s.unit, s.unit)
        ax.set_ylabel(f"{s.signal}\n[{unit}]", fontsize=canvas.TICK_LABEL_SIZE)
    axes[-1].set_xlim(overlap)
    axes[-1].set_xlabel("t [s]", fontsize=canvas.LABEL_SIZE)
    canvas.mark_events(axes, sorted(item.events, key=lambda e: e.t), overlap)
    canvas.figure_legend(fig, ncol=2)
    out: list[Plot | Skipped] = [Plot("Overlay of the mapped signals", canvas.to_svg(fig))]
    by_signal = {s.signal: (t, x) for s, t, x in overlays}
    for north in [s for s in by_signal if s.endswith(".north")]:
        east = north.removesuffix(".north") + ".east"
        if east in by_signal and np.array_equal(by_signal[north][0], by_signal[east][0]):
            theirs = {north: by_signal[north][1], east: by_signal[east][1]}
            out.append(_track_overlay(by_signal[north][0], theirs, ours, north, east, overlap))
    return out


def _track_overlay(
    t_ext: FloatArray,
    theirs: dict[str, FloatArray],
    ours: dict[str, FloatArray],
    north: str,
    east: str,
    overlap: tuple[float, float],
) -> Plot:
    fig, ax = canvas.Figures().square()
    for label, t, n, e, colour in (
        ("hilbench", ours["t"], ours[north], ours[east], "#1f77b4"),
        ("external", t_ext, theirs[north], theirs[east], "#d62728"),
    ):
        inside = (t >= overlap[0]) & (t <= overlap[1])
        keep = series.envelope_indices([e[inside], n[inside]], series.MAX_POINTS)
        ax.plot(e[inside][keep], n[inside][keep], color=colour, linewidth=0.8, label=label)
    ax.set_xlabel(f"{east} [m]", fontsize=canvas.LABEL_SIZE)
    ax.set_ylabel(f"{north} [m]", fontsize=canvas.LABEL_SIZE)
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(
        fontsize=canvas.TICK_LABEL_SIZE, frameon=False, loc="upper left", bbox_to_anchor=(1.02, 1.0)
    )
    return Plot(f"{north.removesuffix('.north')} in the north-east plane", canvas.to_svg(fig))


@dataclass(frozen=True)
class Threshold:
    signal: str
    limit: float  # in the signal's display unit (deg for angles, else SI)
    text: str  # as given


def parse_threshold(text: str) -> tuple[str, str]:
    """`SIGNAL=LIMIT` -> (signal, limit text); argparse reports a malformed one."""
    signal, sep, limit = text.partition("=")
    if not sep or not signal.strip() or not limit.strip():
        raise argparse.ArgumentTypeError(
            f"expected SIGNAL=LIMIT, like sensor.hipap.north=0.5 or cs.estimate.yaw=2 deg; "
            f"got {text!r}"
        )
    return signal.strip(), limit.strip()


def thresholds_for(given: list[tuple[str, str]], rows: list[SignalDifference]) -> list[Threshold]:
    """Each --fail-above in its signal's display unit; InputError for an unmapped signal or
    a limit in a unit of the wrong kind."""
    by_signal = {r.signal: r for r in rows}
    out: list[Threshold] = []
    problems = []
    for signal, text in given:
        row = by_signal.get(signal)
        if row is None:
            problems.append(
                Problem(
                    "--fail-above",
                    None,
                    "",
                    f"{signal!r} is not a mapped signal; mapped: {', '.join(by_signal)}",
                )
            )
            continue
        try:
            written = quantity_unit(text)
            value = parse_si(text)
            shown = UNIT_TABLE.get(row.display_unit)
            if written is None:  # a bare number is in the display unit
                limit = float(text)
            elif shown is None:
                raise UnitError(f"give a bare number in {row.display_unit or 'its unit'}")
            elif UNIT_TABLE[written].dimension != shown.dimension:
                raise UnitError(f"unit {written!r} does not measure {row.display_unit}")
            else:
                limit = value / shown.factor
        except (UnitError, ValueError) as exc:
            problems.append(Problem("--fail-above", None, "", f"{signal}={text}: {exc}"))
            continue
        out.append(Threshold(signal, limit, text))
    if problems:
        raise InputError(problems)
    return out


def compare_external_main(argv: list[str] | None = None) -> int:
    """`hilbench compare-external RUN_DIR ITEM_ID EXTERNAL MAPPING [--out FILE]
    [--fail-above SIGNAL=LIMIT ...]`: 0 compared (every RMS within its limit), 1 a limit
    exceeded (or a gated signal without common samples), 2 bad input."""
    parser = argparse.ArgumentParser(
        prog="hilbench compare-external",
        description="Compare a test item's log with an external log (e.g. a sea trial): "
        "overlay plots and RMS differences per mapped signal.",
    )
    parser.add_argument("run_dir", type=Path, metavar="RUN_DIR")
    parser.add_argument("item_id", metavar="ITEM_ID")
    parser.add_argument(
        "external",
        type=Path,
        metavar="EXTERNAL",
        help=".csv or .parquet, or a raw NMEA/Navipac/ROV-string log (.nmea .log .txt .raw)",
    )
    parser.add_argument("mapping", type=Path, metavar="MAPPING", help="column mapping YAML")
    parser.add_argument(
        "--out",
        type=Path,
        metavar="FILE",
        help="the HTML page (default RUN_DIR/external-<item>.html)",
    )
    parser.add_argument(
        "--fail-above",
        type=parse_threshold,
        action="append",
        default=[],
        metavar="SIGNAL=LIMIT",
        help="exit 1 when the RMS difference of SIGNAL exceeds LIMIT (its display unit, or "
        "with a unit: 0.5 m, 2 deg); repeatable",
    )
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        result = compare_external(args.run_dir, args.item_id, args.external, args.mapping, args.out)
        gates = thresholds_for(args.fail_above, result.signals)
    except InputError as exc:
        print(f"hilbench compare-external: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"hilbench compare-external: cannot write the page: {exc}", file=sys.stderr)
        return 2
    print(
        f"{result.item_id} vs {result.external.name}, t = {result.overlap[0]:g} .. "
        f"{result.overlap[1]:g} s"
    )
    for row in result.signals:
        print(
            f"  {row.signal:<28} RMS {plots_fmt(row.rms):>9} {row.display_unit:<5} "
            f"bias {plots_fmt(row.bias):>9}  max {plots_fmt(row.max_abs):>9}  "
            f"({row.samples} samples)"
        )
    if result.raw is not None and (result.raw.bad_lines or result.raw.skipped):
        print(
            f"  {result.raw.bad_lines} line(s) of {result.external.name} not decoded, "
            f"{result.raw.skipped} sentence(s) of other types skipped",
            file=sys.stderr,
        )
        for p in result.raw.problems[:3]:
            print(f"    {p}", file=sys.stderr)
    print(f"  page: {result.page}")
    by_signal = {r.signal: r for r in result.signals}
    above = 0
    for g in gates:
        row = by_signal[g.signal]
        if not math.isfinite(row.rms):
            verdict, above = "ABOVE (no common samples)", above + 1
        elif row.rms > g.limit:
            verdict, above = "ABOVE", above + 1
        else:
            verdict = "within"
        print(
            f"  {verdict:<9} {g.signal}: RMS {plots_fmt(row.rms)} {row.display_unit} "
            f"vs limit {g.limit:.4g} {row.display_unit} (--fail-above {g.signal}={g.text})"
        )
    return 1 if above else 0
