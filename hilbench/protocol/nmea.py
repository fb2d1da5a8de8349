"""NMEA 0183 sentences from the ship GPS and gyro: $GPGGA, $GPRMC, $GPZDA, $HEHDT.

A sentence is `$<address>,<field>,...*<checksum>\r\n`; the checksum is the XOR of every byte
between `$` and `*`, written as two upper-case hex digits. The framing (`build_sentence`,
`split_sentence`) is shared with $PSIMSSB (psimssb.py). Times are UTC, taken from the
measurement's `utc_seconds` read as seconds since 1970-01-01T00:00:00Z.

Number formats hilbench emits (its decoders accept any number of decimals):
  time hhmmss.sss; latitude ddmm.mmmmmm; longitude dddmm.mmmmmm (1e-6 minute, about 2 mm);
  HDOP 2 decimals; heading 3 decimals of a degree.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.fields import (
    ascii_text,
    format_float,
    format_optional,
    parse_float,
    parse_int,
    parse_optional_float,
)

MAX_SENTENCE_CHARS = 200  # NMEA says 82; hilbench's extra decimals stay well under 200
_ADDRESS = re.compile(r"[A-Z][A-Z0-9]{2,9}")
_HEX2 = re.compile(r"[0-9A-F]{2}")
_EPOCH = datetime(1970, 1, 1, tzinfo=UTC)


def nmea_checksum(body: str) -> int:
    """XOR of the bytes between `$` and `*` (NMEA 0183 section 5.2.1)."""
    value = 0
    for byte in body.encode("ascii"):
        value ^= byte
    return value


def build_sentence(fields: list[str]) -> str:
    """`$` + comma-joined fields + `*HH` + CR LF; fields[0] is the address (GPGGA, ...)."""
    body = ",".join(fields)
    if any(c in body for c in "$*\r\n!"):
        raise ProtocolError(f"${fields[0]}: a field contains a reserved character")
    return framed_sentence(body)


def framed_sentence(body: str) -> str:
    """`$body*HH` CR LF; `body` already free of reserved characters (numbers and codes)."""
    return f"${body}*{nmea_checksum(body):02X}\r\n"


def split_sentence(data: str | bytes, address: str, n_fields: int) -> list[str]:
    """Check framing, checksum, address and field count; return the fields after the address."""
    text = ascii_text(data, f"${address}") if isinstance(data, bytes) else data
    what = f"${address}"
    if len(text) > MAX_SENTENCE_CHARS:
        raise ProtocolError(f"{what}: sentence longer than {MAX_SENTENCE_CHARS} characters")
    if text.endswith("\r\n"):
        text = text[:-2]
    if not text.startswith("$"):
        raise ProtocolError(f"{what}: sentence does not start with '$'")
    star = text.find("*")
    if star < 0 or text.count("*") != 1 or len(text) != star + 3:
        raise ProtocolError(f"{what}: missing or malformed '*HH' checksum")
    body, given = text[1:star], text[star + 1 :]
    if not _HEX2.fullmatch(given):
        raise ProtocolError(f"{what}: checksum {given!r} is not two upper-case hex digits")
    if "$" in body or "\r" in body or "\n" in body:
        raise ProtocolError(f"{what}: reserved character inside the sentence")
    expected = nmea_checksum(body)
    if int(given, 16) != expected:
        raise ProtocolError(f"{what}: checksum {given} does not match computed {expected:02X}")
    fields = body.split(",")
    if fields[0] != address:
        raise ProtocolError(f"{what}: sentence is ${fields[0][:12]}, not ${address}")
    if len(fields) - 1 != n_fields:
        raise ProtocolError(f"{what}: expected {n_fields} fields, got {len(fields) - 1}")
    return fields[1:]


def sentence_address(data: str | bytes) -> str:
    """The address of a sentence ("GPGGA"), for dispatch, without checking the rest."""
    text = data.decode("ascii", "replace") if isinstance(data, bytes) else data
    head = text[1:].split(",", 1)[0].split("*", 1)[0]
    if not text.startswith("$") or not _ADDRESS.fullmatch(head):
        raise ProtocolError(f"NMEA: no sentence address in {text[:16]!r}")
    return head


def _nan_if_empty(text: str, what: str) -> float:
    """A null field (NMEA 0183: the value is not available) as NaN."""
    value = parse_optional_float(text, what)
    return math.nan if value is None else value


# --- time and position fields --------------------------------------------------------------


def _utc_parts(utc_seconds: float) -> tuple[datetime, int]:
    """The UTC date-time rounded to the millisecond, and its milliseconds."""
    # the bound is on the rounded time: the last half millisecond of 9999 rounds into 10000
    if not math.isfinite(utc_seconds) or not 0 <= utc_seconds < 253402300800 - 0.0005:
        raise ProtocolError(f"NMEA time: utc_seconds {utc_seconds!r} outside years 1970-9999")
    ms = round(utc_seconds * 1000)
    return _EPOCH + timedelta(milliseconds=ms), ms % 1000


def format_time(utc_seconds: float) -> str:
    when, ms = _utc_parts(utc_seconds)
    return f"{when:%H%M%S}.{ms:03d}"


def format_date(utc_seconds: float, style: str) -> tuple[str, ...]:
    """("ddmmyy",) for RMC, ("dd", "mm", "yyyy") for ZDA."""
    when, _ = _utc_parts(utc_seconds)
    return (f"{when:%d%m%y}",) if style == "rmc" else (f"{when:%d}", f"{when:%m}", f"{when:%Y}")


def parse_time(text: str, what: str) -> float:
    """hhmmss[.s...] as seconds of the day."""
    if not re.fullmatch(r"\d{6}(\.\d{1,6})?", text):
        raise ProtocolError(f"{what} time: expected hhmmss.ss, got {text[:20]!r}")
    hh, mm, ss = int(text[0:2]), int(text[2:4]), float(text[4:])
    if hh > 23 or mm > 59 or ss >= 61.0:
        raise ProtocolError(f"{what} time: {text!r} is not a time of day")
    return hh * 3600.0 + mm * 60.0 + ss


def utc_from_date(year: int, month: int, day: int, seconds_of_day: float, what: str) -> float:
    try:
        midnight = datetime(year, month, day, tzinfo=UTC)
    except ValueError:
        raise ProtocolError(f"{what} date: {year:04d}-{month:02d}-{day:02d} is no date") from None
    return (midnight - _EPOCH).total_seconds() + seconds_of_day


def format_angle(value_rad: float, degree_digits: int, hemispheres: str, what: str) -> list[str]:
    """Latitude (2 degree digits, 'NS') or longitude (3, 'EW') as [ddmm.mmmmmm, hemisphere];
    NaN (no fix) as two empty fields, as receivers send it."""
    if math.isnan(value_rad):
        return ["", ""]
    limit = 90.0 if degree_digits == 2 else 180.0
    degrees = math.degrees(value_rad)
    if not math.isfinite(degrees) or abs(degrees) > limit:
        raise ProtocolError(f"{what}: {degrees!r} degrees outside +-{limit:g}")
    micro_minutes = round(abs(degrees) * 60e6)  # integers so 59.9999996' carries into a degree
    whole, rest = divmod(micro_minutes, 60_000_000)
    text = f"{whole:0{degree_digits}d}{rest // 1_000_000:02d}.{rest % 1_000_000:06d}"
    return [text, hemispheres[0] if degrees >= 0 else hemispheres[1]]


def parse_angle(text: str, hemi: str, degree_digits: int, hemispheres: str, what: str) -> float:
    """ddmm.mmmm + hemisphere back to radians; two empty fields are NaN."""
    if text == "" and hemi == "":
        return math.nan
    if not re.fullmatch(rf"\d{{{degree_digits}}}\d{{2}}\.\d{{1,8}}", text):
        raise ProtocolError(f"{what}: expected {'d' * degree_digits}mm.mmmm, got {text[:20]!r}")
    whole, minutes = int(text[:degree_digits]), float(text[degree_digits:])
    limit = 90 if degree_digits == 2 else 180
    degrees = whole + minutes / 60.0
    if minutes >= 60.0 or degrees > limit:
        raise ProtocolError(f"{what}: {text!r} is not an angle within +-{limit}")
    if hemi not in hemispheres:
        raise ProtocolError(f"{what}: hemisphere must be one of {hemispheres!r}, got {hemi!r}")
    return math.radians(degrees if hemi == hemispheres[0] else -degrees)


# --- the sentences ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Gga:
    """$GPGGA: time, position and fix quality."""

    seconds_of_day: float  # s, UTC
    latitude: float  # rad
    longitude: float  # rad
    fix_quality: int  # 0 invalid, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 DR, 8 sim
    satellites: int
    hdop: float
    altitude: float = 0.0  # m above mean sea level (antenna)
    geoid_separation: float = 0.0  # m


def encode_gga(g: Gga) -> str:
    if not 0 <= g.fix_quality <= 9 or not 0 <= g.satellites <= 99:
        raise ProtocolError("$GPGGA: fix quality must be 0-9 and satellites 0-99")
    time = format_time(g.seconds_of_day)
    return build_sentence(
        [
            "GPGGA",
            time,
            *format_angle(g.latitude, 2, "NS", "$GPGGA latitude"),
            *format_angle(g.longitude, 3, "EW", "$GPGGA longitude"),
            str(g.fix_quality),
            f"{g.satellites:02d}",
            format_optional(g.hdop, 2, "$GPGGA hdop"),
            format_float(g.altitude, 2, "$GPGGA altitude"),
            "M",
            format_float(g.geoid_separation, 2, "$GPGGA geoid separation"),
            "M",
            "",
            "",
        ]
    )


def decode_gga(data: str | bytes) -> Gga:
    f = split_sentence(data, "GPGGA", 14)
    if f[9] != "M" or f[11] != "M":
        raise ProtocolError("$GPGGA: altitude and geoid separation units must be 'M'")
    quality = parse_int(f[5], "$GPGGA fix quality")
    if not 0 <= quality <= 9 or len(f[5]) != 1:
        raise ProtocolError(f"$GPGGA fix quality: {f[5]!r} is not a single digit 0-9")
    satellites = parse_int(f[6], "$GPGGA satellites")
    if not 0 <= satellites <= 99:
        raise ProtocolError(f"$GPGGA satellites: {satellites} outside 0-99")
    return Gga(
        seconds_of_day=parse_time(f[0], "$GPGGA"),
        latitude=parse_angle(f[1], f[2], 2, "NS", "$GPGGA latitude"),
        longitude=parse_angle(f[3], f[4], 3, "EW", "$GPGGA longitude"),
        fix_quality=quality,
        satellites=satellites,
        hdop=_nan_if_empty(f[7], "$GPGGA hdop"),
        altitude=parse_float(f[8], "$GPGGA altitude"),
        geoid_separation=parse_float(f[10], "$GPGGA geoid separation"),
    )


@dataclass(frozen=True)
class Rmc:
    """$GPRMC: recommended minimum (time, date, status, position, speed and course)."""

    utc_seconds: float  # s since 1970-01-01T00:00:00Z
    valid: bool  # status A / V
    latitude: float  # rad
    longitude: float  # rad
    speed_knots: float | None = None  # over ground; empty when unknown
    course_deg: float | None = None  # true, over ground


def encode_rmc(r: Rmc) -> str:
    return build_sentence(
        [
            "GPRMC",
            format_time(r.utc_seconds),
            "A" if r.valid else "V",
            *format_angle(r.latitude, 2, "NS", "$GPRMC latitude"),
            *format_angle(r.longitude, 3, "EW", "$GPRMC longitude"),
            format_optional(r.speed_knots, 2, "$GPRMC speed"),
            format_optional(r.course_deg, 2, "$GPRMC course"),
            *format_date(r.utc_seconds, "rmc"),
            "",
            "",
            "A" if r.valid else "N",
        ]
    )


def decode_rmc(data: str | bytes) -> Rmc:
    f = split_sentence(data, "GPRMC", 12)
    if f[1] not in ("A", "V"):
        raise ProtocolError(f"$GPRMC status: expected A or V, got {f[1]!r}")
    if not re.fullmatch(r"\d{6}", f[8]):
        raise ProtocolError(f"$GPRMC date: expected ddmmyy, got {f[8][:10]!r}")
    if f[9] != "" or f[10] != "" or f[11] not in ("A", "D", "E", "M", "S", "N"):
        raise ProtocolError("$GPRMC: magnetic variation must be empty and mode one of ADEMSN")
    day, month, yy = int(f[8][0:2]), int(f[8][2:4]), int(f[8][4:6])
    year = 2000 + yy if yy < 80 else 1900 + yy  # the NMEA two-digit year pivot
    seconds = parse_time(f[0], "$GPRMC")
    return Rmc(
        utc_seconds=utc_from_date(year, month, day, seconds, "$GPRMC"),
        valid=f[1] == "A",
        latitude=parse_angle(f[2], f[3], 2, "NS", "$GPRMC latitude"),
        longitude=parse_angle(f[4], f[5], 3, "EW", "$GPRMC longitude"),
        speed_knots=parse_optional_float(f[6], "$GPRMC speed"),
        course_deg=parse_optional_float(f[7], "$GPRMC course"),
    )


def encode_zda(utc_seconds: float) -> str:
    """$GPZDA,hhmmss.sss,dd,mm,yyyy,00,00: the date a consumer needs beside GGA's time."""
    return build_sentence(
        ["GPZDA", format_time(utc_seconds), *format_date(utc_seconds, "zda"), "00", "00"]
    )


