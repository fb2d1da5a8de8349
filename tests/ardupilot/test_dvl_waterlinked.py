"""hilbench's DVL as a Water Linked DVL (TCP JSON json_v3.1): reports, decoder, server."""

import contextlib
import json
import math
import socket
import time

import pytest

from hilbench.ardupilot.dvl_waterlinked import (
    INVALID_ALTITUDE,
    VelocityReport,
    WaterLinkedEncoder,
    decode_report,
    encode_report,
)
from hilbench.ardupilot.dvl_waterlinked_server import WaterLinkedDvl, WaterLinkedDvlServer
from hilbench.sensors.messages import DvlReading

EPOCH = 1_717_236_000.0  # s, 2024-06-01T10:00:00Z, the bluerov2 suite's utc_epoch
BEAM = math.radians(22.5)  # A50


def _dvl(
    t: float,
    u: float = 0.3,
    v: float = -0.1,
    w: float = 0.05,
    *,
    lock: bool = True,
    valid: bool = True,
    altitudes: tuple[float, float, float, float] = (2.0, 2.2, 1.8, 2.0),
) -> DvlReading:
    uvw = (u, v, w) if lock else (math.nan, math.nan, math.nan)
    alts = altitudes if lock else (0.0, 0.0, 0.0, 0.0)
    return DvlReading("dvl", t, t + 0.05, valid, lock, *uvw, 0.0, 0.0, 0.0, alts, 2.0)


def _encoder() -> WaterLinkedEncoder:
    return WaterLinkedEncoder(utc_epoch=EPOCH, beam_angle=BEAM, velocity_std=0.002, rate=4.0)


# -- the velocity report ---------------------------------------------------------------------
def test_velocity_report_carries_the_reading_in_the_documented_units() -> None:
    enc = _encoder()
    first = enc.velocity_report(_dvl(10.0))
    assert first.time == pytest.approx(250.0)  # ms: no previous report, the nominal 1 / 4 Hz
    second = enc.velocity_report(_dvl(10.3))
    assert second.time == pytest.approx(300.0)  # ms since the previous report
    assert (second.vx, second.vy, second.vz) == (0.3, -0.1, 0.05)  # m/s, the DVL's frame
    assert second.velocity_valid and second.status == 0
    assert second.altitude == pytest.approx(2.0)  # mean of the four along the DVL's z axis
    # Unix time in integer microseconds: measured at t, sent at t + latency (0.05 s)
    assert second.time_of_validity == round((EPOCH + 10.3) * 1e6)
    assert second.time_of_transmission - second.time_of_validity == 50_000
    assert second.fom == 0.002 and second.covariance[1] == (0.0, 4e-6, 0.0)


def test_transducers_report_slant_range_and_the_velocity_along_each_beam() -> None:
    r = _encoder().velocity_report(_dvl(1.0))
    assert [t.id for t in r.transducers] == [0, 1, 2, 3]
    # beam 0 points forward at 22.5 deg from z: distance = altitude / cos 22.5 deg, and the
    # DVL's velocity along it is u sin b + w cos b
    b0 = r.transducers[0]
    assert b0.distance == pytest.approx(2.0 / math.cos(BEAM))
    assert b0.velocity == pytest.approx(0.3 * math.sin(BEAM) + 0.05 * math.cos(BEAM))
    # beam 1 to starboard: v sin b + w cos b
    assert r.transducers[1].velocity == pytest.approx(-0.1 * math.sin(BEAM) + 0.05 * math.cos(BEAM))
    assert all(t.beam_valid for t in r.transducers)


def test_without_bottom_lock_the_report_says_invalid_and_carries_no_nan() -> None:
    r = _encoder().velocity_report(_dvl(1.0, lock=False))
    assert not r.velocity_valid
    assert (r.vx, r.vy, r.vz, r.altitude) == (0.0, 0.0, 0.0, INVALID_ALTITUDE)
    assert not any(t.beam_valid for t in r.transducers)
    assert "NaN" not in encode_report(r).decode()


def test_a_cleared_valid_flag_keeps_the_values_but_is_not_valid() -> None:
    # the invalid_flag fault: data still flowing, flag cleared
    r = _encoder().velocity_report(_dvl(1.0, valid=False))
    assert not r.velocity_valid and r.vx == 0.3 and r.altitude == pytest.approx(2.0)


def test_one_bad_beam_is_left_out_of_the_altitude() -> None:
    r = _encoder().velocity_report(_dvl(1.0, altitudes=(2.0, 0.0, 2.3, 2.0)))
    assert r.velocity_valid and not r.transducers[1].beam_valid
    assert r.altitude == pytest.approx((2.0 + 2.3 + 2.0) / 3)


