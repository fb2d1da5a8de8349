"""The fast paths of the measurement frames give what the readable per-field codecs give.

encode_measurement and decode_measurement take shortcuts for the common case (one template,
one regex per frame: frame_fastpath); encode_measurement_by_field and
decode_measurement_by_field are the readable codecs, field by field. For every input the
two must agree: the same bytes out, the same values back, or the same ProtocolError (class
and message) for the same malformed frame.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hilbench.control.reference import ReferenceDP
from hilbench.protocol import fix_fastpath, frame_fastpath
from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.measurement_frames import (
    decode_measurement,
    decode_measurement_by_field,
    encode_measurement,
    encode_measurement_by_field,
)
from hilbench.protocol.nmea import nmea_checksum
from hilbench.scenario.loader import load_testcases
from hilbench.sensors.messages import (
    AnyMeasurement,
    DepthReading,
    DvlReading,
    GpsFix,
    HipapFix,
    ImuReading,
)
from hilbench.sim.build import build_simulation

EPOCH = 1397210400.0  # 2014-04-11T10:00:00Z, the sensor suite's default utc_epoch

# the station-keeping case of benchmarks/lockstep_tcp.py, whose frames the fast path is for
CASE = """\
id: codec-identity
title: Station keeping, the lockstep benchmark's case
category: integration
vessel: minerva-kirkeby-master
environment:
  current: {model: constant, speed: 0.3, direction: 45}
  seabed: {depth: 130}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 20 s
seed: 1
events:
  - name: dp_on
    at: 0
    command:
      mode: dp
      setpoint: {north: 0, east: 0, depth: 100, heading: 0}
criteria:
  - name: depth
    expect: rms(truth.down - cmd.setpoint.depth) < 1 m
