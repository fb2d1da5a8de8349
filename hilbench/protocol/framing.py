"""Message framing on a byte stream (TCP, serial) and the operator channel's JSON lines.

Data link (appendix B.2.1: "the first will send/receive the length of the actual string"):
every message is a 4-byte unsigned big-endian length L, then L bytes of payload, with
1 <= L <= MAX_FRAME_BYTES. A larger length is rejected as soon as its 4 bytes arrive, before
anything is allocated for it.

Operator channel: one UTF-8 JSON object per line, terminated by LF; a line longer than
MAX_LINE_BYTES is rejected as soon as that many bytes arrive without a newline.
"""

from __future__ import annotations

import json
import struct
from typing import Any

from hilbench.protocol.errors import ProtocolError

MAX_FRAME_BYTES = 65_536
MAX_LINE_BYTES = 1_048_576
_LENGTH = struct.Struct(">I")


def encode_frame(payload: bytes) -> bytes:
    if not 1 <= len(payload) <= MAX_FRAME_BYTES:
        raise ProtocolError(f"frame: payload of {len(payload)} bytes outside 1-{MAX_FRAME_BYTES}")
    return _LENGTH.pack(len(payload)) + payload


class FrameDecoder:
    """Incremental: feed() the bytes as they come, then take complete payloads from frames().

    Holds at most one frame's worth of bytes (4 + MAX_FRAME_BYTES) plus one read; after a
    ProtocolError the stream is out of step and the decoder refuses further input.
    """

    def __init__(self, max_frame: int = MAX_FRAME_BYTES) -> None:
        self._buffer = bytearray()
        self._max = max_frame
        self.broken: str | None = None

    def feed(self, data: bytes) -> list[bytes]:
        if self.broken:
            raise ProtocolError(f"frame: stream already out of step ({self.broken})")
        self._buffer += data
        out: list[bytes] = []
        while len(self._buffer) >= 4:
            (length,) = _LENGTH.unpack_from(self._buffer)
            if not 1 <= length <= self._max:
                self.broken = f"length prefix {length} outside 1-{self._max}"
                self._buffer.clear()
                raise ProtocolError(f"frame: {self.broken}")
            if len(self._buffer) < 4 + length:
                break
            out.append(bytes(self._buffer[4 : 4 + length]))
            del self._buffer[: 4 + length]
        return out

    @property
    def pending(self) -> int:
        """Bytes of an incomplete frame held (a truncated frame shows here at EOF)."""
        return len(self._buffer)


def encode_line(message: dict[str, Any]) -> bytes:
    try:
        text = _ENCODER.encode(message)
    except (TypeError, ValueError) as exc:
        raise ProtocolError(f"operator message: cannot encode as JSON: {exc}") from None
    return text.encode("utf-8") + b"\n"


class LineDecoder:
    """Newline-delimited JSON objects, with the same bounded-buffer discipline as frames."""

    def __init__(self, max_line: int = MAX_LINE_BYTES) -> None:
        self._buffer = bytearray()
        self._max = max_line

    def feed(self, data: bytes) -> list[dict[str, Any]]:
        self._buffer += data
        out: list[dict[str, Any]] = []
        while True:
            end = self._buffer.find(b"\n")
            if end < 0:
                if len(self._buffer) > self._max:
                    self._buffer.clear()
                    raise ProtocolError(f"operator line: no newline within {self._max} bytes")
                return out
            line = bytes(self._buffer[:end])
            del self._buffer[: end + 1]
            if len(line) > self._max:
                raise ProtocolError(f"operator line: {len(line)} bytes, limit {self._max}")
            out.append(decode_line(line))


def _reject_constant(name: str) -> float:
    raise ProtocolError(f"operator line: {name} is not a JSON number")


# json.dumps / json.loads with these options, built once (they build an encoder/decoder per
# call otherwise: four operator messages a step)
_ENCODER = json.JSONEncoder(separators=(",", ":"), allow_nan=False)
_DECODER = json.JSONDecoder(parse_constant=_reject_constant)


def decode_line(line: bytes) -> dict[str, Any]:
    try:
        value = _DECODER.decode(line.decode("utf-8"))
    except UnicodeDecodeError:
        raise ProtocolError("operator line: not UTF-8") from None
    except (json.JSONDecodeError, RecursionError) as exc:
        raise ProtocolError(f"operator line: not JSON ({str(exc)[:80]})") from None
    if not isinstance(value, dict) or not isinstance(value.get("type"), str):
        raise ProtocolError("operator line: expected a JSON object with a string 'type'")
    return value