# -- the wire form and the strict decoder ------------------------------------------------------
def test_encode_then_decode_gives_the_same_report() -> None:
    enc = _encoder()
    for reading in (_dvl(1.0), _dvl(1.25, lock=False), _dvl(1.5, valid=False)):
        report = enc.velocity_report(reading)
        assert decode_report(encode_report(report)) == report
        position = enc.position_report(report, (0.01, -0.02, 1.0), reading.t)
        assert decode_report(encode_report(position)) == position


def test_lines_are_compact_single_line_json_in_the_documented_key_order() -> None:
    line = encode_report(_encoder().velocity_report(_dvl(1.0)))
    assert line.endswith(b"\n") and line.count(b"\n") == 1 and b" " not in line
    keys = list(json.loads(line))
    assert keys == [
        "time", "vx", "vy", "vz", "fom", "covariance", "altitude", "transducers",
        "velocity_valid", "status", "format", "type", "time_of_validity", "time_of_transmission",
    ]  # fmt: skip
    assert json.loads(line)["format"] == "json_v3.1"


def test_the_documentations_example_decodes() -> None:
    # Water Linked's example velocity report (json_v3.1 order), compacted to one line
    example = {
        "time": 106.3935775756836, "vx": -3.713480691658333e-05, "vy": 5.703703573090024e-05,
        "vz": 2.4990416932269e-05, "fom": 0.00016016385052353144,
        "covariance": [[2.4471841442164077e-08, -3.3937477272871774e-09, -1.6659699175747278e-09],
                       [-3.3937477272871774e-09, 1.4654466085062268e-08, 4.0409570134514183e-10],
                       [-1.6659699175747278e-09, 4.0409570134514183e-10, 1.5971971523143225e-09]],
        "altitude": 0.4949815273284912,
        "transducers": [
            {"id": i, "velocity": 0.0001, "distance": 0.5568, "rssi": -30.49, "nsd": -88.73,
             "beam_valid": True} for i in range(4)],
        "velocity_valid": True, "status": 0, "format": "json_v3.1", "type": "velocity",
        "time_of_validity": 1638191471563017, "time_of_transmission": 1638191471752336,
    }  # fmt: skip
    line = json.dumps(example, separators=(",", ":")).encode() + b"\n"
    report = decode_report(line)
    assert isinstance(report, VelocityReport) and report.time_of_validity == 1638191471563017


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda s: s.replace(":", ": ", 1), "not compact"),
        (lambda s: s.replace('"status":0', '"status":false'), "status = False is not a int"),
        (lambda s: s.replace('"velocity_valid":true', '"velocity_valid":1'), "velocity_valid"),
        (lambda s: s.replace('"vx":0.3', '"vx":NaN'), "NaN is not JSON"),
        (lambda s: s.replace('"fom":0.002,', ""), "keys"),
        (lambda s: s.replace('"vx":0.3', '"vx":0.3,"vx":0.3'), "duplicate"),
        (lambda s: s.replace("json_v3.1", "json_v2"), "format 'json_v2'"),
        (lambda s: s.replace('"type":"velocity"', '"type":"sonar"'), "unknown report type"),
        (lambda s: s.replace('{"id":1', '{"id":5'), "transducer 1 has id 5"),
        (lambda s: s + s, "one line"),
    ],
)
def test_the_decoder_refuses_what_the_protocol_does_not_allow(edit, message: str) -> None:
    line = encode_report(_encoder().velocity_report(_dvl(1.0))).decode()
    with pytest.raises(ValueError, match=message):
        decode_report(edit(line).encode())


