"""Fast paths for the gps and hipap frames (one a simulated second each, four sentences).

As frame_fastpath: in the common case (every value finite, every field filled) a frame is a
few templates to encode and one regex to decode; None otherwise, and measurement_frames
takes its readable per-field path (the oracle of test_codec_identity.py, and the source of
every error message). The field functions of nmea.py that are already cheap (format_angle,
parse_time, parse_angle, utc_from_date) are used as they are; what is new is the time and
date of a utc_seconds by integer arithmetic instead of a datetime and strftime.
"""

from __future__ import annotations

import math
import re
from datetime import date

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.frame_fastpath import (
    DECIMAL,
    ENVELOPE,
    envelope,
    finite,
    heading_text,
    numbers,
)
from hilbench.protocol.nmea import (
    format_angle,
    framed_sentence,
    nmea_checksum,
    parse_angle,
    parse_time,
    utc_from_date,
)
from hilbench.sensors.messages import GpsFix, HipapFix

_EPOCH_DAY = date(1970, 1, 1).toordinal()
# nmea._utc_parts takes up to year 9999; the last quarter hour of it (where rounding to the
# millisecond could leave the calendar) is left to it
_LAST_UTC = 253402300800.0 - 900.0
_TRANSPONDER = re.compile(r"[A-Z][0-9]{2,3}")  # as psimssb._TRANSPONDER


def _clock(utc_seconds: float) -> tuple[str, date] | None:
    """hhmmss.sss and the date, of utc_seconds rounded to the millisecond as nmea._utc_parts
    rounds it (the same integer, so the same digits as its datetime gives)."""
    if not 0.0 <= utc_seconds < _LAST_UTC:
        return None
    ms = round(utc_seconds * 1000)
    days, ms_of_day = divmod(ms, 86_400_000)
    seconds, milli = divmod(ms_of_day, 1000)
    hh, rest = divmod(seconds, 3600)
    mm, ss = divmod(rest, 60)
    return f"{hh:02d}{mm:02d}{ss:02d}.{milli:03d}", date.fromordinal(_EPOCH_DAY + days)


def _zda(utc_seconds: float) -> str | None:
    clock = _clock(utc_seconds)
    if clock is None:
        return None
    time, day = clock
    return framed_sentence(f"GPZDA,{time},{day.day:02d},{day.month:02d},{day.year:04d},00,00")


# --- encoders ----------------------------------------------------------------------------

# time, latitude, N/S, longitude, E/W, quality, satellites, hdop; altitude and geoid
# separation 0 (Gga's defaults), no DGPS age and station
_GGA = "GPGGA,%s,%s,%s,%s,%s,%d,%02d,%.2f,0.00,M,0.00,M,,"
_SHIP = "!init" + ";" * 14 + "%.3f;%.3f;%s\r\n"  # Navipac N_s, E_s, psi_s only


def encode_gps(m: GpsFix, utc_epoch: float) -> bytes | None:
    head = envelope("gps", m.sensor)
    utc = m.utc_seconds + utc_epoch
    raw = (m.t, m.t_arrival, m.latitude, m.longitude, m.north, m.east, m.heading, m.hdop)
    if head is None or not finite(*raw, utc) or not _counts_fit(m.fix_quality, m.satellites):
        return None
    heading = math.degrees(m.heading) % 360.0  # as encode_hdt
    clock, zda = _clock(utc % 86400.0), _zda(utc)
    if clock is None or zda is None or not math.isfinite(heading):
        return None
    try:
        position = (*format_angle(m.latitude, 2, "NS", ""), *format_angle(m.longitude, 3, "EW", ""))
    except ProtocolError:  # a latitude beyond 90 degrees: the readable path names it
        return None
    gga = numbers(_GGA, (clock[0], *position, m.fix_quality, m.satellites, m.hdop))
    psi = heading_text(heading)  # the ship's heading twice: $HEHDT and Navipac psi_s
    ship = numbers(_SHIP, (m.north, m.east, psi))
    hdt = framed_sentence(f"HEHDT,{psi},T")
    valid = "1" if m.valid else "0"
    frame = head + numbers("%.6f,%.6f,%s\r\n", (m.t, m.t_arrival, valid))
    return (frame + framed_sentence(gga) + zda + hdt + ship).encode("ascii")


