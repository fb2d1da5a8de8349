"""Byte streams under the links: a TCP socket or a serial line, both select()-able.

A stream reads what is there (after select says it is readable) and writes with a bounded
wait; an orderly or broken close of the far end is a LinkError("closed").
"""

from __future__ import annotations

import contextlib
import os
import select
import socket
import time
from collections.abc import Sequence
from typing import Protocol

import serial

from hilbench.protocol.errors import LinkError

READ_CHUNK = 65_536


class Stream(Protocol):
    name: str

    def fileno(self) -> int: ...

    def read_available(self) -> bytes: ...

    def write(self, data: bytes) -> None: ...

    def close(self) -> None: ...


class SocketStream:
    def __init__(self, sock: socket.socket, name: str, write_timeout: float = 5.0) -> None:
        self.sock, self.name = sock, name
        sock.settimeout(write_timeout)
        with contextlib.suppress(OSError):
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)

    def fileno(self) -> int:
        return self.sock.fileno()

    def read_available(self) -> bytes:
        try:
            data = self.sock.recv(READ_CHUNK)
        except OSError as exc:
            raise LinkError("closed", f"{self.name}: {exc}") from None
        if not data:
            raise LinkError("closed", f"{self.name}: the peer closed the connection")
        return data

    def write(self, data: bytes) -> None:
        try:
            self.sock.sendall(data)
        except TimeoutError:
            raise LinkError("timeout", f"{self.name}: the peer does not read") from None
        except OSError as exc:
            raise LinkError("closed", f"{self.name}: {exc}") from None

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self.sock.shutdown(socket.SHUT_RDWR)
        self.sock.close()


class SerialStream:
    """pyserial over a real port or a pseudo-terminal (8N1, no flow control)."""

    def __init__(self, device: str, baud: int, write_timeout: float = 5.0) -> None:
        self.name = f"serial {device}"
        try:
            self.port = serial.Serial(device, baud, timeout=0, write_timeout=write_timeout)
        except (serial.SerialException, OSError, ValueError) as exc:
            raise LinkError("closed", f"{self.name}: cannot open ({exc})") from None

    def fileno(self) -> int:
        return int(self.port.fileno())

    def read_available(self) -> bytes:
        try:
            data = bytes(self.port.read(max(1, min(READ_CHUNK, self.port.in_waiting))))
        except (serial.SerialException, OSError) as exc:
            raise LinkError("closed", f"{self.name}: {exc}") from None
        return data

    def write(self, data: bytes) -> None:
        try:
            self.port.write(data)
        except serial.SerialTimeoutException:
            raise LinkError("timeout", f"{self.name}: the line does not drain") from None
        except (serial.SerialException, OSError) as exc:
            raise LinkError("closed", f"{self.name}: {exc}") from None

    def close(self) -> None:
        with contextlib.suppress(serial.SerialException, OSError):
            self.port.close()


def readable(streams: Sequence[Stream], deadline: float) -> list[Stream]:
    """The streams with bytes (or EOF) waiting, by `deadline` (time.monotonic())."""
    timeout = max(0.0, deadline - time.monotonic())
    ready, _, _ = select.select(list(streams), [], [], timeout)
    return list(ready)


def listen(host: str, port: int) -> socket.socket:
    server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        server.bind((host, port))
    except OSError as exc:
        server.close()
        raise LinkError("closed", f"cannot listen on {host}:{port} ({exc})") from None
    server.listen(4)
    return server


def connect(host: str, port: int, deadline: float, what: str) -> socket.socket:
    """Connect, retrying until `deadline` (the bench may not be listening yet)."""
    while True:
        try:
            return socket.create_connection((host, port), timeout=1.0)
        except OSError as exc:
            if time.monotonic() >= deadline:
                raise LinkError(
                    "closed", f"{what}: cannot connect to {host}:{port} ({exc})"
                ) from None
            time.sleep(0.02)


def parse_address(text: str) -> tuple[str, int]:
    """'HOST:PORT' as (host, port); a ValueError names what was wrong."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"expected HOST:PORT with a port 1-65535, got {text!r}")
    return host, int(port)


class FdStream:
    """An already-open file descriptor, e.g. the master side of a pseudo-terminal."""

    def __init__(self, fd: int, name: str) -> None:
        self.fd, self.name = fd, name

    def fileno(self) -> int:
        return self.fd

    def read_available(self) -> bytes:
        try:
            data = os.read(self.fd, READ_CHUNK)
        except OSError as exc:
            raise LinkError("closed", f"{self.name}: {exc}") from None
        if not data:
            raise LinkError("closed", f"{self.name}: end of file")
        return data

    def write(self, data: bytes) -> None:
        view = memoryview(data)
        while view:
            try:
                n = os.write(self.fd, view)
            except BlockingIOError:
                time.sleep(0.001)
                continue
            except OSError as exc:
                raise LinkError("closed", f"{self.name}: {exc}") from None
            view = view[n:]

    def close(self) -> None:
        with contextlib.suppress(OSError):
            os.close(self.fd)
