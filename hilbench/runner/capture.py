"""A cap on what one item may print: the start and the end of its output are kept.

pytest keeps everything an item prints (in a temporary file, then in memory, then in the
report sent to the console): a control system printing a megabyte per step would make
hundreds of megabytes of each. The item's process writes its stdout and stderr into a pipe
(hilbench.runner.isolate); this buffer keeps the head and the tail of what comes through,
and the kept text is printed where pytest captures it, with a line saying how much was
dropped; the count goes into the item's record.
"""

from __future__ import annotations

import threading


class CappedOutput:
    """The head and the tail of a byte stream, the middle only counted."""

    def __init__(self, cap: int) -> None:
        self.half = max(cap // 2, 1)
        self.head = bytearray()
        self.tail = bytearray()
        self.total = 0
        self._lock = threading.Lock()

    def add(self, data: bytes) -> None:
        with self._lock:
            self.total += len(data)
            room = self.half - len(self.head)
            if room > 0:
                self.head += data[:room]
                data = data[room:]
            if len(data) >= self.half:
                self.tail = bytearray(data[-self.half :])
            elif data:
                self.tail += data
                del self.tail[: max(len(self.tail) - self.half, 0)]

    @property
    def discarded(self) -> int:
        return self.total - len(self.head) - len(self.tail)

    def text(self) -> str:
        middle = (
            f"\n[hilbench: {self.discarded} bytes of this item's output dropped here; "
            f"{2 * self.half} bytes are kept per item]\n".encode()
            if self.discarded
            else b""
        )
        return bytes(self.head + middle + self.tail).decode("utf-8", "replace")
