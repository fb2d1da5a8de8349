"""hilbench's DVL as ArduSub's visual-odometry input: MAVLink VISION_POSITION_DELTA.

This is how a Water Linked DVL feeds ArduSub on a real vehicle. ArduPilot's EKF3 turns
each message into a body-frame velocity, position_delta / time_delta, and uses
angle_delta / time_delta only to correct for the sensor's lever arm (VISO_POS_X/Y/Z);
it drops messages whose confidence is below VISO_QUAL_MIN.

The DVL reading is in the DVL's own mounted frame; it is rotated into BODY here, so
ArduSub's VISO_ORIENT stays 0 (none). A reading without bottom lock, or flagged invalid,
is not sent: ArduSub sees a DVL dropout as its EKF would on the vehicle. A frozen DVL
keeps its flag valid, so its stale velocity is sent, as the fault intends.
"""

from __future__ import annotations

import errno
import select
import socket
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hilbench.ardupilot.mavlink_link import load_mavutil
from hilbench.frames import Rzyx
from hilbench.sensors.messages import DvlReading

MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY = 197


@dataclass(frozen=True)
class VisionPositionDelta:
    """The fields of MAVLink VISION_POSITION_DELTA (id 11011)."""

    time_usec: int  # us, time the velocity was measured (simulated time)
    time_delta_usec: int  # us, the interval the deltas cover
    angle_delta: tuple[float, float, float]  # rad, BODY roll/pitch/yaw change over the interval
    position_delta: tuple[float, float, float]  # m, BODY forward/right/down over the interval
    confidence: float  # per cent, 0..100


class DvlDeltaEncoder:
    """DvlReading -> VisionPositionDelta (no I/O; keeps the previous reading's time)."""

    def __init__(self, mounting_rpy: Sequence[float] = (0.0, 0.0, 0.0), rate: float = 5.0):
        if rate <= 0:
            raise ValueError(f"DVL rate {rate} Hz must be positive")
        self.R_b_dvl = Rzyx(*mounting_rpy)  # DVL frame -> BODY
        self.nominal_period = 1.0 / rate  # s, the first message's interval
        self.sent = 0
        self.skipped = 0  # invalid, no bottom lock, or not later than the previous one
        self._last_t: float | None = None

    def encode(
        self, reading: DvlReading, angular_rate: Sequence[float] = (0.0, 0.0, 0.0)
    ) -> VisionPositionDelta | None:
        """The message for one reading, or None when it must not be sent.

        angular_rate: rad/s, BODY [p, q, r] over the interval (e.g. the IMU's), for the
        lever-arm correction; the DVL itself does not measure it.
        """
        dt = self.nominal_period if self._last_t is None else reading.t - self._last_t
        if not (reading.valid and reading.bottom_lock) or dt <= 0:
            self.skipped += 1
            return None
        self._last_t = reading.t
        v_body = self.R_b_dvl @ np.array([reading.u_b, reading.v_b, reading.w_b])
        d_pos = v_body * dt
        d_ang = np.asarray(angular_rate, dtype=float) * dt
        self.sent += 1
        return VisionPositionDelta(
            time_usec=round(reading.t * 1e6),
            time_delta_usec=round(dt * 1e6),
            angle_delta=(float(d_ang[0]), float(d_ang[1]), float(d_ang[2])),
            position_delta=(float(d_pos[0]), float(d_pos[1]), float(d_pos[2])),
            confidence=100.0,
        )


