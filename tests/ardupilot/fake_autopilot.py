"""A stand-in for ArduSub's SITL, written from the protocols' documentation only.

JSON side (libraries/SITL/examples/JSON/readme.md): sends servo packets to the physics,
reads its newline-framed JSON replies and parses them the way ArduPilot's SIM_JSON does
(strstr for each key, two characters past it, then sscanf-like number reading), so a
reply that only a real JSON parser could read fails here too.

MAVLink side (FakeMavlinkAutopilot below): heartbeats, modes, arming, parameters, streams.

Where the real ArduSub SITL was seen to behave in a way that breaks a naive bench (issue
23), the fake does the same, so that CI catches it:
- its servo packets say 1200 Hz until a reply's timestamp advances (SIM_JSON);
- its DVL port (SERIAL1) opens only after its boot has run on physics frames (FakeDvlPort);
- while it boots (HEARTBEAT system status MAV_STATE_BOOT until `boot_time`, then
  "ArduPilot Ready") it refuses mode and arm commands, and after such a refusal its
  ground-station link falls silent (one HEARTBEAT in 90 s) for the rest of the run;
- in ALT_HOLD it clamps a depth target to 0.5 m from its depth and keeps the clamped value;
- its depth reads deep by 1.024 / BARO_SPEC_GRAV (sea-water pressure, baro set for 1.0).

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


INITIAL_RATE_HZ = 1200.0  # SIM_Aircraft.h: rate_hz before the physics' step is known


class FakeJsonAutopilot:
    """The autopilot end of the JSON interface: one frame = send servos, read the reply.

    `frame_rate` is SIM_RATE_HZ. With `follow_timestamps` (as SIM_JSON with its time sync)
    the packets say INITIAL_RATE_HZ until a reply's timestamp advances, then 1 / (the
    advance), moved at most 1 Hz a frame toward SIM_RATE_HZ; the wire field is a uint16.
    """

    def __init__(
        self,
        physics: tuple[str, int],
        frame_rate: int = 400,
        channels: int = 16,
        follow_timestamps: bool = True,
    ):
        self.physics = physics
        self.sim_rate_hz = float(frame_rate)
        self.follow_timestamps = follow_timestamps
        self.rate_hz = INITIAL_RATE_HZ if follow_timestamps else float(frame_rate)
        self.last_timestamp = 0.0
        self.replies_seen = 0
        self.frame_count = 0
        self.pwm: list[int] = [1500] * channels
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self._buffer = b""

    @property
    def frame_rate(self) -> int:
        return int(self.rate_hz)  # uint16 on the wire (truncated, as a C assignment)

    def took(self, reply: dict[str, Any]) -> dict[str, Any]:
        """A reply read: follow its timestamp as SIM_JSON::update does."""
        self.replies_seen += 1
        if self.follow_timestamps:
            deltat = reply["timestamp"] - self.last_timestamp
            if 0.0 < deltat < 0.1:
                self.rate_hz = 1.0 / deltat
            self.last_timestamp = reply["timestamp"]
            self.rate_hz = min(max(self.sim_rate_hz, self.rate_hz - 1.0), self.rate_hz + 1.0)
        return reply

    def absorb(self) -> int:
        """Read the replies already here (no wait), as the SITL reads before its next frame."""
        n = 0
        while select.select([self.sock], [], [], 0)[0]:
            self._buffer += self.sock.recv(65_000)
            *complete, self._buffer = self._buffer.split(b"\n")
            for c in complete:
                if c:
                    self.took(parse_like_ardupilot(c.decode("ascii")))
                    n += 1
        return n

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

    def read_and_follow(self, timeout: float = 1.0) -> list[str]:
        """read_lines, each reply taken as SIM_JSON takes it (its timestamp sets the rate)."""
        lines = self.read_lines(timeout)
        for line in lines:
            self.took(parse_like_ardupilot(line))
        return lines

    def read_reply(self, timeout: float = 1.0) -> dict[str, Any]:
        lines = self.read_lines(timeout)
        if not lines:
            raise TimeoutError("no JSON reply from the physics")
        for line in lines[:-1]:
            self.took(parse_like_ardupilot(line))
        return self.took(parse_like_ardupilot(lines[-1]))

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
                    replies.append(self.took(parse_like_ardupilot(lines[-1])))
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
ALT_HOLD = 2
DEPTH_MODES = {2: "Depth Hold", 4: "Guided", 9: "Surface", 16: "Position Hold"}  # need a baro
MAV_STATE_BOOT, MAV_STATE_STANDBY, MAV_STATE_ACTIVE = 1, 3, 4
SEA_WATER_SG = 1.024  # AP_Baro_HIL.cpp: the SITL's water, g/cm3
DEPTH_ERROR_MAX = 0.5  # m, the depth controller's error limit a target is clamped to
SILENT_HEARTBEAT_PERIOD = 90.0  # s: what was left of the link after a command during boot


class FakeMavlinkAutopilot:
    """ArduSub's MAVLink behaviour as documented, on two UDP ports (GCS and DVL).

    Driven by `service(t)` with simulated time: reads everything pending, acts on it, and
    sends HEARTBEAT (1 Hz) and ATTITUDE / EKF_STATUS_REPORT / SYS_STATUS / LOCAL_POSITION_NED
    / GLOBAL_POSITION_INT (2 Hz). Honours arm/disarm and mode commands, PARAM_SET (echoed as
    PARAM_VALUE), a depth target in ALT_HOLD (clamped), and runs the GCS and pilot-input
    failsafes, announcing each with STATUSTEXT. `depth` (m) is the vehicle's true depth, set
    by the test; the fake reports it through its baro (`depth_measured`).

    Until `boot_time` (s) it boots: HEARTBEAT system status MAV_STATE_BOOT, mode and arm
    commands refused, and the first refusal silences the ground-station link (`silenced`).
    """

    def __init__(self, boot_time: float = 1.0) -> None:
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
        self.boot_time = boot_time
        self.booted = boot_time <= 0.0
        self.silenced = False
        self.depth = 0.0  # m, true depth (the test sets it)
        self.depth_target: float | None = None  # m, ALT_HOLD's target as it holds it
        self.params: dict[str, float] = {
            "SIM_BARO_DISABLE": 0.0,
            "FS_GCS_ENABLE": 1.0,
            "BARO_SPEC_GRAV": 1.0,
        }
        self.intervals: dict[int, float] = {}  # message id -> us, from SET_MESSAGE_INTERVAL
        self.manual: list[tuple[float, Any]] = []
        self.deltas: list[Any] = []
        self.targets: list[Any] = []
        self.failsafes: list[str] = []
        self.refused_during_boot: list[int] = []  # command ids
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
        if not self.booted and t >= self.boot_time:
            self.booted = True
            self._say(6, "ArduPilot Ready")
        if t >= self._next_heartbeat:
            base = 1 | (128 if self.armed else 0)
            status = MAV_STATE_ACTIVE if self.armed else MAV_STATE_STANDBY
            self.gcs.mav.heartbeat_send(12, 3, base, self.mode, status if self.booted else 1)
            self._next_heartbeat = t + (SILENT_HEARTBEAT_PERIOD if self.silenced else 1.0)
        if t >= self._next_stream and not self.silenced:
            self.gcs.mav.attitude_send(round(t * 1000), 0.01, -0.02, 1.5, 0.0, 0.0, 0.1)
            ekf_flags = 0x0000 if self.params.get("SIM_BARO_DISABLE") else 0x01FF
            self.gcs.mav.ekf_status_report_send(ekf_flags, 0.1, 0.2, 0.3, 0.05, 0.0)
            self.gcs.mav.sys_status_send(0x20, 0x20, 0x20, 125, 16000, -1, -1, 0, 0, 0, 0, 0, 0)
            z = self.depth_measured
            self.gcs.mav.local_position_ned_send(round(t * 1000), 1.0, 2.0, z, 0.1, 0.0, 0.0)
            self.gcs.mav.global_position_int_send(
                round(t * 1000), 634_000_000, 104_000_000, round(-z * 1000), round(-z * 1000),
                0, 0, 0, 0,
            )  # fmt: skip
            self._next_stream = t + 0.5

    @property
    def depth_measured(self) -> float:
        """m: the SITL's baro makes sea-water pressure; ArduSub divides by BARO_SPEC_GRAV."""
        return self.depth * SEA_WATER_SG / self.params["BARO_SPEC_GRAV"]

    def _say(self, severity: int, text: str) -> None:
        if not self.silenced:
            self.gcs.mav.statustext_send(severity, text.encode("ascii"))

    def _set_mode(self, mode: int) -> None:
        self.mode = mode
        self.depth_target = self.depth_measured if mode == ALT_HOLD else None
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
            if not self.silenced:
                self.gcs.mav.param_value_send(name.encode(), m.param_value, 9, len(self.params), 0)
        elif kind == "VISION_POSITION_DELTA":
            self.deltas.append(m)
        elif kind == "SET_GPS_GLOBAL_ORIGIN":
            self.origin = (m.latitude, m.longitude, m.altitude)
        elif kind in ("SET_POSITION_TARGET_GLOBAL_INT", "SET_POSITION_TARGET_LOCAL_NED"):
            self.targets.append(m)
            if kind == "SET_POSITION_TARGET_GLOBAL_INT" and self.mode == ALT_HOLD:
                # AC_P_1D::update_all: the error is limited and the target written back
                here = self.depth_measured
                error = min(max(-m.alt - here, -DEPTH_ERROR_MAX), DEPTH_ERROR_MAX)
                self.depth_target = here + error

    def _refuse_while_booting(self, m: Any) -> None:
        if m.command == 176 and int(m.param2) in DEPTH_MODES:
            self._say(4, "Depth sensor is not connected.")
            self._say(4, f"Mode change failed: {DEPTH_MODES[int(m.param2)]} need alt estimate")
        else:
            self._say(4, "Arm: vehicle not initialised (fake's wording)")
        self.gcs.mav.command_ack_send(m.command, 4)  # MAV_RESULT_FAILED
        self.silenced = True  # as seen on the real SITL: the link is quiet from now on
        self.refused_during_boot.append(m.command)

    def _command(self, m: Any) -> None:
        if self.silenced:
            return  # no answer, no effect: nothing came back on the real link
        if not self.booted and m.command in (176, 400):
            self._refuse_while_booting(m)
            return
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


