"""Each sensor message survives the wire to within its format's documented round-off."""

from __future__ import annotations

import math

import pytest

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.measurement_frames import decode_measurement, encode_measurement
from hilbench.sensors.messages import DepthReading, DvlReading, GpsFix, HipapFix, ImuReading

UTC = 1398297600.0 + 8 * 3600 + 30 * 60 + 15.25  # 2014-04-24 08:30:15.25

GPS = GpsFix(
    "gps",
    12.5,
    12.6,
    True,
    math.radians(63.44),
    math.radians(10.38),
    11.2,
    -3.4,
    math.radians(123.4),
    2,
    9,
    0.8,
    UTC,
)
HIPAP = HipapFix(
    "hipap", 13.0, 13.4, False, "B01", 5.5, -2.25, 4.0, 3.75, 101.5, 60.1, -7.2, 0.45, UTC + 0.5
)
DEPTH = DepthReading("pressure", 1.0, 1.05, True, 1_123_456.7, 100.123)
IMU = ImuReading(
    "imu",
    2.0,
    2.01,
    True,
    math.radians(350.0),
    3,
    math.radians(350.0),
    math.radians(1.5),
    -math.radians(2.5),
    0.01,
    -0.02,
    0.03,
)
DVL = DvlReading(
    "dvl",
    3.0,
    3.2,
    True,
    False,
    0.1234,
    -0.05,
    0.0,
    0.2,
    0.1,
    -0.01,
    (10.0, 10.5, 11.0, 11.5),
    10.7,
)

# Round-off the formats fix: m to 1 mm (3 decimals), m/s to 0.1 mm/s, degrees to 1e-4 or
# 1e-3, latitude to 1e-6 minute = 1e-6/60 degrees, time of day to 1 ms.
TOLERANCE = {
    "latitude": math.radians(1e-6 / 60) / 2,
    "longitude": math.radians(1e-6 / 60) / 2,
    "heading": math.radians(0.0005),
    "phi_c": math.radians(0.00005),
    "roll": math.radians(0.00005),
    "pitch": math.radians(0.00005),
    "p": math.radians(0.00005),
    "q": math.radians(0.00005),
    "r": math.radians(0.00005),
    "utc_seconds": 0.0005,
    "hdop": 0.005,
    "pressure": 0.05,
}


def _assert_close(a: object, b: object) -> None:
    assert type(a) is type(b)
    for name, want in vars(a).items():
        got = vars(b)[name]
        if isinstance(want, float):
            velocity = name in {"u_b", "v_b", "w_b", "u_w", "v_w", "w_w"}
            tol = TOLERANCE.get(name, 0.00005 if velocity else 0.0005)
            assert got == pytest.approx(want, abs=tol), name
        elif isinstance(want, tuple):
            assert got == pytest.approx(want, abs=0.0005), name
        else:
            assert got == want, name


@pytest.mark.parametrize("message", [GPS, HIPAP, DEPTH, IMU, DVL], ids=lambda m: m.sensor)
def test_round_trip(message):
    _assert_close(message, decode_measurement(encode_measurement(message)))


def test_hipap_frame_emits_the_documented_axes():
    lines = encode_measurement(HIPAP).decode().split("\r\n")
    assert lines[0] == "#hipap,hipap,13.000000,13.400000,0"
    # heading up: X = starboard (y_ship = -2.25), Y = forward (x_ship = 5.5)
    assert lines[1].startswith("$PSIMSSB,083015.750,B01,V,,C,H,M,-2.250,5.500,101.500,0.450,N,,*")
    # north up: X = east (3.75), Y = north (4.0)
    assert ",C,N,M,3.750,4.000," in lines[2]
    assert lines[4] == "!init;60.100;-7.200;101.500;;;;;;;;;;;;;"


def test_imu_frame_fills_the_rov_string_tail():
    # r = 0.03 rad/s = 1.7189 deg/s; p = 0.01 rad/s = 0.5730 deg/s; q = -0.02 = -1.1459
    lines = encode_measurement(IMU).decode().split("\r\n")
    assert lines[1] == ",,3,350.0000,1.7189,1.5000,-2.5000,0.5730,-1.1459"


@pytest.mark.parametrize(
    "payload, fragment",
    [
        (b"#sonar,x,1,1,1\r\n", "unknown envelope"),
        (b"#pressure,p,1,1,1\r\n1.0,,,,,,,,\r\n", "envelope fields"),
        (b"#pressure,p,1,1,1,100\r\n1.0,2.0,,,,,,,\r\n", "fills"),
        (b"#pressure,p,1,1,2,100\r\n1.0,,,,,,,,\r\n", "valid flag"),
        (b"#pressure,p,1,1,1,100\r\n1.0,,,,,,,,", "CR LF"),
        (b"#pressure,p,1,1,1,100\r\n\xff\r\n", "non-ASCII"),
    ],
)
def test_rejects(payload: bytes, fragment: str):
    with pytest.raises(ProtocolError, match=fragment):
        decode_measurement(payload)


def test_dvl_without_bottom_lock_sends_empty_fields_and_gets_nan_back():
    nan = math.nan
    reading = DvlReading(
        "dvl", 3.0, 3.2, True, False, nan, nan, nan, 0.2, 0.1, -0.01, (nan, nan, nan, nan), nan
    )
    payload = encode_measurement(reading)
    assert b"!init;;;;;;;0.2000;0.1000;-0.0100;;;;;;;\r\n,,,,,,,,\r\n" in payload
    back = decode_measurement(payload)
    assert isinstance(back, DvlReading)
    assert math.isnan(back.u_b) and math.isnan(back.altitude) and back.u_w == 0.2


def test_the_scenario_epoch_gives_real_dates_and_comes_off_again():
    epoch = 1397210400.0  # 2014-04-11T10:00:00Z, the sensor suite's default utc_epoch
    fix = HipapFix("hipap", 5.0, 5.4, True, "B01", 1, 2, 3, 4, 100, 5, 6, 0.3, 3600.25)
    payload = encode_measurement(fix, epoch)
    assert b"$PSIMSSB,110000.250,B01," in payload  # 10:00 + 3600.25 s
    assert b"$GPZDA,110000.250,11,04,2014,00,00*" in payload
    back = decode_measurement(payload, epoch)
    assert isinstance(back, HipapFix)
    assert back.utc_seconds == pytest.approx(3600.25, abs=1e-6)


def test_nan_values_travel_as_null_fields_in_the_nmea_sentences_too():
    nan = math.nan
    gps = GpsFix("gps", 1.0, 1.1, False, nan, nan, nan, nan, nan, 0, 0, nan, UTC)
    payload = encode_measurement(gps)
    assert b"$GPGGA,083015.250,,,,,0,00,,0.00,M,0.00,M,,*" in payload
    assert b"$HEHDT,,T*" in payload
    back = decode_measurement(payload)
    assert isinstance(back, GpsFix)
    assert all(math.isnan(v) for v in (back.latitude, back.longitude, back.heading, back.hdop))
    fix = HipapFix("hipap", 1.0, 1.4, False, "B01", nan, nan, nan, nan, nan, nan, nan, nan, UTC)
    back_fix = decode_measurement(encode_measurement(fix))
    assert isinstance(back_fix, HipapFix)
    assert all(math.isnan(v) for v in (back_fix.x_ship, back_fix.north_rel, back_fix.depth))
