"""Misbehaving peers end in a LinkError that names the problem, with bounded memory."""

from __future__ import annotations

import contextlib
import json
import socket
import threading
import time
from collections.abc import Callable

import numpy as np
import pytest
from protocol_test_controller import control_config, measurements_at

from hilbench.control.contract import ControlInput
from hilbench.protocol.config import LinkConfig
from hilbench.protocol.errors import LinkError
from hilbench.protocol.framing import encode_frame
from hilbench.protocol.link import make_link
from hilbench.protocol.telegram import Telegram, encode_telegram

Behaviour = Callable[[socket.socket, socket.socket], None]


def _read_line(sock: socket.socket) -> dict:
    data = b""
    while not data.endswith(b"\n"):
        chunk = sock.recv(1)
        if not chunk:
            raise ConnectionError("bench closed")
        data += chunk
    return json.loads(data)


def _until_closed(sock: socket.socket) -> None:
    """Keep the connection open, reading, until the bench hangs up (at most 5 s)."""
    sock.settimeout(5)
    while sock.recv(65536):
        pass


def _handshake(address: tuple[str, int]) -> tuple[socket.socket, socket.socket]:
    op = socket.create_connection(address)
    op.sendall(b'{"type":"hello","protocol":1}\n')
    link = _read_line(op)
    data = socket.create_connection((link["host"], link["port"]))
    assert _read_line(op)["type"] == "reset"
    op.sendall(b'{"type":"ready"}\n')
    return op, data


def _fake_peer(behaviour: Behaviour, **cfg) -> None:
    settings = {"connect_timeout": 2, "step_timeout": 0.1, "silent_timeout": 0.3, **cfg}
    config = LinkConfig(kind="tcp", **settings)
    link = make_link(config, None, np.random.default_rng(0))

    def run() -> None:
        try:
            op, data = _handshake(link.peer.address)  # type: ignore[attr-defined]
            behaviour(op, data)
        except OSError:
            pass  # the bench hung up on us, as it should

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    try:
        link.reset(control_config())
        for k in range(50):
            link.step(ControlInput(0.1 * k, measurements_at(k)))
    finally:
        link.close()
        thread.join(timeout=5)


def _expect(reason: str, fragment: str, behaviour: Behaviour, **cfg) -> None:
    with pytest.raises(LinkError, match=fragment) as info:
        _fake_peer(behaviour, **cfg)
    assert info.value.reason == reason


def _say_nothing(op: socket.socket, data: socket.socket) -> None:
    _until_closed(op)


def test_peer_that_connects_and_says_nothing():
    config = LinkConfig(kind="tcp", connect_timeout=0.3)
    link = make_link(config, None, np.random.default_rng(0))
    sock = socket.create_connection(link.peer.address)  # type: ignore[attr-defined]
    with pytest.raises(LinkError, match="said nothing") as info:
        link.reset(control_config())
    assert info.value.reason == "silent"
    sock.close()
    link.close()


def test_no_peer_at_all():
    link = make_link(LinkConfig(kind="tcp", connect_timeout=0.2), None, np.random.default_rng(0))
    with pytest.raises(LinkError, match="no control system connected"):
        link.reset(control_config())
    link.close()


def test_garbage_instead_of_hello():
    link = make_link(LinkConfig(kind="tcp", connect_timeout=1), None, np.random.default_rng(0))
    sock = socket.create_connection(link.peer.address)  # type: ignore[attr-defined]
    sock.sendall(b"\x00\xff garbage \x13\n")
    with pytest.raises(LinkError, match="operator line") as info:
        link.reset(control_config())
    assert info.value.reason == "garbage"
    sock.close()
    link.close()


def test_silent_after_reset_times_out_steps_then_errors():
    _expect("silent", "no valid telegram", _say_nothing)


def test_two_gigabyte_length_prefix():
    def behaviour(op: socket.socket, data: socket.socket) -> None:
        data.sendall((2**31).to_bytes(4, "big") + b"x" * 100)
        _until_closed(op)

    _expect("garbage", "length prefix 2147483648", behaviour)


def test_flood_of_telegrams():
    def behaviour(op: socket.socket, data: socket.socket) -> None:
        _read_line(op)
        frame = encode_frame(encode_telegram(Telegram(0, (0.1,))))
        data.sendall(frame * 2000)
        _until_closed(op)

    _expect("flood", "more than 64", behaviour)


def test_random_bytes_in_valid_frames():
    rng = np.random.default_rng(5)

    def behaviour(op: socket.socket, data: socket.socket) -> None:
        _read_line(op)
        for _ in range(20):
            data.sendall(encode_frame(rng.bytes(28)))
        _until_closed(op)

    _expect("garbage", "malformed telegrams in a row", behaviour)


def test_endless_operator_line_is_bounded():
    def behaviour(op: socket.socket, data: socket.socket) -> None:
        chunk = b"x" * 65536
        for _ in range(20):  # 1.3 MB without a newline
            op.sendall(chunk)
        _until_closed(op)

    _expect("garbage", "no newline within", behaviour)


def test_peer_that_closes():
    def behaviour(op: socket.socket, data: socket.socket) -> None:
        op.close()
        data.close()

    _expect("closed", "closed", behaviour)


def test_unknown_operator_message():
    def behaviour(op: socket.socket, data: socket.socket) -> None:
        op.sendall(b'{"type":"launch_missiles"}\n')
        _until_closed(op)

    _expect("garbage", "launch_missiles", behaviour)


