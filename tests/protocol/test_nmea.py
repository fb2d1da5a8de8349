"""NMEA 0183 framing and the GPS/gyro sentences: checksums, exact numbers, strict rejection."""

from __future__ import annotations

import math
import re

import pytest

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.nmea import (
    Gga,
    Rmc,
    decode_gga,
    decode_hdt,
    decode_rmc,
    decode_zda,
    encode_gga,
    encode_hdt,
    encode_rmc,
    encode_zda,
    nmea_checksum,
    split_sentence,
)


def test_checksum_by_hand():
    # 'A' = 0x41, 'B' = 0x42, ',' = 0x2C: 0x41 ^ 0x42 = 0x03, 0x03 ^ 0x2C = 0x2F
    assert nmea_checksum("AB") == 0x03
    assert nmea_checksum("AB,") == 0x2F


def test_textbook_gga_sentence_verifies_and_parses():
    # The widely published example sentence; its checksum 47 is part of the example.
    text = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n"
    g = decode_gga(text)
    assert g.seconds_of_day == 12 * 3600 + 35 * 60 + 19
    assert math.degrees(g.latitude) == pytest.approx(48 + 7.038 / 60, abs=1e-12)
    assert math.degrees(g.longitude) == pytest.approx(11 + 31.0 / 60, abs=1e-12)
    assert (g.fix_quality, g.satellites, g.hdop, g.altitude) == (1, 8, 0.9, 545.4)


def test_gga_encodes_exact_fields():
    lat = math.radians(63 + 26.123456 / 60)  # 63 deg 26.123456' N (Trondheimsfjord)
    lon = -math.radians(10 + 24.5 / 60)  # 10 deg 24.5' W
    g = Gga(3600 * 12 + 34 * 60 + 56.789, lat, lon, 2, 9, 0.87)
    text = encode_gga(g)
    body = text[1 : text.index("*")]
    assert text == f"${body}*{nmea_checksum(body):02X}\r\n"
    assert body == "GPGGA,123456.789,6326.123456,N,01024.500000,W,2,09,0.87,0.00,M,0.00,M,,"
    back = decode_gga(text)
    assert back.latitude == pytest.approx(lat, abs=1e-12)
    assert back.longitude == pytest.approx(lon, abs=1e-12)
    assert back.seconds_of_day == pytest.approx(g.seconds_of_day, abs=1e-9)


def test_minutes_that_round_to_sixty_carry_into_the_degree():
    lat = math.radians(10 + 59.99999999 / 60)
    body = encode_gga(Gga(0.0, lat, 0.0, 1, 5, 1.0))
    assert ",1100.000000,N," in body


def test_rmc_and_zda_carry_the_date():
    utc = 1398297600.0 + 8 * 3600 + 30 * 60 + 15.25  # 2014-04-24 08:30:15.25 (cruise day)
    assert encode_zda(utc).startswith("$GPZDA,083015.250,24,04,2014,00,00*")
    assert decode_zda(encode_zda(utc)) == pytest.approx(utc, abs=1e-6)
    r = Rmc(utc, True, math.radians(63.4), math.radians(10.4), None, None)
    text = encode_rmc(r)
    assert ",240414,," in text
    back = decode_rmc(text)
    assert back.utc_seconds == pytest.approx(utc, abs=1e-6)
    assert back.valid and back.speed_knots is None


def test_hdt_degrees_and_wrap():
    assert encode_hdt(math.radians(90.0)).startswith("$HEHDT,90.000,T*")
    assert encode_hdt(-math.radians(90.0)).startswith("$HEHDT,270.000,T*")
    assert encode_hdt(math.radians(359.9999)).startswith("$HEHDT,0.000,T*")
    assert decode_hdt(encode_hdt(1.234)) == pytest.approx(1.234, abs=math.radians(0.0005))


def _signed(body: str) -> str:
    return f"${body}*{nmea_checksum(body):02X}"


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48", "does not match"),
        (_signed("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,"), "fields"),
        ("GPGGA,123519*47", "'$'"),
        ("$GPGGA,123519", "checksum"),
        ("$GPGGA,1*4g", "hex"),
        ("$HEHDT,abc,T*" + f"{nmea_checksum('HEHDT,abc,T'):02X}", "decimal"),
        ("$HEHDT,nan,T*" + f"{nmea_checksum('HEHDT,nan,T'):02X}", "decimal"),
        ("$HEHDT,1_0,T*" + f"{nmea_checksum('HEHDT,1_0,T'):02X}", "decimal"),
        ("$HEHDT,360.0,T*" + f"{nmea_checksum('HEHDT,360.0,T'):02X}", "outside"),
        ("$GPXXX,1,T*" + f"{nmea_checksum('GPXXX,1,T'):02X}", "not $HEHDT"),
    ],
)
def test_malformed_sentences_raise_protocol_error(text: str, fragment: str):
    decode = decode_gga if text.startswith("$GPGGA") or "GPGGA" in text else decode_hdt
    with pytest.raises(ProtocolError, match=re.escape(fragment)):
        decode(text)


def test_overlong_sentence_is_rejected():
    with pytest.raises(ProtocolError, match="longer"):
        split_sentence("$GPGGA," + "1" * 500 + "*00", "GPGGA", 1)


def test_bad_date_is_a_protocol_error():
    body = "GPZDA,000000.00,31,02,2014,00,00"
    with pytest.raises(ProtocolError, match="no date"):
        decode_zda(f"${body}*{nmea_checksum(body):02X}")


def test_a_time_that_rounds_into_the_year_10000_is_refused_as_a_protocol_error():
    from hilbench.protocol.nmea import format_time

    year_10000 = 253402300800.0  # 10000-01-01T00:00:00Z
    assert format_time(year_10000 - 0.0006) == "235959.999"
    with pytest.raises(ProtocolError, match="outside years 1970-9999"):
        format_time(
            year_10000 - 0.0004
        )  # rounds to the millisecond of 10000 (not an OverflowError)
