"""One poll of a Session: what it takes from a channel in one go."""

from __future__ import annotations

import socket
import time

from hilbench.protocol.framing import encode_frame
from hilbench.protocol.session import MAX_READ_PER_POLL, Session
from hilbench.protocol.streams import READ_CHUNK, SocketStream


def _pair() -> tuple[Session, socket.socket, socket.socket]:
    bench_op, peer_op = socket.socketpair()
    bench_data, peer_data = socket.socketpair()
    for s in (peer_op, peer_data):
        s.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 4 * MAX_READ_PER_POLL)
    session = Session(SocketStream(bench_op, "operator"), SocketStream(bench_data, "data"))
    return session, peer_op, peer_data


def test_a_burst_larger_than_one_read_comes_in_one_poll() -> None:
    # three 60 kB frames (> 2 reads of READ_CHUNK, < MAX_READ_PER_POLL): a full read asks
    # for more, so one poll hands over all three
    session, peer_op, peer_data = _pair()
    payloads = [bytes([65 + i]) * 60_000 for i in range(3)]
    assert READ_CHUNK < sum(len(p) for p in payloads) < MAX_READ_PER_POLL
    peer_data.sendall(b"".join(encode_frame(p) for p in payloads))
    time.sleep(0.05)
    messages, frames = session.poll(time.monotonic() + 1.0)
    assert messages == [] and frames == payloads
    session.close()
    peer_op.close()
    peer_data.close()


def test_a_short_message_is_taken_with_what_else_is_waiting() -> None:
    session, peer_op, peer_data = _pair()
    peer_op.sendall(b'{"type":"status","step":3}\n')
    peer_data.sendall(encode_frame(b"telegram"))
    time.sleep(0.05)
    messages, frames = session.poll(time.monotonic() + 1.0)
    assert messages == [{"type": "status", "step": 3}] and frames == [b"telegram"]
    session.close()
    peer_op.close()
    peer_data.close()