# -- dead reckoning ---------------------------------------------------------------------------
def test_dead_reckoning_integrates_in_the_frame_of_the_start_heading() -> None:
    enc = _encoder()
    heading = math.radians(90.0)  # the vehicle points east all along
    for k in range(1, 11):  # 10 reports 0.25 s apart at 0.5 m/s forward
        t = 0.25 * k
        report = enc.velocity_report(_dvl(t, 0.5, 0.0, 0.0))
        position = enc.position_report(report, (0.0, 0.0, heading), t)
    # the first report covers the nominal 0.25 s too: x = 0.5 m/s * 10 * 0.25 s, in the
    # frame of the DVL's axes at the start (x = forward then), whatever the compass says
    assert position.x == pytest.approx(1.25) and abs(position.y) < 1e-12
    assert position.yaw == pytest.approx(0.0) and position.ts == pytest.approx(EPOCH + 2.5)
    # std: random walk of fom * dt: sqrt(10) * 0.002 * 0.25
    assert position.std == pytest.approx(math.sqrt(10) * 0.002 * 0.25)
    # turned 30 deg to starboard, then 1 m/s forward for 0.5 s: +0.5 m along 30 deg
    report = enc.velocity_report(_dvl(3.0, 1.0, 0.0, 0.0))
    position = enc.position_report(report, (0.0, 0.0, heading + math.radians(30)), 3.0)
    assert position.yaw == pytest.approx(30.0)  # degrees
    assert position.x == pytest.approx(1.25 + 0.5 * math.cos(math.radians(30)))
    assert position.y == pytest.approx(0.5 * math.sin(math.radians(30)))
    enc.reset_dead_reckoning()
    later = enc.position_report(enc.velocity_report(_dvl(3.25)), (0.0, 0.0, 0.0), 3.25)
    assert later.x == pytest.approx(0.3 * 0.25) and later.yaw == 0.0


def test_dead_reckoning_holds_still_on_an_invalid_report_and_says_so() -> None:
    enc = _encoder()
    enc.position_report(enc.velocity_report(_dvl(0.25, 0.4, 0.0, 0.0)), (0, 0, 0), 0.25)
    held = enc.position_report(enc.velocity_report(_dvl(0.5, lock=False)), (0, 0, 0), 0.5)
    assert held.x == pytest.approx(0.1) and held.status == 1


# -- the TCP server -------------------------------------------------------------------------
def _connect(server: WaterLinkedDvlServer) -> socket.socket:
    client = socket.create_connection(server.address, timeout=2.0)
    deadline = time.monotonic() + 2.0
    while not server.clients and time.monotonic() < deadline:
        server.service()
    return client


def _read_lines(
    client: socket.socket, server: WaterLinkedDvlServer, n: int, timeout: float = 3.0
) -> list[bytes]:
    buf = b""
    deadline = time.monotonic() + timeout
    client.settimeout(0.05)
    while buf.count(b"\n") < n and time.monotonic() < deadline:
        server.service()
        with contextlib.suppress(TimeoutError):
            buf += client.recv(65536)
    return buf.splitlines(keepends=True)


def test_a_client_reads_a_velocity_and_a_position_report_per_reading() -> None:
    server = WaterLinkedDvlServer(("127.0.0.1", 0))
    dvl = WaterLinkedDvl(_encoder(), server)
    assert server.address[0] == "127.0.0.1"
    client = _connect(server)
    try:
        for k in range(3):
            dvl.send(_dvl(0.25 * k))
        lines = _read_lines(client, server, 6)
        reports = [decode_report(line) for line in lines]
        assert [r.type for r in reports] == ["velocity", "position_local"] * 3
        dvl.enabled = False  # the cable cut: nothing more
        dvl.send(_dvl(1.0))
        assert _read_lines(client, server, 1, timeout=0.3) == []
    finally:
        client.close()
        dvl.close()


def test_commands_are_answered_as_the_unit_does() -> None:
    server = WaterLinkedDvlServer(("127.0.0.1", 0))
    dvl = WaterLinkedDvl(_encoder(), server)
    client = _connect(server)
    try:
        dvl.send(_dvl(0.25, 0.4, 0.0, 0.0))
        _read_lines(client, server, 2)
        client.sendall(b'{"command":"get_config"}\n{"command":"reset_dead_reckoning"}\n')
        client.sendall(b'{"command":"calibrate_gyro"}\nnot json\n')
        replies = [json.loads(line) for line in _read_lines(client, server, 4)]
        assert [r["response_to"] for r in replies] == [
            "get_config", "reset_dead_reckoning", "calibrate_gyro", ""
        ]  # fmt: skip
        assert [r["success"] for r in replies] == [True, True, False, False]
        assert replies[0]["result"]["speed_of_sound"] == 1475.0
        assert all(r["type"] == "response" and r["format"] == "json_v3.1" for r in replies)
        dvl.send(_dvl(0.5, 0.4, 0.0, 0.0))  # after the reset: 0.4 m/s x 0.25 s from zero
        position = decode_report(_read_lines(client, server, 2)[1])
        assert position.x == pytest.approx(0.1)  # type: ignore[union-attr]
    finally:
        client.close()
        dvl.close()


