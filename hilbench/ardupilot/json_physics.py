"""Lockstep driver for ArduPilot's JSON SITL interface: hilbench as the physics engine.

ArduPilot sends a servo packet and waits for the physics' reply before it runs its next
loop, so the pair (servo packet N, JSON reply N) is one lockstep frame and ArduPilot's clock
is the reply's `timestamp`. One frame, seen from the bench:

    frame = physics.receive()            # PWM for the next frame period, frame.packet.dt
    ... apply the PWM to the plant for dt seconds ...
    physics.reply(fdm_from_truth(truth))  # state at the end of the period

What the driver copes with (libraries/SITL/examples/JSON/readme.md):
- duplicates: ArduPilot resends the same frame (same frame count) when no reply came. A
  resend queued while the plant was still stepping is stale (the reply about to go out
  answers it) and is dropped; one arriving after the reply means the reply was lost, and
  is answered with the same reply again. Either way the plant is not stepped twice, and
  ArduPilot never gets a spare line it would take as the next frame's reply;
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
from collections import deque
from dataclasses import dataclass

from hilbench.ardupilot.json_codec import (
    FdmReply,
    ServoPacket,
    ServoPacketError,
    decode_servo_packet,
    encode_fdm_line,
)

MAX_DATAGRAM = 2048  # bytes read per datagram; a valid packet is 40 or 72
MAX_QUEUED = 1000  # datagrams looked at per reply (bounded work per frame)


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
    duplicates: int = 0  # resent frames (answered again, or dropped when stale)
    stale: int = 0  # of those, resends queued before the reply went out (not answered)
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
        self._pending: deque[tuple[bytes, tuple[str, int]]] = deque()

    @property
    def address(self) -> tuple[str, int]:
        """The bound (host, port); useful with port 0."""
        host, port = self._sock.getsockname()[:2]
        return str(host), int(port)

    def receive(self, timeout: float | None = None) -> Frame:
        """Wait for the next new frame, answering duplicates and skipping malformed datagrams.

        timeout: s of wall time, default `self.timeout` (longer for the SITL's boot).
        """
        wait = self.timeout if timeout is None else timeout
        deadline = time.monotonic() + wait
        while True:
            data, peer = self._read(deadline, wait)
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
        self._set_aside_stale_resends()
        self._sock.sendto(line, self._peer)
        self._last_line = line

    def close(self) -> None:
        self._sock.close()

    def __enter__(self) -> ArduPilotJsonPhysics:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _set_aside_stale_resends(self) -> None:
        """Before replying: drop resends of the current frame already queued (the reply
        answers them); keep anything else, in order, for receive()."""
        current = self._last.frame_count if self._last is not None else None
        for _ in range(MAX_QUEUED):
            try:
                data, peer = self._sock.recvfrom(MAX_DATAGRAM)
            except (BlockingIOError, ConnectionRefusedError):
                return
            try:
                packet = decode_servo_packet(data)
            except ServoPacketError:
                packet = None
            if packet is not None and packet.frame_count == current:
                self.stats.duplicates += 1
                self.stats.stale += 1
            else:
                self._pending.append((data, (str(peer[0]), int(peer[1]))))

    def _read(self, deadline: float, wait: float) -> tuple[bytes, tuple[str, int]]:
        if self._pending:
            return self._pending.popleft()
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([self._sock], [], [], remaining)[0]:
                host, port = self.address
                raise AutopilotSilentError(
                    f"no servo packet from ArduPilot on {host}:{port} for {wait:g} s "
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