def decode_zda(data: str | bytes) -> float:
    """Seconds since 1970-01-01T00:00:00Z (the local-zone fields must be 00,00: UTC)."""
    f = split_sentence(data, "GPZDA", 6)
    if not (re.fullmatch(r"\d{2}", f[1]) and re.fullmatch(r"\d{2}", f[2])):
        raise ProtocolError("$GPZDA: day and month must be two digits")
    if not re.fullmatch(r"\d{4}", f[3]) or f[4] != "00" or f[5] != "00":
        raise ProtocolError("$GPZDA: year must be four digits and the zone 00,00")
    seconds = parse_time(f[0], "$GPZDA")
    return utc_from_date(int(f[3]), int(f[2]), int(f[1]), seconds, "$GPZDA")


def encode_hdt(heading_rad: float) -> str:
    """$HEHDT,x.xxx,T: true heading in degrees [0, 360); NaN as an empty field."""
    degrees = math.degrees(heading_rad) % 360.0
    text = format_optional(degrees, 3, "$HEHDT heading")
    return build_sentence(["HEHDT", "0.000" if text == "360.000" else text, "T"])


def decode_hdt(data: str | bytes) -> float:
    """Heading in radians [0, 2 pi)."""
    f = split_sentence(data, "HEHDT", 2)
    if f[1] != "T":
        raise ProtocolError(f"$HEHDT: reference must be 'T' (true), got {f[1]!r}")
    degrees = _nan_if_empty(f[0], "$HEHDT heading")
    if not 0.0 <= degrees < 360.0 and not math.isnan(degrees):
        raise ProtocolError(f"$HEHDT heading: {degrees} outside [0, 360)")
    return math.radians(degrees)
