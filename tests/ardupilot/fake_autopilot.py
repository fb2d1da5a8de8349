"""A stand-in for ArduSub's SITL, written from the protocols' documentation only.

JSON side (libraries/SITL/examples/JSON/readme.md): sends servo packets to the physics,
reads its newline-framed JSON replies and parses them the way ArduPilot's SIM_JSON does
(strstr for each key, two characters past it, then sscanf-like number reading), so a
reply that only a real JSON parser could read fails here too.

MAVLink side (in fake_mavlink.py): heartbeats, modes, arming, parameters, streams.

Everything is bounded: every wait has a timeout, and nothing listens beyond 127.0.0.1.
"""

from __future__ import annotations

import re
import select
import socket
import time
from typing import Any

from hilbench.ardupilot.json_codec import ServoPacket, encode_servo_packet

# SIM_JSON.h keytable: (section, key, kind, required)
KEYTABLE: tuple[tuple[str, str, str, bool], ...] = (
    ("", "timestamp", "double", True),
    ("imu", "gyro", "vector3", True),
    ("imu", "accel_body", "vector3", True),
    ("", "position", "vector3", True),
    ("", "attitude", "vector3", False),
    ("", "quaternion", "quaternion", False),
    ("", "velocity", "vector3", True),
)
_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


class ReplyRejectedError(AssertionError):
    """ArduPilot's parser would not accept this reply."""


def _scan(text: str, at: int, count: int) -> list[float]:
    # sscanf("[%f, %f, %f]"): '[' literal at once, whitespace in the format matches any run
    pattern = r"\[" + r"\s*,\s*".join([rf"\s*({_NUM})"] * count) + r"\]"
    m = re.compile(pattern).match(text, at)
    if m is None:
        raise ReplyRejectedError(f"cannot read {count} numbers at {text[at : at + 30]!r}")
    return [float(g) for g in m.groups()]


def parse_like_ardupilot(line: str) -> dict[str, Any]:
    """Parse one reply line as SIM_JSON::parse_sensors does."""
    out: dict[str, Any] = {}
    for section, key, kind, required in KEYTABLE:
        p = line.find(section)
        if p < 0:
            if required:
                raise ReplyRejectedError(f"section {section!r} missing")
            continue
        p = line.find(key, p + len(section) + 1)
        if p < 0:
            if required:
                raise ReplyRejectedError(f"key {section}/{key} missing")
            continue
        p += len(key) + 2
        if kind == "double":
            m = re.compile(_NUM).match(line, p)
            if m is None:
                raise ReplyRejectedError(f"{key}: no number at {line[p : p + 20]!r}")
            out[key] = float(m.group())
        else:
            out[key] = _scan(line, p, 4 if kind == "quaternion" else 3)
    if "attitude" not in out and "quaternion" not in out:
        raise ReplyRejectedError("neither attitude nor quaternion")
    return out


class FakeJsonAutopilot:
    """The autopilot end of the JSON interface: one frame = send servos, read the reply."""

    def __init__(self, physics: tuple[str, int], frame_rate: int = 400, channels: int = 16):
        self.physics = physics
        self.frame_rate = frame_rate
        self.frame_count = 0
        self.pwm: list[int] = [1500] * channels
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self._buffer = b""

    def send(self, frame_count: int | None = None) -> None:
        count = self.frame_count if frame_count is None else frame_count
        packet = ServoPacket(self.frame_rate, count, tuple(self.pwm))
        self.sock.sendto(encode_servo_packet(packet), self.physics)

    def send_raw(self, data: bytes) -> None:
        self.sock.sendto(data, self.physics)

    def read_lines(self, timeout: float = 1.0) -> list[str]:
        """Every complete line that arrives within timeout (at least one, or [])."""
        deadline = time.monotonic() + timeout
        lines: list[str] = []
        while not lines:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([self.sock], [], [], remaining)[0]:
                return lines
            self._buffer += self.sock.recv(65_000)
            *complete, self._buffer = self._buffer.split(b"\n")
            lines = [c.decode("ascii") for c in complete if c]
        return lines

    def read_reply(self, timeout: float = 1.0) -> dict[str, Any]:
        lines = self.read_lines(timeout)
        if not lines:
            raise TimeoutError("no JSON reply from the physics")
        return parse_like_ardupilot(lines[-1])

    def close(self) -> None:
        self.sock.close()
