"""The operator's MAVLink channel to ArduSub, as a ground station would hold it.

Paced by simulated time (ArduSub's clock is the JSON physics timestamp in lockstep): each
`tick(t)` sends what is due (HEARTBEAT at 1 Hz as a GCS, MANUAL_CONTROL at 10 Hz with the
stick state, neutral throttle z = 500) and reads what ArduSub sent into `signals` (the sim
loop logs them as cs.signal.<name>, and the mode as cs.mode):

    mode, mode_number, armed, system_status                   HEARTBEAT
    statustext, statustext_severity (+ `statustexts`)         STATUSTEXT
    ekf_flags, ekf.velocity_variance, ...                     EKF_STATUS_REPORT
    sys_status.sensors_health, ..., battery_voltage           SYS_STATUS
    attitude.roll/pitch/yaw (rad), attitude.p/q/r             ATTITUDE
    estimate.north/east/depth, estimate.vn/ve/vd              LOCAL_POSITION_NED
    depth                                                     GLOBAL_POSITION_INT
    param.<NAME>                                              PARAM_VALUE (after a set)
    command_ack.<command id>                                  COMMAND_ACK result

A depth target is sent again with every MANUAL_CONTROL (10 Hz) until another target, a
mode other than ALT_HOLD, or a throttle off neutral replaces it (ArduSub takes a depth-only
target in ALT_HOLD alone; GUIDED ignores one without a horizontal position): in ALT_HOLD
ArduSub's position controller clamps a target to its error limit and keeps the clamped
value (ArduSub/GCS_MAVLink_Sub.cpp, AC_PosControl.cpp, AC_P_1D::update_all), so a target
sent once moves the vehicle only about 0.5 m.

What ArduSub said and did is kept for the run record (`history()`): every STATUSTEXT, each
change of mode, arm state and system status from its HEARTBEAT, each change of its EKF
status flags, and every PARAM_SET as sent with ArduSub's echo.

`cut()` silences the ground station (link-loss tests) until `restore()`.
pymavlink is imported lazily (the `ardusub` extra); MAVLink 2 is required, since
VISION_POSITION_DELTA (id 11011) has no MAVLink 1 form.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass
from types import ModuleType
from typing import Any

# ArduSub's flight modes (ArduSub/mode.h, enum Mode::Number)
ARDUSUB_MODES: dict[str, int] = {
    "STABILIZE": 0,
    "ACRO": 1,
    "ALT_HOLD": 2,
    "AUTO": 3,
    "GUIDED": 4,
    "CIRCLE": 7,
    "SURFACE": 9,
    "POSHOLD": 16,
    "MANUAL": 19,
    "MOTOR_DETECT": 20,
    "SURFTRAK": 21,
}
MODE_NAMES: dict[int, str] = {v: k for k, v in ARDUSUB_MODES.items()}

MAV_TYPE_GCS = 6
MAV_TYPE_SUBMARINE = 12
MAV_AUTOPILOT_INVALID = 8
MAV_STATE_BOOT = 1  # HEARTBEAT system_status while ArduSub initialises (GCS_MAVLink_Sub.cpp)
MAV_STATE_ACTIVE = 4
READY_TEXT = "ArduPilot Ready"  # STATUSTEXT at the end of ArduPilot's init (AP_Vehicle.cpp)
HISTORY_CAP = 2000  # entries kept per history list: a bounded record of a long run
MAV_MODE_FLAG_SAFETY_ARMED = 128
MAV_MODE_FLAG_CUSTOM_MODE_ENABLED = 1
MAV_CMD_DO_SET_MODE = 176
MAV_CMD_COMPONENT_ARM_DISARM = 400
MAV_CMD_SET_MESSAGE_INTERVAL = 511
MAV_FRAME_LOCAL_NED = 1
MAV_FRAME_GLOBAL_RELATIVE_ALT_INT = 6
MAV_PARAM_TYPE_REAL32 = 9
# POSITION_TARGET_TYPEMASK: ignore velocity (8|16|32), acceleration (64|128|256), yaw (1024|2048)
TYPEMASK_POSITION_ONLY = 8 | 16 | 32 | 64 | 128 | 256 | 1024 | 2048
TYPEMASK_DEPTH_ONLY = TYPEMASK_POSITION_ONLY | 1 | 2  # and x, y

# messages ArduSub is asked to stream (id, Hz): what `signals` is built from
STREAMS: dict[str, tuple[int, float]] = {
    "ATTITUDE": (30, 10.0),
    "SYS_STATUS": (1, 2.0),
    "EKF_STATUS_REPORT": (193, 2.0),
    "LOCAL_POSITION_NED": (32, 10.0),
    "GLOBAL_POSITION_INT": (33, 5.0),
}

Signal = float | str


class MissingDependencyError(ImportError):
    """An optional package the ArduSub adapter needs is not installed."""


def load_mavutil() -> ModuleType:
    """pymavlink's mavutil with the MAVLink 2 ardupilotmega dialect, or a clear error."""
    os.environ.setdefault("MAVLINK20", "1")  # mavutil picks its wire protocol from this
    try:
        from pymavlink import mavutil
    except ImportError as exc:
        raise MissingDependencyError(
            "the ArduSub MAVLink link needs pymavlink: pip install 'hilbench[ardusub]' "
            "(or pip install pymavlink)"
        ) from exc
    if mavutil.mavlink.WIRE_PROTOCOL_VERSION != "2.0":
        mavutil.set_dialect("ardupilotmega")
    return mavutil


