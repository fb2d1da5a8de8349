"""The two ways the wire goes wrong: a malformed message, and a link that stops working."""

from __future__ import annotations


class ProtocolError(ValueError):
    """Bytes that do not decode: bad checksum, wrong field count, non-number, oversized frame.

    Every decoder in this package raises this and nothing else on malformed input; the message
    names the format and what was wrong, so a log line tells the user where to look.
    """


class LinkError(RuntimeError):
    """The peer cannot be worked with: silent, gone, flooding or sending garbage.

    The runner turns it into a test ERROR (not a FAIL): the control system was not tested.
    `reason` is one short phrase ("silent", "closed", "flood", "garbage", "timeout").
    """

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(f"link {reason}: {message}")
        self.reason = reason
