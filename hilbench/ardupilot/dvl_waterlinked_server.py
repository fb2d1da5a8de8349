"""The Water Linked DVL's TCP server (port 16171), served from the bench's sim loop.

Everything is non-blocking and driven by the loop (`service()` once per frame, `publish()`
per DVL reading), so the lockstep with ArduSub never waits on a DVL client. Bounded:
at most `max_clients` connections; each client's unsent output is capped at
`max_pending` bytes, and a client that falls that far behind (one that never reads) is
disconnected (`dropped`), as its lines would otherwise pile up without bound. A client's
input is read as newline-terminated JSON commands of at most MAX_LINE bytes (a longer line
disconnects it) and answered as the unit does: get_config and reset_dead_reckoning; any
other command gets success false.
"""

from __future__ import annotations

import json
import select
import socket
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from hilbench.ardupilot.dvl_waterlinked import (
    FORMAT,
    MAX_LINE,
    WATERLINKED_PORT,
    VelocityReport,
    WaterLinkedEncoder,
    encode_report,
)
from hilbench.sensors.messages import DvlReading

SPEED_OF_SOUND = 1475.0  # m/s, the unit's default configuration as documented


@dataclass
class _Client:
    sock: socket.socket
    out: bytearray = field(default_factory=bytearray)
    inp: bytearray = field(default_factory=bytearray)


class WaterLinkedDvlServer:
    """TCP server speaking the Water Linked DVL's JSON protocol to any number of readers."""

    def __init__(
        self,
        bind: tuple[str, int] = ("127.0.0.1", WATERLINKED_PORT),
        *,
        max_clients: int = 4,
        max_pending: int = 64 * 1024,
        on_reset: Callable[[], None] | None = None,
    ) -> None:
        self.listener = socket.create_server(bind, reuse_port=False)
        self.listener.setblocking(False)
        self.address: tuple[str, int] = self.listener.getsockname()[:2]
        self.max_clients = max_clients
        self.max_pending = max_pending
        self.on_reset = on_reset  # reset_dead_reckoning
        self.clients: list[_Client] = []
        self.enabled = True  # False: the DVL's cable is cut (nothing is sent)
        self.lines = 0  # lines handed to clients' buffers
        self.dropped = 0  # clients disconnected for falling behind or misbehaving
        self.refused = 0  # connections beyond max_clients

    def publish(self, line: bytes) -> None:
        """Queue one report line for every connected client and send what the socket takes."""
        if not self.enabled:
            return
        self.service()
        for c in list(self.clients):
            c.out += line
            self.lines += 1
            if len(c.out) > self.max_pending:
                self._drop(c)
        self._flush()

    def service(self) -> None:
        """Accept new clients, answer their commands, send what is pending (never blocks)."""
        self._accept()
        self._read()
        self._flush()

    def close(self) -> None:
        for c in self.clients:
            c.sock.close()
        self.clients = []
        self.listener.close()

    def _accept(self) -> None:
        while True:
            try:
                sock, _ = self.listener.accept()
            except (BlockingIOError, InterruptedError):
                return
            if len(self.clients) >= self.max_clients:
                self.refused += 1
                sock.close()
                continue
            sock.setblocking(False)
            self.clients.append(_Client(sock))

    def _read(self) -> None:
        if not self.clients:
            return
        readable, _, _ = select.select([c.sock for c in self.clients], [], [], 0.0)
        for c in [c for c in self.clients if c.sock in readable]:
            try:
                data = c.sock.recv(MAX_LINE)
            except (BlockingIOError, InterruptedError):
                continue
            except OSError:
                self._close(c)
                continue
            if not data:  # the client closed its side
                self._close(c)
                continue
            c.inp += data
            while b"\n" in c.inp:
                line, _, rest = bytes(c.inp).partition(b"\n")
                c.inp = bytearray(rest)
                c.out += self._answer(line)
            if len(c.inp) > MAX_LINE:
                self._drop(c)

    def _answer(self, line: bytes) -> bytes:
        """The unit's response to one command line (json_v3 response format)."""
        try:
            request = json.loads(line)
            command = request.get("command") if isinstance(request, dict) else None
        except (ValueError, UnicodeDecodeError):
            command = None
        result: object = None
        success, error = True, ""
        if command == "get_config":
            result = {
                "speed_of_sound": SPEED_OF_SOUND,
                "acoustic_enabled": True,
                "dark_mode_enabled": False,
                "mounting_rotation_offset": 0.0,
                "range_mode": "auto",
            }
        elif command == "reset_dead_reckoning":
            if self.on_reset is not None:
                self.on_reset()
        else:
            success, error = False, f"command {command!r} is not supported by hilbench's DVL"
        reply = {
            "response_to": command if isinstance(command, str) else "",
            "success": success,
            "error_message": error,
            "result": result,
            "format": FORMAT,
            "type": "response",
        }
        return json.dumps(reply, separators=(",", ":")).encode("ascii") + b"\n"

    def _flush(self) -> None:
        for c in list(self.clients):
            if not c.out:
                continue
            try:
                sent = c.sock.send(c.out)
            except (BlockingIOError, InterruptedError):
                continue
            except OSError:
                self._close(c)
                continue
            del c.out[:sent]

    def _drop(self, c: _Client) -> None:
        self.dropped += 1
        self._close(c)

    def _close(self, c: _Client) -> None:
        c.sock.close()
        self.clients.remove(c)


class WaterLinkedDvl:
    """hilbench's DVL readings, encoded and served: a velocity report per reading, and a
    dead-reckoning report after each (the unit's position_local)."""

    def __init__(self, encoder: WaterLinkedEncoder, server: WaterLinkedDvlServer) -> None:
        self.encoder = encoder
        self.server = server
        server.on_reset = encoder.reset_dead_reckoning

    @property
    def enabled(self) -> bool:
        return self.server.enabled

    @enabled.setter
    def enabled(self, on: bool) -> None:
        self.server.enabled = on

    def send(
        self, reading: DvlReading, attitude: Sequence[float] = (0.0, 0.0, 0.0)
    ) -> VelocityReport:
        """Encode one reading (attitude: rad, BODY roll, pitch, heading) and publish it."""
        report = self.encoder.velocity_report(reading)
        position = self.encoder.position_report(report, attitude, reading.t_arrival)
        self.server.publish(encode_report(report))
        self.server.publish(encode_report(position))
        return report

    def close(self) -> None:
        self.server.close()
