"""Length-prefixed frames and JSON lines: bounded buffers, oversized lengths rejected early."""

from __future__ import annotations

import pytest

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.framing import (
    MAX_FRAME_BYTES,
    FrameDecoder,
    LineDecoder,
    encode_frame,
    encode_line,
)


def test_frame_is_big_endian_length_then_payload():
    assert encode_frame(b"abc") == b"\x00\x00\x00\x03abc"


def test_decoder_reassembles_byte_by_byte():
    stream = encode_frame(b"hello") + encode_frame(b"x" * 300)
    decoder, out = FrameDecoder(), []
    for i in range(len(stream)):
        out += decoder.feed(stream[i : i + 1])
    assert out == [b"hello", b"x" * 300]
    assert decoder.pending == 0


def test_two_gigabyte_prefix_is_rejected_before_the_payload_arrives():
    decoder = FrameDecoder()
    with pytest.raises(ProtocolError, match="2147483648"):
        decoder.feed((2**31).to_bytes(4, "big"))
    assert decoder.pending == 0
    with pytest.raises(ProtocolError, match="out of step"):
        decoder.feed(b"more")


def test_limits():
    with pytest.raises(ProtocolError):
        encode_frame(b"")
    with pytest.raises(ProtocolError):
        encode_frame(bytes(MAX_FRAME_BYTES + 1))
    with pytest.raises(ProtocolError, match="length prefix 0"):
        FrameDecoder().feed(bytes(4))


def test_truncated_frame_stays_pending():
    decoder = FrameDecoder()
    assert decoder.feed(encode_frame(b"abcdef")[:-2]) == []
    assert decoder.pending == 8


def test_json_lines():
    decoder = LineDecoder()
    data = encode_line({"type": "tick", "step": 1}) + encode_line({"type": "bye"})
    assert decoder.feed(data[:5]) == []
    assert decoder.feed(data[5:]) == [{"type": "tick", "step": 1}, {"type": "bye"}]


@pytest.mark.parametrize(
    "line, fragment",
    [
        (b"[1,2]\n", "JSON object"),
        (b'{"step":1}\n', "JSON object"),
        (b"{nope\n", "not JSON"),
        (b'{"type":"x","v":NaN}\n', "NaN"),
        (b"\xff\xfe\n", "UTF-8"),
    ],
)
def test_bad_lines(line: bytes, fragment: str):
    with pytest.raises(ProtocolError, match=fragment):
        LineDecoder().feed(line)


def test_line_without_newline_is_bounded():
    decoder = LineDecoder(max_line=1000)
    decoder.feed(b"x" * 999)
    with pytest.raises(ProtocolError, match="no newline"):
        decoder.feed(b"xx")


def test_operator_numbers_too_large_for_a_float():
    from hilbench.protocol.operator import array, number

    with pytest.raises(ProtocolError, match="too large"):
        number({"t": 10**400}, "t", "tick")
    with pytest.raises(ProtocolError, match="array of numbers"):
        array({"a": [10**400, 0, 0]}, "a", (3,), "x")


def test_status_signal_too_large():
    from hilbench.protocol.operator import status_from_json

    status = {"mode": "dp", "eta_hat": [0] * 6, "nu_hat": [0] * 6, "alarms": {}}
    with pytest.raises(ProtocolError, match="too large"):
        status_from_json({**status, "signals": {"x": 10**400}})
    assert status_from_json({**status, "signals": {"x": 2}}).signals == {"x": 2.0}