def test_a_client_that_never_reads_is_disconnected_and_memory_stays_bounded() -> None:
    server = WaterLinkedDvlServer(("127.0.0.1", 0), max_pending=16 * 1024)
    dvl = WaterLinkedDvl(_encoder(), server)
    client = _connect(server)
    client.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    reader = _connect(server)  # a second client that keeps up
    try:
        got = 0
        for k in range(20_000):  # ~20 MB offered: far beyond any socket buffer
            dvl.send(_dvl(0.25 * k))
            for c in server.clients:
                assert len(c.out) <= server.max_pending + 2 * 1024  # one pair of lines over
            if not any(c for c in server.clients if c.sock.getpeername() == client.getsockname()):
                break
            if k % 16 == 0:
                reader.settimeout(0.0)
                try:
                    while True:
                        got += len(reader.recv(1 << 20))
                except BlockingIOError:
                    pass
        assert server.dropped == 1 and len(server.clients) == 1  # the reader stays
        assert got > 0
    finally:
        client.close()
        reader.close()
        dvl.close()


def test_connections_beyond_the_limit_are_refused_and_a_long_line_disconnects() -> None:
    server = WaterLinkedDvlServer(("127.0.0.1", 0), max_clients=1)
    first = _connect(server)
    second = socket.create_connection(server.address, timeout=2.0)
    try:
        server.service()
        assert server.refused == 1 and len(server.clients) == 1
        first.sendall(b"x" * 5000)  # no newline within MAX_LINE
        deadline = time.monotonic() + 2.0
        while server.clients and time.monotonic() < deadline:
            server.service()
        assert server.dropped == 1 and not server.clients
    finally:
        first.close()
        second.close()
        server.close()


def test_a_port_in_use_is_a_clear_error_naming_it() -> None:
    from hilbench.ardupilot.system import ArduSubConfig, ArduSubInTheLoop, WaterLinkedConfig

    taken = WaterLinkedDvlServer(("127.0.0.1", 0))
    config = ArduSubConfig(mavlink_url=None, waterlinked=WaterLinkedConfig(bind=taken.address))
    sut = ArduSubInTheLoop(config, physics=_NoPhysics())  # type: ignore[arg-type]
    try:
        with pytest.raises(
            OSError, match=f"cannot serve the Water Linked DVL on 127.0.0.1:{taken.address[1]}"
        ):
            sut.start()
    finally:
        sut.close()
        taken.close()


class _NoPhysics:
    """Stands in for the JSON driver: start() fails before it is asked for a frame."""

    def receive(self, timeout: float) -> None:
        raise AssertionError("not reached")

    def close(self) -> None:
        pass


def test_a_driver_as_blueos_gives_ardusub_what_the_mavlink_path_sends() -> None:
    # BlueOS's DVL extension: dt = time / 1000, position_delta = v dt, confidence
    # 100 (1 - min(fom, 0.4) / 0.4), invalid reports ignored; EKF3 takes position_delta /
    # time_delta as the velocity, and that must agree with the bench's MAVLink encoder for
    # the same readings (DVL mounted level, so no rotation into BODY). The intervals differ
    # after an invalid reading: `time` counts from it, the MAVLink encoder from its last sent
    from hilbench.ardupilot.dvl_mavlink import DvlDeltaEncoder

    wl, mav = _encoder(), DvlDeltaEncoder(rate=4.0)
    readings = [_dvl(0.25 * k, 0.1 * k, -0.05, 0.02) for k in range(1, 6)]
    readings.insert(3, _dvl(0.85, lock=False))
    forwarded = []
    for reading in readings:
        r = decode_report(encode_report(wl.velocity_report(reading)))
        assert isinstance(r, VelocityReport)
        expected = mav.encode(reading)
        if not r.velocity_valid:
            assert expected is None  # neither path gives ArduSub an invalid reading
            continue
        dt = r.time / 1000.0
        forwarded.append(((r.vx * dt, r.vy * dt, r.vz * dt), round(dt * 1e6)))
        assert expected is not None
        velocity = [d / dt for d in forwarded[-1][0]]
        mav_velocity = [d / (expected.time_delta_usec * 1e-6) for d in expected.position_delta]
        assert velocity == pytest.approx(mav_velocity, abs=1e-9)
        after_invalid = reading.t == 1.0
        assert (forwarded[-1][1] == expected.time_delta_usec) != after_invalid
        assert forwarded[-1][1] == (150_000 if after_invalid else 250_000)
        confidence = 100.0 * (1.0 - min(r.fom, 0.4) / 0.4)
        assert confidence == pytest.approx(99.5)  # fom 2 mm/s
    assert len(forwarded) == 5
