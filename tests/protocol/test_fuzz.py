"""Every decoder raises ProtocolError, and only ProtocolError, on arbitrary bytes."""

from __future__ import annotations

import contextlib
from collections.abc import Callable

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.framing import FrameDecoder, LineDecoder
from hilbench.protocol.measurement_frames import decode_measurement, encode_measurement
from hilbench.protocol.navipac import decode_navipac
from hilbench.protocol.nmea import decode_gga, decode_hdt, decode_rmc, decode_zda, nmea_checksum
from hilbench.protocol.psimssb import decode_psimssb
from hilbench.protocol.rov_string import decode_rov_string
from hilbench.protocol.telegram import decode_telegram
from hilbench.sensors.messages import DepthReading

DECODERS: list[Callable[[bytes], object]] = [
    decode_gga,
    decode_rmc,
    decode_zda,
    decode_hdt,
    decode_psimssb,
    decode_navipac,
    decode_rov_string,
    decode_telegram,
    decode_measurement,
]
FAST = settings(max_examples=100, deadline=None)


def _survives(decode: Callable[[bytes], object], data: bytes) -> None:
    with contextlib.suppress(ProtocolError):
        decode(data)


@pytest.mark.parametrize("decode", DECODERS, ids=lambda d: d.__name__)
@FAST
@given(data=st.binary(max_size=120))
def test_random_bytes(decode, data):
    _survives(decode, data)


# Sentences that pass the checksum exercise the field parsers, not only the framing.
ALPHABET = st.sampled_from(list("0123456789.,-+;ABCDEFGHNSTVWXYZ!init$*e "))


@pytest.mark.parametrize("address", ["GPGGA", "GPRMC", "GPZDA", "HEHDT", "PSIMSSB"])
@FAST
@given(body=st.text(ALPHABET, max_size=90))
def test_checksummed_nonsense(address, body):
    text = f"{address},{body}"
    sentence = f"${text}*{nmea_checksum(text):02X}\r\n".encode()
    decode = {"GPGGA": decode_gga, "GPRMC": decode_rmc, "GPZDA": decode_zda}.get(
        address, decode_hdt if address == "HEHDT" else decode_psimssb
    )
    _survives(decode, sentence)


@FAST
@given(data=st.binary(max_size=300), cut=st.integers(0, 300))
def test_frame_and_line_decoders(data, cut):
    for decoder in (FrameDecoder(max_frame=256), LineDecoder(max_line=256)):
        with contextlib.suppress(ProtocolError):
            decoder.feed(data[:cut])
            decoder.feed(data[cut:])


@FAST
@given(index=st.integers(0, 60), value=st.integers(1, 255))
def test_corrupted_measurement_frame(index, value):
    good = bytearray(encode_measurement(DepthReading("pressure", 1.0, 1.0, True, 2e5, 9.9)))
    good[index % len(good)] ^= value
    _survives(decode_measurement, bytes(good))


JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=8),
    lambda children: (
        st.lists(children, max_size=6) | st.dictionaries(st.text(max_size=8), children, max_size=6)
    ),
    max_leaves=8,
)
KEYS = [
    "vessel",
    "thrusters",
    "sensors",
    "control_period",
    "origin_latitude",
    "origin_longitude",
    "parameters",
    "mode",
    "eta_hat",
    "nu_hat",
    "alarms",
    "signals",
    "kind",
    "payload",
    "M_RB",
    "name",
]


@settings(max_examples=40, deadline=None)
@given(d=st.dictionaries(st.sampled_from(KEYS), JSON, max_size=12))
def test_operator_messages_from_arbitrary_json(d):
    from hilbench.protocol.operator import command_from_json, config_from_json, status_from_json

    for decode in (config_from_json, status_from_json, lambda x: command_from_json(x, "c")):
        with contextlib.suppress(ProtocolError):
            decode(d)