def _due(t: float, at: float) -> bool:
    return t >= at - 1e-9  # s; float steps of the caller must not skip a period


def _next(t: float, at: float, period: float) -> float:
    """Keep the period's grid (no drift), but never owe a burst after a pause."""
    nxt = at + period
    return nxt if nxt > t + 1e-9 else t + period


def _keep(history: list[Any], entry: Any) -> None:
    """Append to a history list up to HISTORY_CAP entries (later ones are not kept)."""
    if len(history) < HISTORY_CAP:
        history.append(entry)


class MavlinkTimeoutError(TimeoutError):
    """ArduSub did not answer on the MAVLink channel in time."""


@dataclass
class Sticks:
    """MANUAL_CONTROL axes as ArduSub reads them: x forward, y right, r yaw, -1000..1000;
    z throttle 0..1000 with 500 neutral (hold depth)."""

    x: int = 0
    y: int = 0
    z: int = 500
    r: int = 0
    buttons: int = 0


class MavlinkLink:
    """A ground station's connection to one ArduSub (target system/component)."""

    def __init__(
        self,
        url: str = "tcp:127.0.0.1:5760",
        *,
        system_id: int = 255,
        component_id: int = 190,  # MAV_COMP_ID_MISSIONPLANNER
        target_system: int = 1,
        target_component: int = 1,
        heartbeat_period: float = 1.0,
        manual_control_period: float = 0.1,
        connect_retries: int = 3,
    ) -> None:
        self._mavutil = load_mavutil()
        self.conn: Any = self._mavutil.mavlink_connection(
            url, source_system=system_id, source_component=component_id, retries=connect_retries
        )  # retries: TCP connection attempts, 1 s apart (the SITL may still be booting)
        self.mav: Any = self.conn.mav
        self.target_system = target_system
        self.target_component = target_component
        self.heartbeat_period = heartbeat_period
        self.manual_control_period = manual_control_period
        self.sticks = Sticks()
        self.connected = True
        self.signals: dict[str, Signal] = {}
        self.statustexts: list[tuple[float, int, str]] = []  # (t, severity, text)
        self.received: dict[str, int] = {}  # message type -> count
        self.ready_text_seen = False  # READY_TEXT has arrived
        self.depth_target: float | None = None  # m, sent again at 10 Hz (see the docstring)
        self.heartbeats: list[tuple[float, str, bool, int]] = []  # changes: t, mode, armed,
        # system_status
        self.ekf_history: list[tuple[float, int]] = []  # changes of EKF_STATUS_REPORT flags
        self.parameters_sent: list[dict[str, Any]] = []  # PARAM_SET as sent, and the echo
        self.commands_sent: list[tuple[float, str]] = []  # mode and arm commands
        self._next_heartbeat = 0.0
        self._next_manual = 0.0
        self._t = 0.0

    # --- pacing -----------------------------------------------------------------------
    def tick(self, t: float) -> None:
        """Send what is due at simulated time t (unless cut), then read what has arrived."""
        self._t = t
        if self.connected:
            if _due(t, self._next_heartbeat):
                self.send_heartbeat()
                self._next_heartbeat = _next(t, self._next_heartbeat, self.heartbeat_period)
            if _due(t, self._next_manual):
                s = self.sticks
                self.mav.manual_control_send(self.target_system, s.x, s.y, s.z, s.r, s.buttons)
                if self.depth_target is not None:
                    self._send_depth_target(self.depth_target)
                self._next_manual = _next(t, self._next_manual, self.manual_control_period)
        self.poll()

    def send_heartbeat(self) -> None:
        self.mav.heartbeat_send(MAV_TYPE_GCS, MAV_AUTOPILOT_INVALID, 0, 0, MAV_STATE_ACTIVE)

    def cut(self) -> None:
        """The ground-station link is lost: no heartbeat, no MANUAL_CONTROL."""
        self.connected = False

    def restore(self) -> None:
        self.connected = True
        self._next_heartbeat = self._next_manual = self._t

    def wait_heartbeat(self, timeout: float = 30.0) -> None:
        """Block (wall time) until ArduSub's first HEARTBEAT, sending ours once a second."""
        deadline = time.monotonic() + timeout
        next_send = 0.0
        while "mode_number" not in self.signals:
            now = time.monotonic()
            if now >= deadline:
                raise MavlinkTimeoutError(
                    f"no HEARTBEAT from ArduSub (system {self.target_system}) in {timeout:g} s"
                )
            if now >= next_send:
                self.send_heartbeat()
                next_send = now + 1.0
            self.conn.select(0.05)
            self.poll()

    # --- commands ---------------------------------------------------------------------
    def _command_long(self, command: int, *params: float) -> None:
        p = [*params, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0][:7]
        self.mav.command_long_send(self.target_system, self.target_component, command, 0, *p)

    @property
    def booted(self) -> bool:
        """ArduSub has finished its initialisation: a HEARTBEAT with a system status other
        than MAV_STATE_BOOT, or its "ArduPilot Ready". Before that it refuses a depth mode
        ("Depth sensor is not connected") and the ground-station link may fall silent."""
        status = self.signals.get("system_status")
        if status is not None and status != MAV_STATE_BOOT:
            return True
        return self.ready_text_seen

    def arm(self) -> None:
        _keep(self.commands_sent, (self._t, "arm"))
        self._command_long(MAV_CMD_COMPONENT_ARM_DISARM, 1.0)

    def disarm(self) -> None:
        _keep(self.commands_sent, (self._t, "disarm"))
        self._command_long(MAV_CMD_COMPONENT_ARM_DISARM, 0.0)

    def set_mode(self, name: str) -> None:
        """Change ArduSub's flight mode by name (MANUAL, STABILIZE, ALT_HOLD, POSHOLD, ...)."""
        key = name.upper()
        if key not in ARDUSUB_MODES:
            raise ValueError(f"unknown ArduSub mode {name!r}; known: {', '.join(ARDUSUB_MODES)}")
        if key != "ALT_HOLD":
            self.depth_target = None  # only ALT_HOLD takes a depth-only target
        _keep(self.commands_sent, (self._t, f"mode {key}"))
        self._command_long(
            MAV_CMD_DO_SET_MODE, MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, ARDUSUB_MODES[key]
        )

    def set_sticks(self, x: int = 0, y: int = 0, z: int = 500, r: int = 0) -> None:
        """The pilot's sticks, sent with every MANUAL_CONTROL from now on."""
        for axis, value, lo in (("x", x, -1000), ("y", y, -1000), ("z", z, 0), ("r", r, -1000)):
            if not lo <= value <= 1000:
                raise ValueError(f"MANUAL_CONTROL {axis}={value} outside {lo}..1000")
        self.sticks = Sticks(x, y, z, r)
        if z != 500:
            self.depth_target = None  # the pilot's throttle moves ArduSub's target now

    def set_parameter(self, name: str, value: float) -> None:
        """PARAM_SET, e.g. SIM_BARO_DISABLE 1 for a fault; ArduSub echoes PARAM_VALUE."""
        if not 0 < len(name) <= 16 or not name.isascii():
            raise ValueError(f"parameter name {name!r}: MAVLink allows 1-16 ASCII characters")
        _keep(self.parameters_sent, {"t": self._t, "name": name, "value": float(value)})
        self.mav.param_set_send(
            self.target_system,
            self.target_component,
            name.encode("ascii"),
            float(value),
            MAV_PARAM_TYPE_REAL32,
        )

    def set_depth_target(self, depth: float) -> None:
        """Depth (m, positive down) to hold: SET_POSITION_TARGET_GLOBAL_INT with only the
        altitude, relative to home (the surface, altitude 0), so alt = -depth; sent now and
        again with every MANUAL_CONTROL (ArduSub clamps it to its error limit)."""
        self.depth_target = float(depth)
        self._send_depth_target(self.depth_target)

    def _send_depth_target(self, depth: float) -> None:
        self.mav.set_position_target_global_int_send(
            0, self.target_system, self.target_component, MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
            TYPEMASK_DEPTH_ONLY, 0, 0, -float(depth), 0, 0, 0, 0, 0, 0, 0, 0,
        )  # fmt: skip

    def set_position_target(self, north: float, east: float, depth: float) -> None:
        """Position (m, NED from the EKF origin) to go to in GUIDED mode."""
        self.depth_target = None
        self.mav.set_position_target_local_ned_send(
            0, self.target_system, self.target_component, MAV_FRAME_LOCAL_NED,
            TYPEMASK_POSITION_ONLY, float(north), float(east), float(depth),
            0, 0, 0, 0, 0, 0, 0, 0,
        )  # fmt: skip

    def set_ekf_origin(self, latitude: float, longitude: float, altitude: float = 0.0) -> None:
        """SET_GPS_GLOBAL_ORIGIN (rad, rad, m): needed when no GPS gives the EKF an origin."""
        self.mav.set_gps_global_origin_send(
            self.target_system,
            round(math.degrees(latitude) * 1e7),
            round(math.degrees(longitude) * 1e7),
            round(altitude * 1000.0),
        )

    def request_streams(self) -> None:
        """Ask ArduSub for the messages `signals` is built from (SET_MESSAGE_INTERVAL)."""
        for msg_id, rate in STREAMS.values():
            self._command_long(MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, 1e6 / rate)

    # --- capture ----------------------------------------------------------------------
    def poll(self) -> None:
        """Read everything that has arrived (non-blocking) into `signals`."""
        for _ in range(10_000):  # bounded: at most this many messages per poll
            msg = self.conn.recv_match(blocking=False)
            if msg is None:
                return
            self._capture(msg)

    def _capture(self, msg: Any) -> None:
        kind = msg.get_type()
        if kind == "BAD_DATA":
            self.received["BAD_DATA"] = self.received.get("BAD_DATA", 0) + 1
            return
        if msg.get_srcSystem() != self.target_system:
            return
        self.received[kind] = self.received.get(kind, 0) + 1
        handler = getattr(self, f"_on_{kind.lower()}", None)
        if handler is not None:
            handler(msg)

    def _on_heartbeat(self, m: Any) -> None:
        if m.type == MAV_TYPE_GCS or m.get_srcComponent() != self.target_component:
            return  # another ground station, or a camera/gimbal component of the vehicle
        mode = MODE_NAMES.get(m.custom_mode, f"MODE_{m.custom_mode}")
        armed = bool(m.base_mode & MAV_MODE_FLAG_SAFETY_ARMED)
        self.signals["mode_number"] = float(m.custom_mode)
        self.signals["mode"] = mode
        self.signals["armed"] = 1.0 if armed else 0.0
        self.signals["system_status"] = float(m.system_status)
        state = (self._t, mode, armed, int(m.system_status))
        if not self.heartbeats or self.heartbeats[-1][1:] != state[1:]:
            _keep(self.heartbeats, state)

    def _on_statustext(self, m: Any) -> None:
        text = m.text if isinstance(m.text, str) else m.text.decode("ascii", "replace")
        _keep(self.statustexts, (self._t, int(m.severity), text))
        self.ready_text_seen = self.ready_text_seen or text.startswith(READY_TEXT)
        self.signals["statustext"] = text
        self.signals["statustext_severity"] = float(m.severity)

    def _on_ekf_status_report(self, m: Any) -> None:
        self.signals["ekf_flags"] = float(m.flags)
        if not self.ekf_history or self.ekf_history[-1][1] != m.flags:
            _keep(self.ekf_history, (self._t, int(m.flags)))
        for field in ("velocity_variance", "pos_horiz_variance", "pos_vert_variance"):
            self.signals[f"ekf.{field}"] = float(getattr(m, field))
        self.signals["ekf.compass_variance"] = float(m.compass_variance)

    def _on_sys_status(self, m: Any) -> None:
        self.signals["sys_status.sensors_present"] = float(m.onboard_control_sensors_present)
        self.signals["sys_status.sensors_enabled"] = float(m.onboard_control_sensors_enabled)
        self.signals["sys_status.sensors_health"] = float(m.onboard_control_sensors_health)
        self.signals["sys_status.load"] = m.load / 10.0  # per cent
        self.signals["battery_voltage"] = m.voltage_battery / 1000.0  # V

    def _on_attitude(self, m: Any) -> None:
        for name, value in (
            ("roll", m.roll), ("pitch", m.pitch), ("yaw", m.yaw),
            ("p", m.rollspeed), ("q", m.pitchspeed), ("r", m.yawspeed),
        ):  # fmt: skip
            self.signals[f"attitude.{name}"] = float(value)

    def _on_local_position_ned(self, m: Any) -> None:
        for name, value in (
            ("north", m.x), ("east", m.y), ("depth", m.z), ("vn", m.vx), ("ve", m.vy), ("vd", m.vz),
        ):  # fmt: skip
            self.signals[f"estimate.{name}"] = float(value)

    def _on_global_position_int(self, m: Any) -> None:
        self.signals["depth"] = -m.relative_alt / 1000.0  # m below home (the surface)

    def _on_param_value(self, m: Any) -> None:
        name = m.param_id if isinstance(m.param_id, str) else m.param_id.decode("ascii")
        name = name.rstrip(chr(0))
        self.signals[f"param.{name}"] = float(m.param_value)
        for sent in reversed(self.parameters_sent):
            if sent["name"] == name and "echo" not in sent:
                sent["echo"] = float(m.param_value)  # what ArduSub holds now
                break

    def _on_command_ack(self, m: Any) -> None:
        self.signals[f"command_ack.{m.command}"] = float(m.result)

    def history(self) -> dict[str, Any]:
        """What ArduSub said and did on this link, for the run record (plain JSON data)."""
        return {
            "statustexts": [
                {"t": t, "severity": sev, "text": text} for t, sev, text in self.statustexts
            ],
            "heartbeats": [
                {"t": t, "mode": mode, "armed": armed, "system_status": status}
                for t, mode, armed, status in self.heartbeats
            ],
            "ekf_flags": [{"t": t, "flags": flags} for t, flags in self.ekf_history],
            "parameters_sent": [dict(p) for p in self.parameters_sent],
            "commands_sent": [{"t": t, "command": c} for t, c in self.commands_sent],
        }

    def close(self) -> None:
        self.conn.close()
