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
from hilbench.protocol import frame_fastpath
from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.measurement_frames import (
    decode_measurement,
    decode_measurement_by_field,
    encode_measurement,
    encode_measurement_by_field,
)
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
    except (ProtocolError, ValueError, TypeError) as exc:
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
    for m in run_measurements:
        if type(m) in fast:
            encode, decode = fast[type(m)]
            payload = encode(m)
            assert payload is not None and decode(payload) is not None, m


nan, inf = math.nan, math.inf
IMU = ImuReading("imu", 2.0, 2.01, True, 1.0, 3, 1.0, 0.01, -0.02, 0.001, -0.002, 0.003)
DVL = DvlReading(
    "dvl", 3.0, 3.2, True, True, 0.1, -0.05, 0.0, 0.2, 0.1, -0.01, (30.0, 30.1, 30.2, 30.3), 30.1
)
DEPTH = DepthReading("pressure", 1.0, 1.05, True, 1_123_456.7, 100.123)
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
    ImuReading("imu", 2.0, 2.01, True, 1.0, None, 1.0, 0, 0, 0, 0, 0),  # type: ignore[arg-type]
    ImuReading("imu", 2.0, 2.01, True, 1.0, True, 1.0, 0, 0, 0, 0, 0),
    ImuReading("bad name", 2.0, 2.01, True, 1.0, 0, 1.0, 0, 0, 0, 0, 0),
    ImuReading("x-0.00", 2.0, 2.01, False, 1.0, 0, 1.0, -0.0, 0, 0, 0, 0),
    DepthReading("pressure", -1e-9, -0.0, False, -0.04, -0.0004),
    DepthReading("pressure", 1.0, 1.05, True, inf, 100.0),
    DepthReading("pressure", 1.0, 1.05, True, 1e5, nan),
    DepthReading("p" * 33, 1.0, 1.05, True, 1e5, 1.0),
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
NAMES = st.one_of(st.sampled_from(["imu", "dvl", "pressure"]), st.text(max_size=34))
MESSAGES = st.one_of(
    st.builds(ImuReading, NAMES, NUMBERS, NUMBERS, st.booleans(), NUMBERS, st.integers(-99, 99),
              st.floats(0.0, 2 * math.pi), NUMBERS, NUMBERS, NUMBERS, NUMBERS, NUMBERS),
    st.builds(DvlReading, NAMES, NUMBERS, NUMBERS, st.booleans(), st.booleans(), NUMBERS,
              NUMBERS, NUMBERS, NUMBERS, NUMBERS, NUMBERS, st.tuples(*[NUMBERS] * 4), NUMBERS),
    st.builds(DepthReading, NAMES, NUMBERS, NUMBERS, st.booleans(), NUMBERS, NUMBERS),
)  # fmt: skip


@settings(max_examples=300, deadline=None)
@given(m=MESSAGES)
def test_generated_messages_encode_and_decode_as_the_readable_codecs(m):
    _assert_same_codecs(m)


# Bytes a frame's fields are made of, and the ones that break it.
ALPHABET = st.sampled_from(list(b"0123456789.,;-+*$#!TNAHEDimuvlprs\r\n e\x00\xff"))


@settings(max_examples=400, deadline=None)
@given(
    frame=st.sampled_from([IMU, DVL, DEPTH]),
    edits=st.lists(st.tuples(st.integers(0, 200), st.integers(0, 2), ALPHABET), max_size=3),
)
def test_damaged_frames_are_rejected_as_the_readable_decoder_does(frame, edits):
    """Replace, insert or delete a few bytes: both decoders accept the result with the same
    values, or reject it with the same message."""
    data = bytearray(encode_measurement_by_field(frame))
    for index, action, byte in edits:
        i = index % (len(data) + 1)
        if action == 0 and i < len(data):
            data[i] = byte
        elif action == 1:
            data.insert(i, byte)
        elif i < len(data):
            del data[i]
    payload = bytes(data)
    assert _outcome(decode_measurement, payload) == _outcome(decode_measurement_by_field, payload)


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