class FakeDvlPort:
    """ArduSub's SERIAL1 as the SITL serves it: a TCP port that refuses connections until
    `open()` (the SITL opens it after its boot has run on physics frames), then accepts one
    client and parses the MAVLink it sends (VISION_POSITION_DELTA into `deltas`)."""

    def __init__(self) -> None:
        from hilbench.ardupilot.mavlink_link import load_mavutil

        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.bind(("127.0.0.1", 0))  # bound, not listening: a connect is refused
        self.port = self.sock.getsockname()[1]
        self.client: socket.socket | None = None
        self.parser = load_mavutil().mavlink.MAVLink(None)
        self.deltas: list[Any] = []
        self.is_open = False

    @property
    def url(self) -> str:
        return f"tcp:127.0.0.1:{self.port}"

    def open(self) -> None:
        self.sock.listen(1)
        self.sock.setblocking(False)
        self.is_open = True

    def service(self) -> None:
        if not self.is_open:
            return
        if self.client is None:
            try:
                self.client, _ = self.sock.accept()
            except BlockingIOError:
                return
            self.client.setblocking(False)
            self.client.sendall(b"\xfd\x09")  # a fragment of ArduSub's own output
        while True:
            try:
                data = self.client.recv(65536)
            except BlockingIOError:
                return
            if not data:
                return
            for msg in self.parser.parse_buffer(data) or []:
                if msg.get_type() == "VISION_POSITION_DELTA":
                    self.deltas.append(msg)

    def close(self) -> None:
        if self.client is not None:
            self.client.close()
        self.sock.close()