def test_malformed_status():
    def behaviour(op: socket.socket, data: socket.socket) -> None:
        tick = _read_line(op)
        data.sendall(encode_frame(encode_telegram(Telegram(tick["step"], (0.1,)))))
        op.sendall(b'{"type":"status","step":0,"mode":"dp"}\n')
        _until_closed(op)

    _expect("garbage", "malformed status", behaviour)


def test_one_bad_telegram_per_step_is_garbage_after_eight_in_a_row():
    def behaviour(op: socket.socket, data: socket.socket) -> None:
        while True:
            _read_line(op)  # each tick gets one telegram with a broken CRC
            bad = bytearray(encode_telegram(Telegram(0, (0.1,))))
            bad[-1] ^= 0xFF
            data.sendall(encode_frame(bytes(bad)))

    _expect("garbage", "8 malformed telegrams in a row", behaviour, silent_timeout=30)


def test_control_system_side_refuses_a_flooding_bench():
    import io

    from protocol_test_controller import ProportionalController

    from hilbench.protocol.framing import encode_line
    from hilbench.protocol.measurement_frames import encode_measurement
    from hilbench.protocol.operator import config_to_json
    from hilbench.protocol.serve import serve_control_system

    op_server, data_server = (
        socket.create_server(("127.0.0.1", 0)),
        socket.create_server(("127.0.0.1", 0)),
    )
    log = io.StringIO()
    result: dict[str, int] = {}

    def cs() -> None:
        port = op_server.getsockname()[1]
        result["rc"] = serve_control_system(ProportionalController(), "127.0.0.1", port, log=log)

    thread = threading.Thread(target=cs, daemon=True)
    thread.start()
    op, _ = op_server.accept()
    assert _read_line(op)["type"] == "hello"
    link = {"type": "link", "kind": "tcp", "host": "127.0.0.1", "resume": False}
    op.sendall(encode_line({**link, "port": data_server.getsockname()[1]}))
    data, _ = data_server.accept()
    op.sendall(encode_line({"type": "reset", "config": config_to_json(control_config())}))
    assert _read_line(op)["type"] == "ready"
    frame = encode_frame(encode_measurement(measurements_at(0)[0]))
    with contextlib.suppress(OSError):  # the control system may hang up mid-flood, as it should
        data.sendall(frame * 5000)
    thread.join(timeout=10)
    assert result["rc"] == 1
    assert "link flood: more than 4096 measurement frames" in log.getvalue()
    for s in (op, data, op_server, data_server):
        s.close()


def test_a_status_read_ahead_of_its_tick_is_kept_for_it():
    """A peer that answers in bursts: tick j even gets its telegram alone; tick j + 1 gets
    the status of j and its own telegram and status at once. Settling j's status (the bench
    does it while tick j + 1 is computed) reads j + 1's too, which must not be lost."""
    from hilbench.control.contract import ControlStatus
    from hilbench.protocol.framing import encode_line
    from hilbench.protocol.operator import status_to_json

    def status(j: int) -> bytes:
        return encode_line(status_to_json(j, ControlStatus(signals={"tick": float(j)})))

    def behaviour() -> None:
        with contextlib.suppress(OSError):
            op, data = _handshake(link.peer.address)  # type: ignore[attr-defined]
            while (tick := _read_line(op))["type"] == "tick":  # until bye
                j = tick["step"]
                if j % 2 == 1:
                    op.sendall(status(j - 1) + status(j))
                data.sendall(encode_frame(encode_telegram(Telegram(j, (0.1,)))))

    config = LinkConfig(kind="tcp", connect_timeout=2, step_timeout=1.0)
    link = make_link(config, None, np.random.default_rng(0))
    threading.Thread(target=behaviour, daemon=True).start()
    link.reset(control_config(1))
    settled: list[float | None] = []

    def settle() -> None:  # as the simulation loop does, while the next tick is computed
        settled.append(link.settle().signals.get("tick"))

    try:
        for k in range(12):
            link.step(ControlInput(0.1 * k, ()), meanwhile=settle, status_later=True)
        settle()
    finally:
        link.close()
    assert settled == [None] + [float(k) for k in range(12)]


def test_a_flood_while_the_status_is_settled_is_bounded():
    """Telegrams poured out after the telegram, before the status: the bench reads them
    while it settles the status (they would be the next tick's) and stops at the bound."""
    from hilbench.control.contract import ControlInput as Input

    def behaviour() -> None:
        with contextlib.suppress(OSError):
            op, data = _handshake(link.peer.address)  # type: ignore[attr-defined]
            _read_line(op)
            data.sendall(encode_frame(encode_telegram(Telegram(0, (0.1,)))))
            time.sleep(0.2)  # step() has returned with telegram 0: the flood meets settle()
            data.sendall(encode_frame(encode_telegram(Telegram(1, (0.1,)))) * 500)
            _until_closed(op)

    config = LinkConfig(kind="tcp", connect_timeout=2, step_timeout=1.0)
    link = make_link(config, None, np.random.default_rng(0))
    threading.Thread(target=behaviour, daemon=True).start()
    link.reset(control_config(1))
    try:
        link.step(Input(0.0, ()), status_later=True)
        with pytest.raises(LinkError, match="more than 64 messages") as info:
            link.settle()
        assert info.value.reason == "flood"
    finally:
        link.close()
