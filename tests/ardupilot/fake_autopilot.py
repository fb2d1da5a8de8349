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
import threading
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
    ("", "rng_1", "double", False),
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

    def run_lockstep(
        self,
        frames: int,
        resend_after: float,
        give_up: float = 5.0,
        stop: threading.Event | None = None,
    ) -> list[dict]:
        """ArduPilot's loop: send a frame, wait for its reply, resending the same frame every
        `resend_after` s until one comes (SIM_JSON resends after 1 s), then the next frame.
        Ends after `frames`, at the `give_up` deadline (wall s), or when `stop` is set."""
        replies: list[dict[str, Any]] = []
        deadline = time.monotonic() + give_up
        for n in range(frames):
            self.send(frame_count=n)
            while True:
                lines = self.read_lines(timeout=resend_after)
                if lines:
                    replies.append(parse_like_ardupilot(lines[-1]))
                    break
                if time.monotonic() > deadline or (stop is not None and stop.is_set()):
                    return replies
                self.send(frame_count=n)  # no reply yet: the same frame again
        return replies

    def close(self) -> None:
        self.sock.close()


# --- MAVLink side -----------------------------------------------------------------------

FS_GCS_TIMEOUT = 5.0  # s without a GCS heartbeat before ArduSub's GCS failsafe (FS_GCS_TIMEOUT)
FS_PILOT_TIMEOUT = 3.0  # s without MANUAL_CONTROL before the pilot-input failsafe
SURFACE = 9
MANUAL = 19


class FakeMavlinkAutopilot:
    """ArduSub's MAVLink behaviour as documented, on two UDP ports (GCS and DVL).

    Driven by `service(t)` with simulated time: reads everything pending, acts on it, and
    sends HEARTBEAT (1 Hz) and ATTITUDE / EKF_STATUS_REPORT / SYS_STATUS (2 Hz). Honours
    arm/disarm and mode commands, PARAM_SET (echoed as PARAM_VALUE), and runs the GCS and
    pilot-input failsafes, announcing each with STATUSTEXT.
    """

    def __init__(self) -> None:
        from hilbench.ardupilot.mavlink_link import load_mavutil

        mavutil = load_mavutil()
        # system 1, component 1 (MAV_COMP_ID_AUTOPILOT1), as ArduSub
        self.gcs = mavutil.mavlink_connection(
            "udpin:127.0.0.1:0", source_system=1, source_component=1
        )
        self.dvl = mavutil.mavlink_connection(
            "udpin:127.0.0.1:0", source_system=1, source_component=1
        )
        self.mode = MANUAL
        self.armed = False
        self.params: dict[str, float] = {"SIM_BARO_DISABLE": 0.0, "FS_GCS_ENABLE": 1.0}
        self.intervals: dict[int, float] = {}  # message id -> us, from SET_MESSAGE_INTERVAL
        self.manual: list[tuple[float, Any]] = []
        self.deltas: list[Any] = []
        self.targets: list[Any] = []
        self.failsafes: list[str] = []
        self.origin: tuple[int, int, int] | None = None  # degE7, degE7, mm
        self._last_gcs_heartbeat: float | None = None
        self._last_manual: float | None = None
        self._next_heartbeat = 0.0
        self._next_stream = 0.0
        self._t = 0.0

    def url(self, which: str) -> str:
        conn = self.gcs if which == "gcs" else self.dvl
        return f"udpout:127.0.0.1:{conn.port.getsockname()[1]}"

    def service(self, t: float) -> None:
        self._t = t
        for conn in (self.gcs, self.dvl):
            for _ in range(1000):
                msg = conn.recv_match(blocking=False)
                if msg is None:
                    break
                self._handle(msg)
        self._failsafes(t)
        if self._last_gcs_heartbeat is None:
            return  # udpin knows where to answer only after the GCS spoke
        if t >= self._next_heartbeat:
            base = 1 | (128 if self.armed else 0)
            self.gcs.mav.heartbeat_send(12, 3, base, self.mode, 4)
            self._next_heartbeat = t + 1.0
        if t >= self._next_stream:
            self.gcs.mav.attitude_send(round(t * 1000), 0.01, -0.02, 1.5, 0.0, 0.0, 0.1)
            ekf_flags = 0x0000 if self.params.get("SIM_BARO_DISABLE") else 0x01FF
            self.gcs.mav.ekf_status_report_send(ekf_flags, 0.1, 0.2, 0.3, 0.05, 0.0)
            self.gcs.mav.sys_status_send(0x20, 0x20, 0x20, 125, 16000, -1, -1, 0, 0, 0, 0, 0, 0)
            self.gcs.mav.local_position_ned_send(round(t * 1000), 1.0, 2.0, 3.0, 0.1, 0.0, 0.0)
            self._next_stream = t + 0.5

    def _say(self, severity: int, text: str) -> None:
        self.gcs.mav.statustext_send(severity, text.encode("ascii"))

    def _set_mode(self, mode: int) -> None:
        self.mode = mode
        self._say(6, f"Mode {mode}")

    def _failsafes(self, t: float) -> None:
        gcs_seen = self._last_gcs_heartbeat
        if gcs_seen is not None and t - gcs_seen > FS_GCS_TIMEOUT and "gcs" not in self.failsafes:
            self.failsafes.append("gcs")
            self._say(2, "GCS Failsafe")
            self._set_mode(SURFACE)
        pilot_seen = self._last_manual
        pilot_lost = pilot_seen is not None and t - pilot_seen > FS_PILOT_TIMEOUT
        if pilot_lost and "pilot" not in self.failsafes:
            self.failsafes.append("pilot")
            self._say(2, "Lost manual control")

    def _handle(self, m: Any) -> None:
        kind = m.get_type()
        if kind == "HEARTBEAT" and m.type == 6:
            self._last_gcs_heartbeat = self._t
        elif kind == "MANUAL_CONTROL":
            self._last_manual = self._t
            self.manual.append((self._t, m))
        elif kind == "COMMAND_LONG":
            self._command(m)
        elif kind == "PARAM_SET":
            name = m.param_id if isinstance(m.param_id, str) else m.param_id.decode()
            self.params[name] = m.param_value
            self.gcs.mav.param_value_send(name.encode(), m.param_value, 9, len(self.params), 0)
        elif kind == "VISION_POSITION_DELTA":
            self.deltas.append(m)
        elif kind == "SET_GPS_GLOBAL_ORIGIN":
            self.origin = (m.latitude, m.longitude, m.altitude)
        elif kind in ("SET_POSITION_TARGET_GLOBAL_INT", "SET_POSITION_TARGET_LOCAL_NED"):
            self.targets.append(m)

    def _command(self, m: Any) -> None:
        result = 0  # MAV_RESULT_ACCEPTED
        if m.command == 400:
            self.armed = m.param1 == 1.0
        elif m.command == 176:
            self._set_mode(int(m.param2))
        elif m.command == 511:
            self.intervals[int(m.param1)] = m.param2
        else:
            result = 3  # MAV_RESULT_UNSUPPORTED
        self.gcs.mav.command_ack_send(m.command, result)

    def close(self) -> None:
        self.gcs.close()
        self.dvl.close()