class _TcpWriter:
    """A non-blocking TCP client for a MAVLink encoder: connects without waiting, queues what
    the socket cannot take yet (whole messages, up to OUT_CAP bytes; a message beyond that
    is dropped whole, as a full serial link loses it, never cut), and reconnects when the
    other end closes. The bench's loop never waits on it."""

    OUT_CAP = 65536  # bytes queued for a slow reader

    def __init__(self, host: str, port: int, retry_period: float = 0.02) -> None:
        self.address = (host, port)
        self.retry_period = retry_period  # s of wall time between connection attempts
        self.sock: socket.socket | None = None
        self.connected = False
        self.attempts = 0
        self.dropped = 0  # messages not sent: not connected, or the queue was full
        self._out = bytearray()  # bytes the socket has not taken yet
        self._next_try = 0.0

    def service(self) -> bool:
        """Advance the connection (never blocking); True while connected."""
        if self.connected:
            self._flush()
            self._drain()
            return self.connected
        now = time.monotonic()
        if self.sock is None:
            if now < self._next_try:
                return False
            self._next_try = now + self.retry_period
            self.attempts += 1
            self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            self.sock.setblocking(False)
            self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            code = self.sock.connect_ex(self.address)
            if code not in (0, errno.EINPROGRESS, errno.EWOULDBLOCK):
                self._drop_socket()
                return False
        if not select.select([], [self.sock], [], 0)[1]:
            return False  # still connecting
        if self.sock.getsockopt(socket.SOL_SOCKET, socket.SO_ERROR) != 0:
            self._drop_socket()  # refused: the SITL has not opened its port yet
            return False
        self.connected = True
        return True

    def write(self, data: bytes) -> None:
        if not self.connected or len(self._out) + len(data) > self.OUT_CAP:
            self.dropped += 1
            return
        self._out += data
        self._flush()

    def _flush(self) -> None:
        if not self._out or self.sock is None:
            return
        try:
            sent = self.sock.send(self._out)
        except BlockingIOError:
            return
        except OSError:
            self._drop_socket()
            return
        del self._out[:sent]

    def _drain(self) -> None:
        """Read and discard what ArduSub sends on this port (bounded), so its output
        buffer never fills; an orderly close or an error means reconnecting."""
        assert self.sock is not None
        for _ in range(16):
            try:
                data = self.sock.recv(65536)
            except BlockingIOError:
                return
            except OSError:
                self._drop_socket()
                return
            if not data:
                self._drop_socket()
                return

    def _drop_socket(self) -> None:
        if self.sock is not None:
            self.sock.close()
        self.sock = None
        self.connected = False
        self._out.clear()  # a new connection starts at a message boundary

    def close(self) -> None:
        self._drop_socket()


class DvlMavlinkSender:
    """Sends encoded DVL readings on their own MAVLink connection, as the DVL's driver on
    the vehicle would (so cutting the ground-station link does not cut the DVL).

    A `tcp:host:port` URL is connected without blocking, and retried until the port
    opens: ArduPilot's SITL opens SERIAL1's port only after its boot has run on physics
    frames, so a connection that waited before answering frames would never be made.
    Readings before the connection are encoded (their time is kept) but not sent.
    Other URLs (udpout:...) go through pymavlink as they are.
    """

    def __init__(
        self,
        url: str,
        encoder: DvlDeltaEncoder,
        *,
        system_id: int = 1,
        component_id: int = MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY,
        connect_retries: int = 3,
    ) -> None:
        self.encoder = encoder
        self.url = url
        self.enabled = True  # False: the DVL's cable is cut (nothing is sent)
        mavutil = load_mavutil()
        self._tcp: _TcpWriter | None = None
        self.conn: Any = None
        if url.startswith("tcp:"):
            host, _, port = url[len("tcp:") :].rpartition(":")
            if not host or not port.isdigit():
                raise ValueError(f"DVL address {url!r}: expected tcp:host:port")
            self._tcp = _TcpWriter(host, int(port))
            self.mav: Any = mavutil.mavlink.MAVLink(self._tcp, system_id, component_id)
        else:
            self.conn = mavutil.mavlink_connection(
                url, source_system=system_id, source_component=component_id,
                retries=connect_retries,
            )  # fmt: skip
            self.mav = self.conn.mav

    @property
    def connected(self) -> bool:
        return self._tcp.connected if self._tcp is not None else True

    @property
    def unsent(self) -> int:
        """Encoded messages not sent because the connection was not (yet) up."""
        return self._tcp.dropped if self._tcp is not None else 0

    def service(self) -> None:
        """Advance a pending TCP connection and drain what ArduSub sent (never blocks)."""
        if self._tcp is not None:
            self._tcp.service()

    def send(
        self, reading: DvlReading, angular_rate: Sequence[float] = (0.0, 0.0, 0.0)
    ) -> VisionPositionDelta | None:
        msg = self.encoder.encode(reading, angular_rate)
        if msg is not None and self.enabled:
            self.service()
            self.mav.vision_position_delta_send(
                msg.time_usec,
                msg.time_delta_usec,
                list(msg.angle_delta),
                list(msg.position_delta),
                msg.confidence,
            )
        return msg

    def close(self) -> None:
        if self._tcp is not None:
            self._tcp.close()
        if self.conn is not None:
            self.conn.close()
