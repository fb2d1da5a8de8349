"""Lockstep driver for ArduPilot's JSON SITL interface: hilbench as the physics engine.

ArduPilot sends a servo packet and waits for the physics' reply before it runs its next
loop, so the pair (servo packet N, JSON reply N) is one lockstep frame and ArduPilot's clock
is the reply's `timestamp`. One frame, seen from the bench:

    frame = physics.receive()            # PWM for the next frame period, frame.packet.dt
    ... apply the PWM to the plant for dt seconds ...
    physics.reply(fdm_from_truth(truth))  # state at the end of the period

What the driver copes with (libraries/SITL/examples/JSON/readme.md):
- duplicates: ArduPilot resends the same frame (same frame count) when no reply came; the
  driver re-sends its last reply instead of stepping the plant twice;
- restarts: a frame count that goes backwards means the SITL was restarted; the frame is
  flagged `restarted` so the caller can reset (or fail) the run;
- silence: no valid packet within `timeout` seconds of wall time raises AutopilotSilentError;
- malformed datagrams are counted and skipped; `max_malformed` in a row raise
  MalformedStreamError (a good packet proves the link and resets the run of bad ones).
"""

from __future__ import annotations

import select
import socket
import time
from dataclasses import dataclass

from hilbench.ardupilot.json_codec import (
    FdmReply,
    ServoPacket,
    ServoPacketError,
    decode_servo_packet,
    encode_fdm_line,
)

MAX_DATAGRAM = 2048  # bytes read per datagram; a valid packet is 40 or 72


class AutopilotSilentError(TimeoutError):
    """No valid servo packet arrived in time: the SITL is not running, or not on this port."""


class MalformedStreamError(RuntimeError):
    """Too many invalid datagrams in a row: something other than ArduPilot is sending."""


@dataclass(frozen=True)
class Frame:
    packet: ServoPacket
    peer: tuple[str, int]  # where the packet came from; the reply goes back there
    restarted: bool  # frame count went backwards: the autopilot restarted
    lost: int  # frames missing between the previous packet and this one


@dataclass
class LinkStats:
    frames: int = 0  # new frames handed to the caller
    duplicates: int = 0  # resent frames answered with the previous reply
    restarts: int = 0
    lost: int = 0
    malformed: int = 0
    last_error: str = ""  # the reason the last malformed datagram was refused


class ArduPilotJsonPhysics:
    """The physics end of the JSON interface, bound to a UDP port (default 127.0.0.1:9002)."""

    def __init__(
        self,
        bind: tuple[str, int] = ("127.0.0.1", 9002),
        timeout: float = 5.0,
        max_malformed: int = 50,
    ) -> None:
        if timeout <= 0 or max_malformed < 1:
            raise ValueError("timeout must be > 0 s and max_malformed >= 1")
        self.timeout = timeout
        self.max_malformed = max_malformed
        self.stats = LinkStats()
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self._sock.bind(bind)
        except OSError as exc:
            self._sock.close()
            raise OSError(f"cannot bind the JSON physics port {bind[0]}:{bind[1]}: {exc}") from exc
        self._sock.setblocking(False)
        self._last: ServoPacket | None = None
        self._peer: tuple[str, int] | None = None
        self._last_line: bytes | None = None
        self._bad_in_a_row = 0

    @property
    def address(self) -> tuple[str, int]:
        """The bound (host, port); useful with port 0."""
        host, port = self._sock.getsockname()[:2]
        return str(host), int(port)

    def receive(self) -> Frame:
        """Wait for the next new frame, answering duplicates and skipping malformed datagrams."""
        deadline = time.monotonic() + self.timeout
        while True:
            data, peer = self._read(deadline)
            try:
                packet = decode_servo_packet(data)
            except ServoPacketError as exc:
                self._refuse(str(exc))
                continue
            self._bad_in_a_row = 0
            last = self._last
            if last is not None and packet.frame_count == last.frame_count:
                self.stats.duplicates += 1
                if self._last_line is not None:
                    self._sock.sendto(self._last_line, peer)
                continue
            restarted = last is not None and packet.frame_count < last.frame_count
            lost = 0 if last is None or restarted else packet.frame_count - last.frame_count - 1
            self.stats.frames += 1
            self.stats.restarts += int(restarted)
            self.stats.lost += lost
            self._last, self._peer = packet, peer
            if restarted:
                self._last_line = None
            return Frame(packet=packet, peer=peer, restarted=restarted, lost=lost)

    def reply(self, state: FdmReply) -> None:
        """Send the state at the end of the current frame to the autopilot."""
        if self._peer is None:
            raise RuntimeError("reply() before any servo packet: there is no autopilot to answer")
        line = encode_fdm_line(state)
        self._sock.sendto(line, self._peer)
        self._last_line = line

    def close(self) -> None:
        self._sock.close()

    def __enter__(self) -> ArduPilotJsonPhysics:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _read(self, deadline: float) -> tuple[bytes, tuple[str, int]]:
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([self._sock], [], [], remaining)[0]:
                host, port = self.address
                raise AutopilotSilentError(
                    f"no servo packet from ArduPilot on {host}:{port} for {self.timeout:g} s "
                    f"(is the SITL running with --model JSON, sending to this port?)"
                )
            try:
                data, peer = self._sock.recvfrom(MAX_DATAGRAM)
            except ConnectionRefusedError:
                continue  # ICMP for an earlier reply: the autopilot's port closed (restart)
            return data, (str(peer[0]), int(peer[1]))

    def _refuse(self, reason: str) -> None:
        self.stats.malformed += 1
        self.stats.last_error = reason
        self._bad_in_a_row += 1
        if self._bad_in_a_row >= self.max_malformed:
            raise MalformedStreamError(
                f"{self._bad_in_a_row} invalid datagrams in a row on the JSON physics port; "
                f"last: {reason}"
            )
