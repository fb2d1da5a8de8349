"""Fast paths for the three frequent measurement frames: imu, dvl and pressure.

The lockstep link sends 19 of these a simulated second, and encoding and decoding them is on
its critical path (issue #5). In the common case (every value finite, every field filled) a
frame is one printf template to encode and one regex to decode, instead of a function call
and a regex per field. Each function here returns None outside that case, and the caller
(measurement_frames) then takes its readable per-field path, which stays the oracle: the
tests (test_codec_identity.py) check that both give the same bytes and the same values, and
every error, with its message, still comes from the readable path.

The layouts are measurement_frames' (its module docstring), with the Navipac and ROV string
field orders of navipac.py and rov_string.py.
"""

from __future__ import annotations

import math
import re

from hilbench.protocol.fields import SENSOR_NAME
from hilbench.protocol.nmea import framed_sentence, nmea_checksum
from hilbench.sensors.messages import DepthReading, DvlReading, ImuReading

# format_float writes a value that rounds to zero as 0.000, never -0.000: a minus, a zero
# and only zero decimals up to the end of the number is such a field.
_NEGATIVE_ZERO = re.compile(r"-(0\.0+)(?![0-9])")


def finite(*values: float) -> bool:
    """Every value a finite number: one NaN or infinity makes the sum NaN or infinite (a sum
    that overflows only sends a finite frame down the readable path)."""
    try:
        return math.isfinite(sum(values))
    except (TypeError, ValueError, OverflowError):  # None, not a number, an int beyond a
        return False  # float: the readable path decides what that is, in its own order


def numbers(template: str, values: tuple[object, ...]) -> str:
    """`template` (number conversions only) filled as format_float would write each field."""
    text = template % values
    return _NEGATIVE_ZERO.sub(r"\1", text) if _NEGATIVE_ZERO.search(text) else text


def envelope(kind: str, sensor: str) -> str | None:
    """`#kind,sensor,`; the numbers follow. None for a name the readable path rejects."""
    if not isinstance(sensor, str) or not SENSOR_NAME.fullmatch(sensor):
        return None
    return f"#{kind},{sensor},"


def heading_text(degrees: float) -> str:
    """A finite heading in [0, 360] as $HEHDT and Navipac psi_s write it (3 decimals)."""
    text = f"{degrees:.3f}"  # degrees is a float (a modulo), for which this is "%.3f"
    return "0.000" if text == "360.000" else text  # just below 360 rounds to the next turn


# --- encoders ----------------------------------------------------------------------------

# envelope numbers and valid flag; ROV string n_turns..q (d, alt empty); $HEHDT body
_IMU = "%.6f,%.6f,%s\r\n,,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\r\n"


def encode_imu(m: ImuReading) -> bytes | None:
    head = envelope("imu", m.sensor)
    raw = (m.t, m.t_arrival, m.heading, m.phi_c, m.r, m.roll, m.pitch, m.p, m.q)
    if head is None or type(m.n_turns) is not int or not finite(*raw):
        return None
    phi, r = math.degrees(m.phi_c), math.degrees(m.r)
    roll, pitch = math.degrees(m.roll), math.degrees(m.pitch)
    p, q = math.degrees(m.p), math.degrees(m.q)
    heading = math.degrees(m.heading) % 360.0  # as encode_hdt
    if not 0.0 <= phi <= 360.0 or not finite(r, roll, pitch, p, q, heading):
        return None  # out of range, or so large in radians that degrees overflow
    valid = "1" if m.valid else "0"
    body = numbers(_IMU, (m.t, m.t_arrival, valid, m.n_turns, phi, r, roll, pitch, p, q))
    hdt = framed_sentence(f"HEHDT,{heading_text(heading)},T")
    return (head + body + hdt).encode("ascii")


# envelope numbers, valid flag and bottom lock; Navipac u_b..w_w (4 decimals), a1..a4 (3),
# the rest empty; ROV string alt only
_DVL = (
    "%.6f,%.6f,%s,%s\r\n!init;;;;%.4f;%.4f;%.4f;%.4f;%.4f;%.4f;%.3f;%.3f;%.3f;%.3f;;;\r\n"
    ",%.3f,,,,,,,\r\n"
)


