"""Sea-trial logs as they come off the ship: timestamped NMEA, Navipac and ROV strings.

One record a line, a logger's timestamp first where it wrote one:

    2012-05-03T10:15:22.125Z $GNGGA,101522.00,6325.1234,N,01023.4567,E,4,12,0.8,2.1,M,41.0,M,,*79
    10:15:22.250 $PSIMSSB,101522.25,B01,A,,C,N,M,-12.345,5.678,98.700,0.500,N,,*46
    1336040122.375 !init;1.23;4.56;98.70;0.10;...
    10:15:22.500 98.712,12.300,0,123.4567,0.1234,,,,

The timestamp is an ISO 8601 UTC date-time, a time of day hh:mm:ss[.s], or seconds (a
logger's epoch or elapsed time), separated from the record by blanks. Without one, the
sentence's own UTC time of day is used ($--GGA, $--RMC, $--ZDA, $PSIMSSB; a day rollover is
followed). Sentences are read by hilbench.protocol.lenient (other talkers, lower-case or
absent checksums, the RMC and ZDA variants of real receivers); sentences of other types
($--VTG, $--GSV...) are skipped.

The columns, SI (angles in rad, as the mapping's `unit: rad` says):

    time                    s since the log's first record (map it with unit: s)
    gga.latitude, gga.longitude, gga.north, gga.east, gga.altitude, gga.hdop,
    gga.fix_quality, gga.satellites
    rmc.latitude, rmc.longitude, rmc.north, rmc.east, rmc.speed, rmc.course, rmc.valid
    hdt.heading
    psimssb.x, psimssb.y, psimssb.depth, psimssb.expected_accuracy, psimssb.valid, and
    psimssb.<transponder>.x/.y/.depth per transponder (B01...)
    navipac.N, navipac.E, navipac.Z, navipac.u_b ... navipac.psi_s
    rov.d, rov.alt, rov.n_turns, rov.phi_C, rov.r, rov.roll, rov.pitch, rov.p, rov.q

north and east are metres from the log's first fix of that sentence type, on the flat
earth tangent there (WGS-84 meridian and prime-vertical radii of curvature; Fossen 2011
section 2.4), so a track compares with the bench's NED without a datum of its own.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, fields
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

from hilbench.protocol import lenient
from hilbench.protocol.errors import ProtocolError
from hilbench.yamlload import InputError, Mark, Problem

MAX_LINE_CHARS = 1000
MAX_PROBLEMS_SHOWN = 10
RAW_SUFFIXES = frozenset({".nmea", ".log", ".txt", ".raw", ".navipac", ".rov"})
WGS84_A = 6378137.0  # m, semi-major axis
WGS84_E2 = 6.69437999014e-3  # first eccentricity squared

_ISO = r"(?P<date>\d{4}-\d{2}-\d{2})[T ](?P<clock>\d{2}:\d{2}:\d{2}(?:\.\d+)?)(?:Z|[+]00:?00)?"
_TOD = r"(?P<tod>\d{2}:\d{2}:\d{2}(?:\.\d+)?)"
_SECS = r"(?P<secs>\d+(?:\.\d+)?)"
_PREFIX = re.compile(rf"\s*(?:{_ISO}|{_TOD}|{_SECS})\s+(?P<rest>\S.*)")
_ROV = re.compile(r"[-+0-9.,]+")
_EPOCH = datetime(1970, 1, 1, tzinfo=UTC)


@dataclass
class RawLog:
    """The decoded records as a frame, and what could not be read."""

    frame: pd.DataFrame
    problems: list[Problem] = field(default_factory=list)  # the first MAX_PROBLEMS_SHOWN
    bad_lines: int = 0
    skipped: int = 0  # sentences of types not read


def is_raw_log(path: Path) -> bool:
    return path.suffix.lower() in RAW_SUFFIXES


@dataclass
class _Origin:
    """The first fix of a sentence type: the origin of its north and east."""

    lat: float = math.nan
    lon: float = math.nan


def flat_earth(lat: float, lon: float, origin: _Origin) -> tuple[float, float]:
    """North, east in m of (lat, lon) from the origin, on the tangent plane there."""
    if math.isnan(origin.lat):
        origin.lat, origin.lon = lat, lon
    s = math.sin(origin.lat)
    r_n = WGS84_A / math.sqrt(1 - WGS84_E2 * s * s)  # prime vertical
    r_m = r_n * (1 - WGS84_E2) / (1 - WGS84_E2 * s * s)  # meridian
    return (lat - origin.lat) * r_m, (lon - origin.lon) * r_n * math.cos(origin.lat)


class _Clock:
    """Times of day to a continuous time, across midnight."""

    def __init__(self) -> None:
        self.last: float | None = None
        self.days = 0

    def __call__(self, seconds_of_day: float) -> float:
        if self.last is not None and seconds_of_day < self.last - 43200.0:
            self.days += 1
        self.last = seconds_of_day
        return self.days * 86400.0 + seconds_of_day


def read_raw_log(path: Path) -> RawLog:
    """Decode a raw log; InputError (naming the file and line) when nothing is readable."""
    path = Path(path)
    rows: list[dict[str, float]] = []
    out = RawLog(pd.DataFrame())
    origins = {"gga": _Origin(), "rmc": _Origin()}
    clock, use_prefix = _Clock(), None
    try:
        handle = path.open("r", encoding="ascii", errors="replace", newline="")
    except OSError as exc:
        raise InputError([Problem(str(path), None, "", f"cannot read: {exc.strerror}")]) from None
    with handle:
        for number, line in enumerate(handle, start=1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            try:
                if len(text) > MAX_LINE_CHARS:
                    raise ProtocolError(f"line longer than {MAX_LINE_CHARS} characters")
                stamp, payload = _split_stamp(text)
                if use_prefix is None:
                    use_prefix = stamp is not None
                elif use_prefix != (stamp is not None):
                    raise ProtocolError(
                        "a timestamp on some lines but not on others: "
                        + ("expected one" if use_prefix else "expected none")
                    )
                row = _decode(payload, origins)
                if row is None:
                    out.skipped += 1
                    continue
                own = row.pop("_time_of_day", math.nan)
                if stamp is None:
                    if math.isnan(own):
                        raise ProtocolError("no timestamp and the record carries no time")
                    stamp = clock(own)
                row["time"] = stamp
                rows.append(row)
            except ProtocolError as exc:
                out.bad_lines += 1
                if len(out.problems) < MAX_PROBLEMS_SHOWN:
                    out.problems.append(Problem(str(path), Mark(number, 1), "", str(exc)))
    if not rows:
        problems = out.problems or [Problem(str(path), None, "", "holds no record")]
        raise InputError(problems)
    frame = pd.DataFrame(rows)
    frame["time"] = frame["time"] - frame["time"].min()
    out.frame = frame.sort_values("time", kind="stable").reset_index(drop=True)
    return out


def _split_stamp(text: str) -> tuple[float | None, str]:
    if text.startswith(("$", "!")):
        return None, text
    m = _PREFIX.fullmatch(text)
    if m is None:
        if _ROV.fullmatch(text):
            return None, text
        raise ProtocolError(f"no timestamp and no record in {text[:32]!r}")
    if m.group("date"):
        try:
            when = datetime.fromisoformat(f"{m.group('date')}T{m.group('clock')}+00:00")
        except ValueError:
            raise ProtocolError(
                f"timestamp {m.group('date')} {m.group('clock')} is no date"
            ) from None
        return (when - _EPOCH).total_seconds(), m.group("rest")
    if m.group("tod"):
        hh, mm, ss = m.group("tod").split(":")
        if int(hh) > 23 or int(mm) > 59 or float(ss) >= 61:
            raise ProtocolError(f"timestamp {m.group('tod')} is not a time of day")
        return int(hh) * 3600.0 + int(mm) * 60.0 + float(ss), m.group("rest")
    return float(m.group("secs")), m.group("rest")


def _decode(payload: str, origins: dict[str, _Origin]) -> dict[str, float] | None:
    """The columns of one record; None for a sentence of a type not read."""
    if payload.startswith("!"):
        nav = lenient.decode_navipac_lenient(payload)
        return {f"navipac.{f.name}": _num(getattr(nav, f.name)) for f in fields(nav)}
    if not payload.startswith("$"):
        rov = lenient.decode_rov_string_lenient(payload)
        return {f"rov.{f.name}": _num(getattr(rov, f.name)) for f in fields(rov)}
    s = lenient.split_lenient(payload)
    if s.kind == "GGA":
        g = lenient.decode_gga_lenient(payload)
        n, e = flat_earth(g.latitude, g.longitude, origins["gga"])
        return {
            "_time_of_day": g.seconds_of_day,
            "gga.latitude": g.latitude,
            "gga.longitude": g.longitude,
            "gga.north": n,
            "gga.east": e,
            "gga.altitude": g.altitude,
            "gga.hdop": g.hdop,
            "gga.fix_quality": float(g.fix_quality),
            "gga.satellites": float(g.satellites),
        }
    if s.kind == "RMC":
        r, _ = lenient.decode_rmc_lenient(payload)
        n, e = flat_earth(r.latitude, r.longitude, origins["rmc"])
        return {
            "_time_of_day": r.utc_seconds % 86400.0,
            "rmc.latitude": r.latitude,
            "rmc.longitude": r.longitude,
            "rmc.north": n,
            "rmc.east": e,
            "rmc.speed": _num(r.speed_knots) * 1852.0 / 3600.0,
            "rmc.course": math.radians(_num(r.course_deg)),
            "rmc.valid": float(r.valid),
        }
    if s.kind == "HDT":
        return {"hdt.heading": lenient.decode_hdt_lenient(payload)}
    if s.kind == "ZDA":
        lenient.decode_zda_lenient(payload)  # checked, but it adds no column
        return None
    if s.kind == "SIMSSB":
        p = lenient.decode_psimssb_lenient(payload)
        values = {"x": p.x, "y": p.y, "depth": p.depth}
        row = {f"psimssb.{k}": v for k, v in values.items()}
        row |= {f"psimssb.{p.transponder}.{k}": v for k, v in values.items()}
        row["psimssb.expected_accuracy"] = _num(p.expected_accuracy)
        row["psimssb.valid"] = float(p.valid)
        row["_time_of_day"] = p.seconds_of_day
        return row
    return None


def _num(value: float | int | None) -> float:
    return math.nan if value is None else float(value)
