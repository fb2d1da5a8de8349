"""$PSIMSSB: fields parse back and the documented X/Y axis convention holds."""

from __future__ import annotations

import pytest

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.nmea import nmea_checksum
from hilbench.protocol.psimssb import Psimssb, decode_psimssb, encode_psimssb


def test_heading_up_fields_parse_back():
    body = "PSIMSSB,085405.61,B42,A,,C,H,M,134.5,114.5,120.0,,N,,"
    s = decode_psimssb(f"${body}*{nmea_checksum(body):02X}\r\n")
    assert (s.transponder, s.valid, s.orientation, s.x, s.y, s.depth) == (
        "B42",
        True,
        "H",
        134.5,
        114.5,
        120.0,
    )
    assert s.seconds_of_day == pytest.approx(8 * 3600 + 54 * 60 + 5.61)
    assert s.additional_1 is None


def test_round_trip_exact_fields():
    s = Psimssb(3723.5, "B01", False, "", "C", "N", "F", -12.345, 678.9, 101.25, 0.4)
    text = encode_psimssb(s)
    assert text.startswith("$PSIMSSB,010203.500,B01,V,,C,N,F,-12.345,678.900,101.250,0.400,N,,*")
    assert decode_psimssb(text) == s


@pytest.mark.parametrize(
    "body, fragment",
    [
        ("PSIMSSB,085405.61,B42,X,,C,H,M,1,2,3,0.1,N,,", "status"),
        ("PSIMSSB,085405.61,B42,A,,Q,H,M,1,2,3,0.1,N,,", "coord"),
        ("PSIMSSB,085405.61,42,A,,C,H,M,1,2,3,0.1,N,,", "transponder"),
        ("PSIMSSB,085405.61,B42,A,,C,H,M,1,2,3,0.1,N,", "fields"),
        ("PSIMSSB,085405.61,B42,A,,C,H,M,1,y,3,0.1,N,,", "Y"),
    ],
)
def test_malformed(body: str, fragment: str):
    with pytest.raises(ProtocolError, match=fragment):
        decode_psimssb(f"${body}*{nmea_checksum(body):02X}")