"""


@pytest.fixture(scope="module")
def run_measurements(tmp_path_factory: pytest.TempPathFactory) -> list[AnyMeasurement]:
    """Every measurement the reference DP receives in 20 s of the benchmark case."""
    path = Path(tmp_path_factory.mktemp("case")) / "codec-identity.yaml"
    path.write_text(CASE)
    (case,) = load_testcases(path)
    sim = build_simulation(case, seed=1).simulation
    seen: list[AnyMeasurement] = []
    step = ReferenceDP.step

    def recording_step(self, inp, *args, **kwargs):  # type: ignore[no-untyped-def]
        seen.extend(inp.measurements)
        return step(self, inp, *args, **kwargs)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(ReferenceDP, "step", recording_step)
        result = sim.run()
    assert result.error is None
    return seen


def _outcome(call, *args) -> tuple[str, object]:  # type: ignore[no-untyped-def]
    """What a codec gives: ("ok", repr of the value) or (exception class, its message).

    repr compares NaN with NaN and tells -0.0 from 0.0, as the wire must."""
    try:
        return "ok", repr(call(*args))
    except (ProtocolError, ValueError, TypeError, ArithmeticError) as exc:
        return type(exc).__name__, str(exc)


def _assert_same_codecs(m: AnyMeasurement) -> None:
    for epoch in (0.0, EPOCH):
        encoded = _outcome(encode_measurement, m, epoch)
        assert encoded == _outcome(encode_measurement_by_field, m, epoch), m
        if encoded[0] == "ok":
            payload = encode_measurement_by_field(m, epoch)
            assert _outcome(decode_measurement, payload, epoch) == _outcome(
                decode_measurement_by_field, payload, epoch
            )


def test_the_benchmark_run_encodes_and_decodes_as_the_readable_codecs(run_measurements):
    kinds = {type(m) for m in run_measurements}
    assert kinds == {GpsFix, HipapFix, DepthReading, ImuReading, DvlReading}
    for m in run_measurements:
        _assert_same_codecs(m)


def test_the_benchmark_frequent_frames_take_the_fast_path(run_measurements):
    """Else the identity above would hold trivially (and the link would be slow)."""
    fast = {
        ImuReading: (frame_fastpath.encode_imu, frame_fastpath.decode_imu),
        DvlReading: (frame_fastpath.encode_dvl, frame_fastpath.decode_dvl),
        DepthReading: (frame_fastpath.encode_pressure, frame_fastpath.decode_pressure),
    }
    fixes = {
        GpsFix: (fix_fastpath.encode_gps, fix_fastpath.decode_gps),
        HipapFix: (fix_fastpath.encode_hipap, fix_fastpath.decode_hipap),
    }
    for m in run_measurements:
        if type(m) in fast:
            encode, decode = fast[type(m)]
            payload = encode(m)
            assert payload is not None and decode(payload) is not None, m
        else:
            encode_fix, decode_fix = fixes[type(m)]
            payload = encode_fix(m, EPOCH)
            assert payload is not None and decode_fix(payload, EPOCH) is not None, m


nan, inf = math.nan, math.inf
IMU = ImuReading("imu", 2.0, 2.01, True, 1.0, 3, 1.0, 0.01, -0.02, 0.001, -0.002, 0.003)
DVL = DvlReading(
    "dvl", 3.0, 3.2, True, True, 0.1, -0.05, 0.0, 0.2, 0.1, -0.01, (30.0, 30.1, 30.2, 30.3), 30.1
)
DEPTH = DepthReading("pressure", 1.0, 1.05, True, 1_123_456.7, 100.123)
LAT, LON = math.radians(63.44), math.radians(10.38)
GPS = GpsFix("gps", 12.5, 12.6, True, LAT, LON, 11.2, -3.4, 2.15, 2, 9, 0.8, 3600.25)
HIPAP = HipapFix("hipap", 13, 13.4, False, "B01", 5.5, -2.25, 4, 3.75, 101.5, 60.1, -7.2, 0.45, 0)
EDGES: list[AnyMeasurement] = [
    # a DVL without bottom lock: NaN bottom velocities and altitudes become empty fields
    DvlReading("dvl", 3.0, 3.2, True, False, nan, nan, nan, 0.2, 0.1, -0.01, (nan,) * 4, nan),
    DvlReading("dvl", 3.0, 3.2, True, True, -0.0, -1e-9, -0.00004, 0.00005, -0.00005, 0, (0,) * 4),
    DvlReading("dvl", 3.0, 3.2, True, True, 1e15, -1e15, 0, 0, 0, inf, (1, 2, 3, 4), 5),
    DvlReading("dvl", 3.0, 3.2, True, True, 1e308, 1e308, 0, 0, 0, 0, (1, 2, 3, 4), 5),
    DvlReading("dvl", 3.0, 3.2, True, True, 0, 0, 0, 0, 0, 0, (1, 2, 3), 5),  # type: ignore[arg-type]
    # heading just under 360 degrees rounds to 360.000: the wire says 0.000
    ImuReading(
        "imu", 2.0, 2.01, True, math.radians(359.9999), 0, math.radians(359.99999), 0, 0, 0, 0, 0
    ),
    ImuReading("imu", 2.0, 2.01, True, -1e-12, 0, 0.0, -0.0, -1e-9, 1e-9, -0.0, -1e-7),
    ImuReading("imu", 2.0, 2.01, True, 1.0, -5, 2 * math.pi, 0, 0, 0, 0, 0),
    ImuReading("imu", 2.0, 2.01, True, 1.0, 0, 7.0, 0, 0, 0, 0, 0),  # phi_C outside [0, 360]
    ImuReading("imu", 2.0, 2.01, True, 1.0, 0, -0.1, 0, 0, 0, 0, 0),
    ImuReading("imu", 2.0, 2.01, True, 1e307, 0, 1.0, 0, 0, 0, 0, 0),  # degrees overflow
    ImuReading("imu", 2.0, 2.01, True, nan, 0, 1.0, nan, 0, 0, 0, inf),
    ImuReading("imu", nan, 2.01, True, 1.0, 0, 1.0, 0, 0, 0, 0, 10**400),  # t is named first
    ImuReading("imu", 2.0, 2.01, True, 1.0, 0, 1.0, 0, 0, 0, 0, 10**400),
    ImuReading("imu", 2.0, 2.01, True, 1.0, None, 1.0, 0, 0, 0, 0, 0),  # type: ignore[arg-type]
    ImuReading("imu", 2.0, 2.01, True, 1.0, True, 1.0, 0, 0, 0, 0, 0),
    ImuReading("bad name", 2.0, 2.01, True, 1.0, 0, 1.0, 0, 0, 0, 0, 0),
    ImuReading("x-0.00", 2.0, 2.01, False, 1.0, 0, 1.0, -0.0, 0, 0, 0, 0),
    DepthReading("pressure", -1e-9, -0.0, False, -0.04, -0.0004),
    DepthReading("pressure", 1.0, 1.05, True, inf, 100.0),
    DepthReading("pressure", 1.0, 1.05, True, 1e5, nan),
    DepthReading("p" * 33, 1.0, 1.05, True, 1e5, 1.0),
    GpsFix("gps", 1.0, 1.1, False, nan, nan, nan, nan, nan, 0, 0, nan, 0.0),  # no fix
    GpsFix("gps", 1.0, 1.1, True, -LAT, -LON, -0.0, -1e-9, -1e-12, 9, 99, -0.001, 86399.9996),
    GpsFix("gps", 1.0, 1.1, True, math.pi / 2, math.pi, 0, 0, 2 * math.pi - 1e-9, 1, 0, 0, 5),
    GpsFix("gps", 1.0, 1.1, True, math.radians(90.0001), LON, 0, 0, 1, 1, 5, 1, 5),
    GpsFix("gps", 1.0, 1.1, True, math.radians(59.9999999999 / 60), LON, 0, 0, 1, 1, 5, 1, 5),
    GpsFix("gps", 1.0, 1.1, True, LAT, LON, 0, 0, 1, 10, 5, 1, 5),  # fix quality 10
    GpsFix("gps", 1.0, 1.1, True, LAT, LON, 0, 0, 1, 1, 100, 1, 5),  # 100 satellites
    GpsFix("gps", 1.0, 1.1, True, LAT, LON, 0, 0, 1, True, 5, 1, 5),
    GpsFix("gps", 1.0, 1.1, True, LAT, LON, 0, 0, 1, 1.0, 5, 1, 5),  # type: ignore[arg-type]
    GpsFix("gps", 1.0, 1.1, True, LAT, LON, 0, 0, 1, 1, 5, 1, -5.0),  # before 1970
    GpsFix("gps", 1.0, 1.1, True, LAT, LON, 0, 0, 1, 1, 5, 1, 253402300799.9996),
    GpsFix("gps", 1.0, 1.1, True, LAT, LON, 0, 0, 1, 1, 5, 1, 253402299000.0),
    GpsFix("gps", 1.0, 1.1, True, LAT, LON, 0, 0, 1e307, 1, 5, 1, 5),
    HipapFix("hipap", 1.0, 1.4, False, "B01", nan, nan, nan, nan, nan, nan, nan, nan, 0.0),
    HipapFix("hipap", 1, 1.4, True, "M170", -0.0, -4e-4, 5e-4, -5e-4, 0, -0.0, 1e9, 0, 86399.9996),
    HipapFix("hipap", 1, 1.4, True, "B1", 1, 2, 3, 4, 100, 5, 6, 0.3, 3600.25),
    HipapFix("hipap", 1, 1.4, True, 7, 1, 2, 3, 4, 100, 5, 6, 0.3, 3600.25),  # type: ignore[arg-type]
    HipapFix("hipap", 1, 1.4, True, "B01", 1, 2, 3, 4, 100, 5, 6, inf, 3600.25),
    HipapFix("hipap", 1, 1.4, True, "B01", 1, 2, 3, 4, 100, 5, 6, 0.3, 1e12),
]


@pytest.mark.parametrize("m", EDGES, ids=range(len(EDGES)))
def test_edge_cases_encode_and_decode_as_the_readable_codecs(m):
    _assert_same_codecs(m)


NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1.0, 1.0),
    st.floats(-1e-3, 1e-3),
    st.sampled_from([0.0, -0.0, 0.00005, -0.00005, 0.0005, -0.0005, 2 * math.pi - 1e-9]),
    st.integers(-(10**6), 10**6),
)
UTC = st.one_of(NUMBERS, st.floats(0.0, 4e9), st.floats(0.0, 86400.0))
TRANSPONDERS = st.one_of(st.sampled_from(["B01", "M170"]), st.text(max_size=5))
NAMES = st.one_of(st.sampled_from(["imu", "dvl", "pressure"]), st.text(max_size=34))
MESSAGES = st.one_of(
    st.builds(ImuReading, NAMES, NUMBERS, NUMBERS, st.booleans(), NUMBERS, st.integers(-99, 99),
              st.floats(0.0, 2 * math.pi), NUMBERS, NUMBERS, NUMBERS, NUMBERS, NUMBERS),
    st.builds(DvlReading, NAMES, NUMBERS, NUMBERS, st.booleans(), st.booleans(), NUMBERS,
              NUMBERS, NUMBERS, NUMBERS, NUMBERS, NUMBERS, st.tuples(*[NUMBERS] * 4), NUMBERS),
    st.builds(DepthReading, NAMES, NUMBERS, NUMBERS, st.booleans(), NUMBERS, NUMBERS),
    st.builds(GpsFix, NAMES, NUMBERS, NUMBERS, st.booleans(), NUMBERS, NUMBERS, NUMBERS,
              NUMBERS, NUMBERS, st.integers(-1, 11), st.integers(-1, 101), NUMBERS, UTC),
    st.builds(HipapFix, NAMES, NUMBERS, NUMBERS, st.booleans(), TRANSPONDERS, NUMBERS,
              NUMBERS, NUMBERS, NUMBERS, NUMBERS, NUMBERS, NUMBERS, NUMBERS, UTC),
)  # fmt: skip


@settings(max_examples=300, deadline=None)
@given(m=MESSAGES)
def test_generated_messages_encode_and_decode_as_the_readable_codecs(m):
    _assert_same_codecs(m)


# Bytes a frame's fields are made of, and the ones that break it.
ALPHABET = st.sampled_from(list(b"0123456789.,;-+*$#!TNAHEDimuvlprs\r\n e\x00\xff"))


@settings(max_examples=400, deadline=None)
@given(
    frame=st.sampled_from([IMU, DVL, DEPTH, GPS, HIPAP]),
    edits=st.lists(st.tuples(st.integers(0, 400), st.integers(0, 2), ALPHABET), max_size=3),
)
def test_damaged_frames_are_rejected_as_the_readable_decoder_does(frame, edits):
    """Replace, insert or delete a few bytes: both decoders accept the result with the same
    values, or reject it with the same message."""
    data = bytearray(encode_measurement_by_field(frame, EPOCH))
    for index, action, byte in edits:
        i = index % (len(data) + 1)
        if action == 0 and i < len(data):
            data[i] = byte
        elif action == 1:
            data.insert(i, byte)
        elif i < len(data):
            del data[i]
    payload = bytes(data)
    fast, readable = decode_measurement, decode_measurement_by_field
    assert _outcome(fast, payload, EPOCH) == _outcome(readable, payload, EPOCH)


@pytest.mark.parametrize(
    "payload",
    [
        b"#imu,imu,1,1,1\r\n,,0,10.5,1,1,1,1,1\r\n$HEHDT,10.500,T*00\r\n",  # bad checksum
        b"#imu,imu,1,1,1\r\n,,0,361,1,1,1,1,1\r\n$HEHDT,10.500,T*1B\r\n",  # phi_C > 360
        b"#imu,imu,1,1,1\r\n,,0,10.5,1,1,1,1,1\r\n$HEHDT,360.0,T*2A\r\n",  # heading 360
        b"#imu,imu,.5,1,1\r\n,,0,10.5,1,1,1,1,1\r\n$HEHDT,10.500,T*1B\r\n",  # ".5": readable
        b"#dvl,dvl,1,1,1,2\r\n!init;;;;1;1;1;1;1;1;1;1;1;1;;;\r\n,1,,,,,,,\r\n",  # lock 2
        b"#pressure,p,1,1,1,1e5\r\n1.0,,,,,,,,\r\n",  # exponent
        b"#pressure,p,1,1,1,100\r\n1.0,,,,,,,,\r\n",
        b"#pressure,p,1,1,1," + b"1" * 33 + b"\r\n1.0,,,,,,,,\r\n",  # longer than 32
    ],
)
def test_frames_at_the_edge_of_the_fast_path(payload):
    assert _outcome(decode_measurement, payload) == _outcome(decode_measurement_by_field, payload)


def _edited(frame: AnyMeasurement, line: int, old: str, new: str) -> bytes:
    """A frame with `old` replaced by `new` in one of its lines; a sentence's checksum made
    right again, so that it is the field, not the framing, that the decoders judge."""
    lines = encode_measurement_by_field(frame, EPOCH).decode().split("\r\n")
    assert old in lines[line]
    text = lines[line].replace(old, new, 1)
    if text.startswith("$"):
        body = text[1 : text.index("*")]
        text = f"${body}*{nmea_checksum(body):02X}"
    return "\r\n".join([*lines[:line], text, *lines[line + 1 :]]).encode()


@pytest.mark.parametrize(
    "payload",
    [
        _edited(GPS, 4, ";123.186", ";360.000"),  # Navipac psi_s must be below 360
        _edited(GPS, 4, ";123.186", ";359.999"),
        _edited(GPS, 2, "GPZDA,110000.250", "GPZDA,110000.252"),  # ZDA and GGA disagree
        _edited(GPS, 2, "GPZDA,110000.250", "GPZDA,110000.251"),
        _edited(GPS, 2, ",11,04,2014,", ",31,04,2014,"),  # no such date
        _edited(GPS, 1, ",6326.400000,N,", ",6360.000000,N,"),  # 60 minutes
        _edited(GPS, 1, ",01022.800000,E,", ",18100.000000,E,"),  # beyond 180 degrees
        _edited(GPS, 1, "GPGGA,110000.250", "GPGGA,240000.250"),  # no time of day
        _edited(GPS, 3, "HEHDT,123.186", "HEHDT,360.000"),
        _edited(HIPAP, 1, "PSIMSSB,100000.000", "PSIMSSB,100060.000"),  # 60 seconds
        _edited(HIPAP, 2, "PSIMSSB,100000.000", "PSIMSSB,250000.000"),
        _edited(HIPAP, 2, ",B01,", ",B02,"),  # the first sentence's transponder is the fix's
        _edited(HIPAP, 3, ",11,04,2014,", ",11,13,2014,"),
        _edited(HIPAP, 1, ",C,H,", ",C,N,"),
    ],
)
def test_fix_frames_at_the_edge_of_the_fast_path(payload):
    fast, readable = decode_measurement, decode_measurement_by_field
    assert _outcome(fast, payload, EPOCH) == _outcome(readable, payload, EPOCH)
