"""One connection between bench and control system: the operator channel and the data link.

The operator channel (TCP, JSON lines) carries the session: hello, link, reset, tick,
status, bye. The data link (TCP or serial, length-prefixed frames) carries measurement
frames to the control system and telegrams back. Both sides use this class.
"""

from __future__ import annotations

import time
from typing import Any

from hilbench.protocol.errors import LinkError, ProtocolError
from hilbench.protocol.framing import FrameDecoder, LineDecoder, encode_frame, encode_line
from hilbench.protocol.streams import READ_CHUNK, Stream, readable

MAX_READ_PER_POLL = 4 * 65_536  # bytes taken from one stream in one poll (bounded memory)


class Session:
    """Starts with the operator channel alone (the hello/link handshake); attach() the data
    link once it is open. Messages and frames read ahead of their turn can be put back with
    unread()."""

    def __init__(self, operator: Stream, data: Stream | None = None) -> None:
        self.operator, self.data = operator, data
        self._lines, self._frames = LineDecoder(), FrameDecoder()
        self._unread: list[dict[str, Any]] = []
        self._unread_frames: list[bytes] = []

    def attach(self, data: Stream) -> None:
        self.data = data

    def unread(self, messages: list[dict[str, Any]], frames: list[bytes] | None = None) -> None:
        self._unread = messages + self._unread
        self._unread_frames = (frames or []) + self._unread_frames

    def send_json(self, message: dict[str, Any]) -> None:
        self.operator.write(encode_line(message))

    def send_frame(self, payload: bytes) -> None:
        if self.data is None:
            raise LinkError("closed", "no data link attached")
        self.data.write(encode_frame(payload))

    def send_frames(self, payloads: list[bytes]) -> None:
        """Several frames in one write (one system call, usually one TCP segment)."""
        if payloads:
            if self.data is None:
                raise LinkError("closed", "no data link attached")
            self.data.write(b"".join(encode_frame(p) for p in payloads))

    def poll(self, deadline: float) -> tuple[list[dict[str, Any]], list[bytes]]:
        """Wait until either channel has bytes (or `deadline`), then decode what arrived.

        A channel whose bytes do not decode is out of step for good: LinkError("garbage").
        """
        messages, self._unread = self._unread, []
        frames, self._unread_frames = self._unread_frames, []
        if messages or frames:
            deadline = time.monotonic()  # hand those over now, with whatever else is waiting
        streams = [self.operator] if self.data is None else [self.operator, self.data]
        closed: LinkError | None = None
        for stream in readable(streams, deadline):
            try:
                data = self._read_some(stream)
            except LinkError as exc:
                closed = exc  # report it after what the other channel delivered (a bye)
                continue
            try:
                if stream is self.operator:
                    messages += self._lines.feed(data)
                else:
                    frames += self._frames.feed(data)
            except ProtocolError as exc:
                raise LinkError("garbage", f"{stream.name}: {exc}") from None
        if closed is not None and not messages and not frames:
            raise closed
        return messages, frames

    def _read_some(self, stream: Stream) -> bytes:
        """What the stream holds, up to MAX_READ_PER_POLL. A read that came back short of
        READ_CHUNK emptied the stream's buffer: only a full one asks select() for more
        (a lockstep step reads each channel once, one system call fewer per read)."""
        data = last = stream.read_available()
        while (
            len(last) >= READ_CHUNK
            and len(data) < MAX_READ_PER_POLL
            and readable([stream], time.monotonic())
        ):
            try:
                last = stream.read_available()
            except LinkError:
                break  # decode what came before the close; the next poll reports it
            if not last:
                break
            data += last
        return data

    def close(self, data_too: bool = True) -> None:
        self.operator.close()
        if data_too and self.data is not None:
            self.data.close()
