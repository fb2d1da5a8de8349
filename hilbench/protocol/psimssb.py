"""$PSIMSSB: the Kongsberg HiPAP/HPR SSBL position sentence (thesis 4.5.2, appendix B.2.2).

  $PSIMSSB,hhmmss.sss,Tp,Status,Err,Coord,Orient,Filter,X,Y,Depth,ExpAcc,AddInfo,Add1,Add2*hh

Axis convention hilbench emits and expects (Cartesian, Coord = C), X to the right and Y up
as on a chart, as third-party descriptions of the sentence give it (Navis: H = Stbd/Fwrd,
N = N/E; Tritech: X or Easting, Y or Northing):
  Orient H (vessel heading up):  X = starboard (HipapFix.y_ship), Y = forward (x_ship)
  Orient N (north up):           X = east (east_rel),             Y = north (north_rel)
Depth is positive down. Check this against the Kongsberg manual of your own APOS version.
Numbers: metres with 3 decimals; a NaN coordinate is an empty field and decodes as NaN.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.fields import (
    format_float,
    format_optional,
    parse_optional_float,
)
from hilbench.protocol.nmea import build_sentence, format_time, parse_time, split_sentence

_TRANSPONDER = re.compile(r"[A-Z][0-9]{2,3}")
_CODES = {"coord": "CPUR", "orient": "HNE", "filter": "MFP", "add": "NCIDTV"}


@dataclass(frozen=True)
class Psimssb:
    seconds_of_day: float  # s, UTC
    transponder: str  # B01, M17, ...
    valid: bool  # Status A / V
    error_code: str  # "" or three characters
    coordinate_system: str  # C Cartesian, P polar, U UTM, R radians
    orientation: str  # H heading up, N north up, E east-north
    filter: str  # M measured, F filtered, P predicted
    x: float  # m (see the axis convention above)
    y: float  # m
    depth: float  # m, positive down
    expected_accuracy: float | None  # m; empty on the wire when the unit gives none
    additional_info: str = "N"
    additional_1: float | None = None
    additional_2: float | None = None


def _nan_if_empty(text: str, what: str) -> float:
    """An empty coordinate (no fix) as NaN."""
    value = parse_optional_float(text, what)
    return math.nan if value is None else value


def _check_codes(s: Psimssb) -> None:
    if not _TRANSPONDER.fullmatch(s.transponder):
        raise ProtocolError(f"$PSIMSSB transponder: {s.transponder[:8]!r} is not like B01")
    if s.error_code and not re.fullmatch(r"[A-Z0-9]{3}", s.error_code):
        raise ProtocolError(f"$PSIMSSB error code: {s.error_code[:8]!r} is not 3 characters")
    for name, value in (
        ("coord", s.coordinate_system),
        ("orient", s.orientation),
        ("filter", s.filter),
        ("add", s.additional_info),
    ):
        if len(value) != 1 or value not in _CODES[name]:
            raise ProtocolError(f"$PSIMSSB {name}: {value[:4]!r} not one of {_CODES[name]}")


def encode_psimssb(s: Psimssb) -> str:
    _check_codes(s)
    add = [
        "" if v is None else format_float(v, 3, "$PSIMSSB additional")
        for v in (s.additional_1, s.additional_2)
    ]
    return build_sentence(
        [
            "PSIMSSB",
            format_time(s.seconds_of_day),
            s.transponder,
            "A" if s.valid else "V",
            s.error_code,
            s.coordinate_system,
            s.orientation,
            s.filter,
            format_optional(s.x, 3, "$PSIMSSB X"),
            format_optional(s.y, 3, "$PSIMSSB Y"),
            format_optional(s.depth, 3, "$PSIMSSB depth"),
            format_optional(s.expected_accuracy, 3, "$PSIMSSB expected accuracy"),
            s.additional_info,
            *add,
        ]
    )


def decode_psimssb(data: str | bytes) -> Psimssb:
    f = split_sentence(data, "PSIMSSB", 14)
    if f[2] not in ("A", "V"):
        raise ProtocolError(f"$PSIMSSB status: expected A or V, got {f[2][:4]!r}")
    s = Psimssb(
        seconds_of_day=parse_time(f[0], "$PSIMSSB"),
        transponder=f[1],
        valid=f[2] == "A",
        error_code=f[3],
        coordinate_system=f[4],
        orientation=f[5],
        filter=f[6],
        x=_nan_if_empty(f[7], "$PSIMSSB X"),
        y=_nan_if_empty(f[8], "$PSIMSSB Y"),
        depth=_nan_if_empty(f[9], "$PSIMSSB depth"),
        expected_accuracy=parse_optional_float(f[10], "$PSIMSSB expected accuracy"),
        additional_info=f[11],
        additional_1=parse_optional_float(f[12], "$PSIMSSB first additional value"),
        additional_2=parse_optional_float(f[13], "$PSIMSSB second additional value"),
    )
    _check_codes(s)
    return s
