"""Lenient decoding of sentences as real receivers write them, for external logs only.

The bench's own wire output and its parsing of what the control system sends stay strict
(nmea.py, psimssb.py, navipac.py, rov_string.py). A sea-trial log, though, comes from
receivers that speak other dialects of NMEA 0183, and the comparison must read them:

- any talker: $GNGGA, $GLGGA, $INHDT, $GPHDT (not only $GPGGA and $HEHDT);
- the checksum in lower-case hex, or absent (NMEA 0183 makes it optional for most
  sentences); a checksum that is present must still match;
- $--RMC with 11 fields (NMEA 2.x, no mode indicator), 12 (3.0) or 13 (4.1, with the
  navigation status), and with the magnetic variation filled in;
- $--ZDA with empty local-zone fields;
- the thesis form of the ROV string with fewer than nine fields.

Each function normalises the sentence to the strict form and hands it to the strict
decoder, so every field is still checked as strictly as on the wire.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.navipac import NavipacString, decode_navipac
from hilbench.protocol.nmea import (
    MAX_SENTENCE_CHARS,
    Gga,
    Rmc,
    decode_gga,
    decode_hdt,
    decode_rmc,
    decode_zda,
    framed_sentence,
    nmea_checksum,
)
from hilbench.protocol.psimssb import Psimssb, decode_psimssb
from hilbench.protocol.rov_string import N_FIELDS, RovString, decode_rov_string

_SENTENCE = re.compile(r"\$([A-Z][A-Z0-9]{1,9}),([^*$]*)(?:\*([0-9A-Fa-f]{2}))?\s*")
_TALKER = re.compile(r"[A-Z]{2}")


@dataclass(frozen=True)
class Sentence:
    """A sentence framed and checked: talker ("GN"), type ("GGA"), fields after the address."""

    talker: str
    kind: str
    fields: list[str]


def split_lenient(text: str) -> Sentence:
    """Frame and checksum of a sentence as receivers write it; raises ProtocolError."""
    text = text.strip()
    if len(text) > MAX_SENTENCE_CHARS:
        raise ProtocolError(f"NMEA: sentence longer than {MAX_SENTENCE_CHARS} characters")
    m = _SENTENCE.fullmatch(text)
    if m is None:
        raise ProtocolError(f"NMEA: not a sentence: {text[:24]!r}")
    address, body, given = m.group(1), m.group(2), m.group(3)
    if given is not None:
        computed = nmea_checksum(f"{address},{body}")
        if int(given, 16) != computed:
            raise ProtocolError(
                f"${address}: checksum {given} does not match computed {computed:02X}"
            )
    if address.startswith("P"):  # proprietary: $PSIMSSB
        return Sentence("P", address[1:], body.split(","))
    if len(address) != 5 or not _TALKER.fullmatch(address[:2]):
        raise ProtocolError(f"NMEA: address ${address[:10]} is not a talker and a type")
    return Sentence(address[:2], address[2:], body.split(","))


def _strict(address: str, fields: list[str]) -> str:
    return framed_sentence(",".join([address, *fields]))


def decode_gga_lenient(text: str) -> Gga:
    """$--GGA from any talker."""
    s = _expect(text, "GGA")
    return decode_gga(_strict("GPGGA", s.fields))


def decode_rmc_lenient(text: str) -> tuple[Rmc, float | None]:
    """$--RMC with 11, 12 or 13 fields; returns the fix and the magnetic variation in
    degrees (east positive), None when not given."""
    s = _expect(text, "RMC")
    f = list(s.fields)
    if len(f) == 11:  # NMEA 2.x: no mode indicator; status V means no fix
        f.append("A" if f[1] == "A" else "N")
    elif len(f) == 13:  # NMEA 4.1: the navigation status follows the mode
        f = f[:12]
    if len(f) != 12:
        raise ProtocolError(f"${s.talker}RMC: expected 11 to 13 fields, got {len(s.fields)}")
    variation = _variation(f[9], f[10], f"${s.talker}RMC")
    f[9] = f[10] = ""
    return decode_rmc(_strict("GPRMC", f)), variation


def _variation(value: str, hemi: str, what: str) -> float | None:
    if value == "" and hemi == "":
        return None
    if not re.fullmatch(r"\d{1,3}(\.\d+)?", value) or hemi not in ("E", "W"):
        raise ProtocolError(f"{what} magnetic variation: {value[:10]!r},{hemi[:2]!r}")
    return float(value) if hemi == "E" else -float(value)


def decode_zda_lenient(text: str) -> float:
    """$--ZDA, the local-zone fields empty or given (the time is UTC either way)."""
    s = _expect(text, "ZDA")
    f = list(s.fields)
    if len(f) == 6:  # the zone says how local time differs; the time itself is UTC
        f[4], f[5] = "00", "00"
    return decode_zda(_strict("GPZDA", f))


def decode_hdt_lenient(text: str) -> float:
    """$--HDT from any talker (a gyro is $HEHDT, a GNSS compass $GPHDT or $GNHDT)."""
    s = _expect(text, "HDT")
    return decode_hdt(_strict("HEHDT", s.fields))


def decode_psimssb_lenient(text: str) -> Psimssb:
    """$PSIMSSB with a lower-case or absent checksum."""
    s = _expect(text, "SIMSSB")
    return decode_psimssb(_strict("PSIMSSB", s.fields))


def decode_navipac_lenient(text: str) -> NavipacString:
    """The Navipac string without its CR LF or with trailing blanks."""
    return decode_navipac(text.strip())


def decode_rov_string_lenient(text: str) -> RovString:
    """The ROV string with fewer than nine fields (the thesis's first five, say)."""
    parts = text.strip().split(",")
    if 5 <= len(parts) < N_FIELDS:
        parts += [""] * (N_FIELDS - len(parts))
    return decode_rov_string(",".join(parts))


def _expect(text: str, kind: str) -> Sentence:
    s = split_lenient(text)
    if s.kind != kind:
        raise ProtocolError(f"NMEA: ${s.talker}{s.kind} is not a {kind} sentence")
    return s
