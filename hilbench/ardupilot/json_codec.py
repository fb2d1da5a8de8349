"""Bytes of ArduPilot's JSON SITL interface (libraries/SITL/examples/JSON/readme.md).

Autopilot -> physics, one UDP datagram per frame, little-endian:

    uint16 magic (18458 for 16 channels, 29569 for 32), uint16 frame_rate (Hz),
    uint32 frame_count, uint16 pwm[16 or 32] (microseconds)

Physics -> autopilot: one JSON object between newlines. ArduPilot's parser is not a JSON
parser: it finds each key with strstr, jumps two characters past it (the closing quote and
the colon) and reads numbers with sscanf("[%f, %f, %f]"). So the text must be compact
(nothing between a key's colon and its value) and no key may appear, as a substring,
before the key the parser is looking for (`velocity` must precede e.g. `velocity_wind`).
"""

from __future__ import annotations

import math
import struct
from collections.abc import Sequence
from dataclasses import dataclass

MAGIC_16 = 18458
MAGIC_32 = 29569
_HEADER = struct.Struct("<HHI")
SERVO_PACKET_16_SIZE = _HEADER.size + 16 * 2  # 40 bytes
SERVO_PACKET_32_SIZE = _HEADER.size + 32 * 2  # 72 bytes
MAX_JSON_LINE = 65_000  # bytes; ArduPilot's sensor_buffer is 65000 bytes


class ServoPacketError(ValueError):
    """A datagram that is not a valid ArduPilot servo packet (the reason is the message)."""


@dataclass(frozen=True)
class ServoPacket:
    frame_rate: int  # Hz, the physics step ArduPilot asks for (SIM_RATE_HZ)
    frame_count: int  # increments per frame; restarts from 0 when the SITL restarts
    pwm: tuple[int, ...]  # microseconds, 16 or 32 channels (SERVO1 first)

    @property
    def dt(self) -> float:
        """s, the frame period 1 / frame_rate."""
        return 1.0 / self.frame_rate


def decode_servo_packet(data: bytes) -> ServoPacket:
    """Decode one datagram strictly: exact size for its magic, a non-zero frame rate."""
    if len(data) < _HEADER.size:
        raise ServoPacketError(f"{len(data)} bytes, shorter than the 8-byte header")
    magic, frame_rate, frame_count = _HEADER.unpack_from(data)
    sizes = {MAGIC_16: SERVO_PACKET_16_SIZE, MAGIC_32: SERVO_PACKET_32_SIZE}
    if magic not in sizes:
        raise ServoPacketError(f"magic {magic}, expected {MAGIC_16} (16 ch) or {MAGIC_32} (32 ch)")
    if len(data) != sizes[magic]:
        raise ServoPacketError(f"{len(data)} bytes for magic {magic}, expected {sizes[magic]}")
    if frame_rate == 0:
        raise ServoPacketError("frame rate 0 Hz (no physics step can be taken)")
    n = 16 if magic == MAGIC_16 else 32
    pwm = struct.unpack_from(f"<{n}H", data, _HEADER.size)
    return ServoPacket(frame_rate=frame_rate, frame_count=frame_count, pwm=tuple(pwm))


def encode_servo_packet(packet: ServoPacket) -> bytes:
    """The datagram ArduPilot would send for `packet` (used by the fake autopilot in tests)."""
    n = len(packet.pwm)
    if n not in (16, 32):
        raise ValueError(f"{n} PWM channels; the protocol carries 16 or 32")
    magic = MAGIC_16 if n == 16 else MAGIC_32
    return _HEADER.pack(magic, packet.frame_rate, packet.frame_count) + struct.pack(
        f"<{n}H", *packet.pwm
    )


@dataclass(frozen=True)
class FdmReply:
    """What the physics reports each frame (ArduPilot's JSON `state`), SI units."""

    timestamp: float  # s, physics time (absolute, not the step)
    gyro: tuple[float, float, float]  # rad/s, BODY [p, q, r]
    accel_body: tuple[float, float, float]  # m/s^2, specific force in BODY
    position: tuple[float, float, float]  # m, NED from the home point
    quaternion: tuple[float, float, float, float]  # [w, x, y, z], BODY -> NED
    velocity: tuple[float, float, float]  # m/s, NED
    rng_1: float | None = None  # m, range of ArduPilot's SITL rangefinder 1 (RNGFND1_TYPE 100)


def _number(x: float, field: str) -> str:
    if not math.isfinite(x):
        raise ValueError(f"{field} is {x}; ArduPilot's parser cannot read a non-finite number")
    return repr(float(x))


def _array(values: Sequence[float], field: str) -> str:
    return "[" + ",".join(_number(v, field) for v in values) + "]"


def encode_fdm_line(reply: FdmReply) -> bytes:
    """One compact JSON line, framed by newlines as ArduPilot expects.

    Key order is fixed: `velocity` is written before any other key containing it (there is
    none today), and no key is a substring of an earlier one.
    """
    text = (
        '{"timestamp":' + _number(reply.timestamp, "timestamp")
        + ',"imu":{"gyro":' + _array(reply.gyro, "imu.gyro")
        + ',"accel_body":' + _array(reply.accel_body, "imu.accel_body")
        + '},"position":' + _array(reply.position, "position")
        + ',"velocity":' + _array(reply.velocity, "velocity")
        + ',"quaternion":' + _array(reply.quaternion, "quaternion")
        + ("" if reply.rng_1 is None else ',"rng_1":' + _number(reply.rng_1, "rng_1"))
        + "}"
    )  # fmt: skip
    return b"\n" + text.encode("ascii") + b"\n"