def _counts_fit(fix_quality: int, satellites: int) -> bool:
    """Plain integers in the ranges encode_gga accepts."""
    kinds = type(fix_quality) is int and type(satellites) is int
    return kinds and 0 <= fix_quality <= 9 and 0 <= satellites <= 99


# time, transponder, status, no error code, Cartesian, orientation, measured, X, Y, depth,
# expected accuracy, no additional values
_SSB = "PSIMSSB,%s,%s,%s,,C,%s,M,%.3f,%.3f,%.3f,%.3f,N,,"
_ROV = "!init;%.3f;%.3f;%.3f" + ";" * 13 + "\r\n"  # Navipac N, E, Z only


def encode_hipap(m: HipapFix, utc_epoch: float) -> bytes | None:
    head = envelope("hipap", m.sensor)
    utc = m.utc_seconds + utc_epoch
    coordinates = (m.y_ship, m.x_ship, m.east_rel, m.north_rel, m.north, m.east)
    if head is None or not finite(m.t, m.t_arrival, *coordinates, m.depth, m.expected_accuracy):
        return None
    transponder = m.transponder
    if not isinstance(transponder, str) or not _TRANSPONDER.fullmatch(transponder):
        return None
    clock, zda = _clock(utc % 86400.0), _zda(utc)
    if clock is None or zda is None:
        return None
    status = "A" if m.valid else "V"
    tail = (m.depth, m.expected_accuracy)
    heading_up = numbers(_SSB, (clock[0], transponder, status, "H", m.y_ship, m.x_ship, *tail))
    north_up = numbers(_SSB, (clock[0], transponder, status, "N", m.east_rel, m.north_rel, *tail))
    rov = numbers(_ROV, (m.north, m.east, m.depth))
    valid = "1" if m.valid else "0"
    frame = head + numbers("%.6f,%.6f,%s\r\n", (m.t, m.t_arrival, valid))
    return (frame + framed_sentence(heading_up) + framed_sentence(north_up) + zda + rov).encode(
        "ascii"
    )


# --- decoders ----------------------------------------------------------------------------

_TIME = rb"(\d{6}(?:\.\d{1,6})?)"  # as nmea.parse_time
_CHECKSUM = rb"\*([0-9A-F]{2})\r\n"
_ZDA = rb"\$(GPZDA," + _TIME + rb",(\d{2}),(\d{2}),(\d{4}),00,00)" + _CHECKSUM
_GPS_FRAME = re.compile(
    rb"#gps," + ENVELOPE + rb"\r\n"
    rb"\$(GPGGA," + _TIME + rb",(\d{4}\.\d{1,8}),([NS]),(\d{5}\.\d{1,8}),([EW]),(\d),(\d{1,2}),"
    + DECIMAL + rb"," + DECIMAL + rb",M," + DECIMAL + rb",M,,)" + _CHECKSUM
    + _ZDA
    + rb"\$(HEHDT," + DECIMAL + rb",T)" + _CHECKSUM
    + rb"!init" + rb";" * 14 + DECIMAL + rb";" + DECIMAL + rb";" + DECIMAL + rb"\r\n"
)  # fmt: skip
_SSB_LINE = (
    rb"\$(PSIMSSB," + _TIME + rb",([A-Z][0-9]{2,3}),([AV]),,C,%s,M,"
    + rb",".join([DECIMAL] * 4) + rb",N,,)" + _CHECKSUM
)  # fmt: skip
_HIPAP_FRAME = re.compile(
    rb"#hipap," + ENVELOPE + rb"\r\n"
    + _SSB_LINE % b"H" + _SSB_LINE % b"N" + _ZDA
    + rb"!init;" + rb";".join([DECIMAL] * 3) + rb";" * 13 + rb"\r\n"
)  # fmt: skip