def encode_dvl(m: DvlReading) -> bytes | None:
    a1, a2, a3, a4 = m.altitudes  # first, as the readable path (a wrong length: ValueError)
    head = envelope("dvl", m.sensor)
    speeds = (m.u_b, m.v_b, m.w_b, m.u_w, m.v_w, m.w_w)
    if head is None or not finite(m.t, m.t_arrival, *speeds, a1, a2, a3, a4, m.altitude):
        return None
    flags = ("1" if m.valid else "0", "1" if m.bottom_lock else "0")
    body = numbers(_DVL, (m.t, m.t_arrival, *flags, *speeds, a1, a2, a3, a4, m.altitude))
    return (head + body).encode("ascii")


_PRESSURE = "%.6f,%.6f,%s,%.1f\r\n%.3f,,,,,,,,\r\n"  # envelope with pressure; ROV string d


def encode_pressure(m: DepthReading) -> bytes | None:
    head = envelope("pressure", m.sensor)
    if head is None or not finite(m.t, m.t_arrival, m.pressure, m.depth):
        return None
    valid = "1" if m.valid else "0"
    body = numbers(_PRESSURE, (m.t, m.t_arrival, valid, m.pressure, m.depth))
    return (head + body).encode("ascii")


# --- decoders ----------------------------------------------------------------------------

# A number the readable parse_float accepts, at most 32 characters; ".5" and other rarer
# forms it also accepts do not match and go down the readable path.
DECIMAL = rb"([+-]?\d{1,20}(?:\.\d{0,10})?)"
ENVELOPE = rb"([A-Za-z0-9_.-]{1,32})," + DECIMAL + rb"," + DECIMAL + rb",([01])"

# envelope; ROV string with d and alt empty, n_turns as rov_string accepts it; $HEHDT
_IMU_FRAME = re.compile(
    rb"#imu," + ENVELOPE + rb"\r\n"
    rb",,(-?\d{1,9})" + rb"," + rb",".join([DECIMAL] * 6) + rb"\r\n"
    rb"\$(HEHDT," + DECIMAL + rb",T)\*([0-9A-F]{2})\r\n"
)
# envelope with bottom lock; Navipac u_b..a4 (N, E, Z and N_s, E_s, psi_s empty); ROV alt
_DVL_FRAME = re.compile(
    rb"#dvl," + ENVELOPE + rb",([01])\r\n"
    rb"!init;;;;" + rb";".join([DECIMAL] * 10) + rb";;;\r\n"
    rb"," + DECIMAL + rb",,,,,,,\r\n"
)
# envelope with pressure; ROV string d only
_PRESSURE_FRAME = re.compile(
    rb"#pressure," + ENVELOPE + rb"," + DECIMAL + rb"\r\n" + DECIMAL + rb",{8}\r\n"
)


def decode_imu(payload: bytes) -> ImuReading | None:
    match = _IMU_FRAME.fullmatch(payload)
    if match is None:
        return None
    sensor, t, t_arrival, valid, n_turns, *angles, hdt, heading, checksum = match.groups()
    phi, r, roll, pitch, p, q = map(float, angles)
    degrees = float(heading)
    if not (0.0 <= phi <= 360.0 and 0.0 <= degrees < 360.0):
        return None
    if int(checksum, 16) != nmea_checksum(hdt.decode("ascii")):
        return None
    return ImuReading(
        sensor.decode("ascii"),
        float(t),
        float(t_arrival),
        valid == b"1",
        heading=math.radians(degrees),
        n_turns=int(n_turns),
        phi_c=math.radians(phi),
        roll=math.radians(roll),
        pitch=math.radians(pitch),
        p=math.radians(p),
        q=math.radians(q),
        r=math.radians(r),
    )


def decode_dvl(payload: bytes) -> DvlReading | None:
    match = _DVL_FRAME.fullmatch(payload)
    if match is None:
        return None
    sensor, t, t_arrival, valid, lock, *numbers = match.groups()
    u_b, v_b, w_b, u_w, v_w, w_w, a1, a2, a3, a4, altitude = map(float, numbers)
    return DvlReading(
        sensor.decode("ascii"),
        float(t),
        float(t_arrival),
        valid == b"1",
        bottom_lock=lock == b"1",
        u_b=u_b,
        v_b=v_b,
        w_b=w_b,
        u_w=u_w,
        v_w=v_w,
        w_w=w_w,
        altitudes=(a1, a2, a3, a4),
        altitude=altitude,
    )


def decode_pressure(payload: bytes) -> DepthReading | None:
    match = _PRESSURE_FRAME.fullmatch(payload)
    if match is None:
        return None
    sensor, t, t_arrival, valid, pressure, depth = match.groups()
    return DepthReading(
        sensor.decode("ascii"),
        float(t),
        float(t_arrival),
        valid == b"1",
        pressure=float(pressure),
        depth=float(depth),
    )
