import math

import pytest

from hilbench.ardupilot.dvl_mavlink import DvlDeltaEncoder
from hilbench.sensors.messages import DvlReading


def _dvl(t: float, u: float, v: float, w: float, *, lock: bool = True, valid: bool = True):
    return DvlReading("dvl", t, t + 0.01, valid, lock, u, v, w, 0.0, 0.0, 0.0)


def test_position_delta_is_velocity_times_the_interval_since_the_last_reading() -> None:
    enc = DvlDeltaEncoder(rate=5.0)
    first = enc.encode(_dvl(1.0, 0.5, -0.2, 0.1))
    assert first is not None  # no previous reading: the nominal period 1/5 s
    assert first.time_delta_usec == 200_000 and first.time_usec == 1_000_000
    assert first.position_delta == pytest.approx((0.1, -0.04, 0.02))
    second = enc.encode(_dvl(1.25, 0.4, 0.0, 0.0))
    assert second is not None
    assert second.time_delta_usec == 250_000
    assert second.position_delta == pytest.approx((0.1, 0.0, 0.0))
    assert second.confidence == 100.0


def test_a_dvl_mounted_at_minus_45_deg_yaw_is_rotated_into_body() -> None:
    # v_b = Rz(-45 deg) v_dvl: 1 m/s along the DVL's x is (cos 45, -sin 45) in BODY
    enc = DvlDeltaEncoder(mounting_rpy=(0.0, 0.0, math.radians(-45)), rate=1.0)
    msg = enc.encode(_dvl(0.0, 1.0, 0.0, 0.0))
    assert msg is not None
    assert msg.position_delta == pytest.approx((math.sqrt(0.5), -math.sqrt(0.5), 0.0))


def test_angle_delta_is_the_body_rate_over_the_interval() -> None:
    enc = DvlDeltaEncoder(rate=4.0)
    msg = enc.encode(_dvl(0.0, 0, 0, 0), angular_rate=(0.0, 0.0, 0.2))
    assert msg is not None and msg.angle_delta == pytest.approx((0.0, 0.0, 0.05))


def test_lost_bottom_lock_or_invalid_readings_are_not_sent() -> None:
    enc = DvlDeltaEncoder(rate=5.0)
    assert enc.encode(_dvl(0.0, 0.3, 0, 0)) is not None
    assert enc.encode(_dvl(0.2, 0.3, 0, 0, lock=False)) is None
    assert enc.encode(_dvl(0.4, 0.3, 0, 0, valid=False)) is None
    back = enc.encode(_dvl(0.6, 0.3, 0, 0))
    assert back is not None and back.time_delta_usec == 600_000  # covers the dropout
    assert back.position_delta[0] == pytest.approx(0.18)
    assert enc.encode(_dvl(0.6, 0.3, 0, 0)) is None  # not later than the previous one
    assert (enc.sent, enc.skipped) == (2, 3)


def test_encoded_deltas_reach_the_autopilot_as_vision_position_delta() -> None:
    pytest.importorskip("pymavlink")
    from fake_autopilot import FakeMavlinkAutopilot

    from hilbench.ardupilot.dvl_mavlink import DvlMavlinkSender

    fake = FakeMavlinkAutopilot()
    sender = DvlMavlinkSender(fake.url("dvl"), DvlDeltaEncoder(rate=5.0))
    try:
        sender.send(_dvl(2.0, 0.5, 0.25, -0.1))
        sender.enabled = False
        sender.send(_dvl(2.2, 0.5, 0.25, -0.1))
        fake.service(2.2)
        (msg,) = fake.deltas
        assert msg.time_delta_usec == 200_000 and msg.confidence == 100.0
        assert msg.position_delta == pytest.approx([0.1, 0.05, -0.02], abs=1e-7)
        assert msg.get_srcComponent() == 197  # MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY
    finally:
        sender.close()
        fake.close()


def test_without_pymavlink_the_error_says_what_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from hilbench.ardupilot.mavlink_link import MissingDependencyError, load_mavutil

    monkeypatch.setitem(sys.modules, "pymavlink", None)
    monkeypatch.setitem(sys.modules, "pymavlink.mavutil", None)
    with pytest.raises(MissingDependencyError, match=r"pip install 'hilbench\[ardusub\]'"):
        load_mavutil()


def test_the_tcp_dvl_link_never_blocks_and_never_cuts_a_message() -> None:
    # a reader that does not read: the writer queues whole messages, then drops whole ones
    import socket
    import time

    from hilbench.ardupilot.dvl_mavlink import _TcpWriter

    server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    server.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)  # small buffers: the
    server.bind(("127.0.0.1", 0))  # queue and the drops are reached at once
    server.listen(1)
    writer = _TcpWriter("127.0.0.1", server.getsockname()[1])
    try:
        deadline = time.monotonic() + 5.0
        while not writer.service():
            assert time.monotonic() < deadline, "no connection"
        peer, _ = server.accept()
        assert writer.sock is not None
        writer.sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 4096)
        message = bytes(range(100))
        wall0 = time.monotonic()
        for _ in range(20_000):  # 2 MB, far beyond the socket buffers and the queue
            writer.write(message)
        assert time.monotonic() - wall0 < 2.0  # no write waited on the reader
        assert writer.dropped > 0
        peer.settimeout(0.2)
        received = bytearray()
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            writer.service()  # the queue goes out as the reader makes room
            try:
                chunk = peer.recv(1 << 20)
            except TimeoutError:
                if not writer._out:
                    break  # the queue is empty and nothing more is in flight
                continue
            received += chunk
        assert len(received) == (20_000 - writer.dropped) * len(message)  # whole messages
        assert received[: 3 * len(message)] == message * 3
        peer.close()
    finally:
        writer.close()
        server.close()
