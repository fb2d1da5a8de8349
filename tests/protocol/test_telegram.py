"""The 28-byte thruster telegram: byte layout, scaling, CRC and strict decoding."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.telegram import (
    Telegram,
    commands_from_telegram,
    crc16_ccitt,
    crc16_ccitt_bitwise,
    decode_telegram,
    encode_telegram,
    telegram_from_commands,
)


def test_crc_standard_check_value():
    assert crc16_ccitt(b"123456789") == 0x29B1  # CRC-16/CCITT-FALSE catalogue check value
    assert crc16_ccitt_bitwise(b"123456789") == 0x29B1


@given(st.binary(max_size=64))
def test_crc_table_matches_the_bit_loop(data: bytes):
    assert crc16_ccitt(data) == crc16_ccitt_bitwise(data)


def test_layout_bytes_exact():
    data = encode_telegram(Telegram(0x1234, (1.0, -1.0, 0.25, None, 0.0)))
    assert len(data) == 28
    # 0.25 * 32767 = 8191.75 -> 8192 = 0x2000; -1 -> -32767 = 0x8001 in two's complement
    expected_head = bytes.fromhex("A5 01 1234 17 00 7FFF 8001 2000 0000 0000")
    assert data[:16] == expected_head
    assert data[16:26] == bytes(10)
    assert data[26:28] == crc16_ccitt(data[:26]).to_bytes(2, "big")


def test_round_trip_and_saturation():
    t = decode_telegram(encode_telegram(Telegram(7, (0.123, 2.0, -3.0))))
    assert t.sequence == 7
    assert t.commands[0] == pytest.approx(0.123, abs=0.5 / 32767)
    assert t.commands[1:] == (1.0, -1.0)


def test_ids_map_to_slots_in_order():
    ids = ["1", "2", "3", "4", "5"]
    data = telegram_from_commands(9, ids, {"3": 0.5, "1": -0.5})
    assert commands_from_telegram(decode_telegram(data), ids) == pytest.approx(
        {"1": -16384 / 32767, "3": 16384 / 32767}
    )
    with pytest.raises(ProtocolError, match="not in the layout"):
        telegram_from_commands(9, ids, {"9": 1.0})


def _with_crc(body: bytes) -> bytes:
    return body + crc16_ccitt(body).to_bytes(2, "big")


@pytest.mark.parametrize(
    "data, fragment",
    [
        (bytes(27), "27 bytes"),
        (bytes(28), "start byte"),
        (encode_telegram(Telegram(1, (0.5,)))[:-1] + b"\x00", "CRC"),
        (_with_crc(bytes.fromhex("A5 02 0001 00 00") + bytes(20)), "version"),
        (_with_crc(bytes.fromhex("A5 01 0001 00 01") + bytes(20)), "reserved"),
        (_with_crc(bytes.fromhex("A5 01 0001 00 00 0001") + bytes(18)), "slot 0"),
        (_with_crc(bytes.fromhex("A5 01 0001 01 00 8000") + bytes(18)), "slot 0"),
    ],
)
def test_rejects(data: bytes, fragment: str):
    with pytest.raises(ProtocolError, match=fragment):
        decode_telegram(data)


def test_flipped_byte_is_caught_by_crc():
    good = encode_telegram(Telegram(42, (0.1, 0.2, 0.3, 0.4)))
    for i in range(28):
        bad = bytearray(good)
        bad[i] ^= 0x10
        with pytest.raises(ProtocolError):
            decode_telegram(bytes(bad))
