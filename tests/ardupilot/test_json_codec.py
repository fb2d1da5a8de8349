import json
import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hilbench.ardupilot.json_codec import (
    MAGIC_16,
    MAGIC_32,
    FdmReply,
    ServoPacket,
    ServoPacketError,
    decode_servo_packet,
    encode_fdm_line,
    encode_servo_packet,
)


def _reply() -> FdmReply:
    return FdmReply(
        timestamp=12.5,
        gyro=(0.01, -0.02, 0.5),
        accel_body=(0.0, 0.0, -9.81),
        position=(1.0, -2.0, 3.25),
        quaternion=(1.0, 0.0, 0.0, 0.0),
        velocity=(0.1, 0.2, -0.3),
    )


def test_sixteen_channel_packet_layout_matches_the_documented_struct() -> None:
    # uint16 magic, uint16 frame_rate, uint32 frame_count, uint16 pwm[16]: 2+2+4+32 = 40 bytes
    pwm = tuple(1100 + 50 * i for i in range(16))
    data = struct.pack("<HHI16H", 18458, 400, 123456, *pwm)
    assert len(data) == 40
    packet = decode_servo_packet(data)
    assert packet == ServoPacket(frame_rate=400, frame_count=123456, pwm=pwm)
    assert packet.dt == pytest.approx(1 / 400)
    assert encode_servo_packet(packet) == data


def test_thirty_two_channel_packet_uses_its_own_magic() -> None:
    pwm = tuple(range(1000, 1032))
    data = struct.pack("<HHI32H", 29569, 50, 7, *pwm)
    assert len(data) == 72
    assert decode_servo_packet(data).pwm == pwm
    assert encode_servo_packet(ServoPacket(50, 7, pwm))[:2] == struct.pack("<H", MAGIC_32)


@pytest.mark.parametrize(
    ("data", "reason"),
    [
        (b"", "shorter than the 8-byte header"),
        (b"\x1a\x48\x90", "shorter"),
        (struct.pack("<HHI16H", 1234, 400, 1, *([1500] * 16)), "magic 1234"),
        (struct.pack("<HHI16H", MAGIC_16, 400, 1, *([1500] * 16))[:-2], "38 bytes"),
        (struct.pack("<HHI16H", MAGIC_16, 400, 1, *([1500] * 16)) + b"\x00\x00", "42 bytes"),
        (struct.pack("<HHI16H", MAGIC_32, 400, 1, *([1500] * 16)), "expected 72"),
        (struct.pack("<HHI16H", MAGIC_16, 0, 1, *([1500] * 16)), "frame rate 0"),
    ],
)
def test_malformed_packets_raise_a_servo_packet_error_naming_the_reason(
    data: bytes, reason: str
) -> None:
    with pytest.raises(ServoPacketError, match=reason):
        decode_servo_packet(data)


def test_fdm_line_is_compact_json_between_newlines_in_a_fixed_key_order() -> None:
    line = encode_fdm_line(_reply())
    assert line.startswith(b"\n") and line.endswith(b"\n")
    text = line.decode("ascii").strip("\n")
    assert "\n" not in text and " " not in text  # no space after ':' or ','
    data = json.loads(text)
    assert list(data) == ["timestamp", "imu", "position", "velocity", "quaternion"]
    assert list(data["imu"]) == ["gyro", "accel_body"]
    assert data["imu"]["accel_body"] == [0.0, 0.0, -9.81]
    assert data["quaternion"] == [1.0, 0.0, 0.0, 0.0]


def test_every_key_is_found_first_at_its_own_place_as_ardupilot_strstr_finds_it() -> None:
    # ArduPilot: p = strstr(json, key); value at p + len(key) + 2, i.e. right after '":'
    text = encode_fdm_line(_reply()).decode().strip("\n")
    expected = {
        "timestamp": "12.5",
        "gyro": "[0.01,-0.02,0.5]",
        "accel_body": "[0.0,0.0,-9.81]",
        "position": "[1.0,-2.0,3.25]",
        "velocity": "[0.1,0.2,-0.3]",
        "quaternion": "[1.0,0.0,0.0,0.0]",
    }
    for key, value in expected.items():
        at = text.find(key)
        assert text[at - 1] == '"' and text[at + len(key) : at + len(key) + 2] == '":'
        assert text[at + len(key) + 2 :].startswith(value)


def test_a_non_finite_value_is_refused_rather_than_sent() -> None:
    bad = FdmReply(1.0, (float("nan"), 0, 0), (0, 0, -9.81), (0, 0, 0), (1, 0, 0, 0), (0, 0, 0))
    with pytest.raises(ValueError, match=r"imu\.gyro is nan"):
        encode_fdm_line(bad)


def test_rangefinder_range_is_sent_as_rng_1_only_when_given() -> None:
    assert b"rng_1" not in encode_fdm_line(_reply())
    with_range = FdmReply(**{**_reply().__dict__, "rng_1": 12.5})
    text = encode_fdm_line(with_range).decode().strip("\n")
    assert json.loads(text)["rng_1"] == 12.5
    assert text.endswith(',"rng_1":12.5}')


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.binary(max_size=100))
def test_any_datagram_decodes_or_raises_a_servo_packet_error(data: bytes) -> None:
    try:
        packet = decode_servo_packet(data)
    except ServoPacketError:
        return
    assert len(packet.pwm) in (16, 32) and packet.frame_rate > 0


_finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.lists(_finite, min_size=16, max_size=16))
def test_ardupilot_reads_back_every_value_it_is_sent(v: list[float]) -> None:
    from fake_autopilot import parse_like_ardupilot

    reply = FdmReply(abs(v[0]), (v[1], v[2], v[3]), (v[4], v[5], v[6]), (v[7], v[8], v[9]),
                     (v[10], v[11], v[12], v[13]), (v[14], v[15], v[0]))  # fmt: skip
    got = parse_like_ardupilot(encode_fdm_line(reply).decode().strip("\n"))
    assert got["timestamp"] == reply.timestamp
    assert got["gyro"] == list(reply.gyro) and got["accel_body"] == list(reply.accel_body)
    assert got["position"] == list(reply.position) and got["velocity"] == list(reply.velocity)
    assert got["quaternion"] == list(reply.quaternion)
