"""The ROV string the bench sends to the control system (thesis section 4.4.1).

  d,alt,n_turns,phi_C,r,roll,pitch,p,q

Nine comma-separated fields. The thesis defines the first five and leaves four trailing empty
fields "to match with values expected in the control system"; hilbench may fill those with
the IMU's roll, pitch, p and q, and a decoder accepts them empty (the thesis form
`d,alt,n_turns,phi_C,r,,,,`).
  d        m, depth from the pressure gauge, positive down (3 decimals)
  alt      m, altitude over the seabed from the DVL (3 decimals)
  n_turns  integer, complete turns of the compass heading
  phi_C    degrees [0, 360] (360 only by rounding), heading within the turn (4 decimals)
  r        degrees/s, yaw rate from the IMU (4 decimals)
  roll, pitch  degrees (4 decimals);  p, q  degrees/s (4 decimals)
An empty field means "not updated"; the string ends with CR LF on a byte stream.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.fields import (
    ascii_text,
    format_optional,
    parse_int,
    parse_optional_float,
)

MAX_ROV_CHARS = 300
N_FIELDS = 9
_ANGLES = ("phi_C", "r", "roll", "pitch", "p", "q")
_ANGLE_WHAT = tuple(f"ROV string {n}" for n in _ANGLES)  # error prefixes, built once


@dataclass(frozen=True)
class RovString:
    d: float | None = None  # m
    alt: float | None = None  # m
    n_turns: int | None = None
    phi_C: float | None = None  # rad inside, degrees on the wire
    r: float | None = None  # rad/s inside, degrees/s on the wire
    roll: float | None = None  # rad
    pitch: float | None = None  # rad
    p: float | None = None  # rad/s
    q: float | None = None  # rad/s


def _degrees(value: float | None) -> float | None:
    return None if value is None else math.degrees(value)


def encode_rov_string(s: RovString) -> str:
    phi = _degrees(s.phi_C)
    if phi is not None and not math.isnan(phi) and not 0.0 <= phi <= 360.0:
        raise ProtocolError(f"ROV string phi_C: {phi} degrees outside [0, 360]")
    angles = (phi, *(_degrees(v) for v in (s.r, s.roll, s.pitch, s.p, s.q)))
    parts = [
        format_optional(s.d, 3, "ROV string d"),
        format_optional(s.alt, 3, "ROV string alt"),
        "" if s.n_turns is None else str(int(s.n_turns)),
        *[format_optional(a, 4, w) for a, w in zip(angles, _ANGLE_WHAT, strict=True)],
    ]
    return ",".join(parts) + "\r\n"


def decode_rov_string(data: str | bytes) -> RovString:
    text = ascii_text(data, "ROV string") if isinstance(data, bytes) else data
    if len(text) > MAX_ROV_CHARS:
        raise ProtocolError(f"ROV string: longer than {MAX_ROV_CHARS} characters")
    parts = text.removesuffix("\r\n").split(",")
    if len(parts) != N_FIELDS:
        raise ProtocolError(f"ROV string: expected {N_FIELDS} fields, got {len(parts)}")
    if parts[2] and not re.fullmatch(r"-?\d{1,9}", parts[2]):
        raise ProtocolError(f"ROV string n_turns: expected an integer, got {parts[2][:20]!r}")
    angles = {
        name: parse_optional_float(part, what)
        for name, what, part in zip(_ANGLES, _ANGLE_WHAT, parts[3:], strict=True)
    }
    phi = angles["phi_C"]
    if phi is not None and not 0.0 <= phi <= 360.0:
        raise ProtocolError(f"ROV string phi_C: {phi} degrees outside [0, 360]")
    return RovString(
        d=parse_optional_float(parts[0], "ROV string d"),
        alt=parse_optional_float(parts[1], "ROV string alt"),
        n_turns=parse_int(parts[2], "ROV string n_turns") if parts[2] else None,
        **{k: (None if v is None else math.radians(v)) for k, v in angles.items()},
    )