def _checksums_match(*pairs: tuple[bytes, bytes]) -> bool:
    """(sentence body, its *HH) pairs, each as nmea.split_sentence checks it."""
    return all(int(given, 16) == nmea_checksum(body.decode("ascii")) for body, given in pairs)


def _zda_utc(time: bytes, day: bytes, month: bytes, year: bytes) -> float:
    """As nmea.decode_zda; ProtocolError for a date or time that is none."""
    seconds = parse_time(time.decode("ascii"), "$GPZDA")
    return utc_from_date(int(year), int(month), int(day), seconds, "$GPZDA")


def decode_gps(payload: bytes, utc_epoch: float) -> GpsFix | None:
    match = _GPS_FRAME.fullmatch(payload)
    if match is None:
        return None
    (sensor, t, t_arrival, valid, gga, time, lat, ns, lon, ew, quality, satellites, hdop,
     _altitude, _separation, gga_sum, zda, zda_time, day, month, year, zda_sum,
     hdt, heading, hdt_sum, north, east, psi) = match.groups()  # fmt: skip
    if not _checksums_match((gga, gga_sum), (zda, zda_sum), (hdt, hdt_sum)):
        return None
    degrees, psi_degrees = float(heading), float(psi)
    if not (0.0 <= degrees < 360.0 and 0.0 <= psi_degrees < 360.0):
        return None
    try:
        seconds_of_day = parse_time(time.decode("ascii"), "$GPGGA")
        latitude = parse_angle(lat.decode("ascii"), ns.decode("ascii"), 2, "NS", "")
        longitude = parse_angle(lon.decode("ascii"), ew.decode("ascii"), 3, "EW", "")
        utc = _zda_utc(zda_time, day, month, year)
    except ProtocolError:  # the readable path names what is wrong
        return None
    if abs((utc % 86400.0) - seconds_of_day) > 0.0015:  # as measurement_frames._decode_gps
        return None
    return GpsFix(
        sensor.decode("ascii"),
        float(t),
        float(t_arrival),
        valid == b"1",
        latitude=latitude,
        longitude=longitude,
        north=float(north),
        east=float(east),
        heading=math.radians(degrees),
        fix_quality=int(quality),
        satellites=int(satellites),
        hdop=float(hdop),
        utc_seconds=utc - utc_epoch,
    )


def decode_hipap(payload: bytes, utc_epoch: float) -> HipapFix | None:
    match = _HIPAP_FRAME.fullmatch(payload)
    if match is None:
        return None
    (sensor, t, t_arrival, valid,
     up, up_time, transponder, _, up_x, up_y, depth, accuracy, up_sum,
     north_up, north_time, _, _, east_rel, north_rel, _, _, north_sum,
     zda, zda_time, day, month, year, zda_sum, north, east, _z) = match.groups()  # fmt: skip
    if not _checksums_match((up, up_sum), (north_up, north_sum), (zda, zda_sum)):
        return None
    try:
        parse_time(up_time.decode("ascii"), "$PSIMSSB")
        parse_time(north_time.decode("ascii"), "$PSIMSSB")
        utc = _zda_utc(zda_time, day, month, year)
    except ProtocolError:
        return None
    return HipapFix(
        sensor.decode("ascii"),
        float(t),
        float(t_arrival),
        valid == b"1",
        transponder=transponder.decode("ascii"),
        x_ship=float(up_y),
        y_ship=float(up_x),
        north_rel=float(north_rel),
        east_rel=float(east_rel),
        depth=float(depth),
        north=float(north),
        east=float(east),
        expected_accuracy=float(accuracy),
        utc_seconds=utc - utc_epoch,
    )
