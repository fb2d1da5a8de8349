"""Sea-trial logs as they come off the ship: the real-receiver forms of NMEA read leniently
(the bench's strict decoders unchanged), timestamped raw logs, and compare-external over
one, gated with --fail-above."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from test_external import setup_run

from hilbench.protocol import lenient
from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.nmea import (
    decode_gga,
    decode_hdt,
    decode_rmc,
    decode_zda,
    encode_hdt,
    framed_sentence,
)
from hilbench.protocol.psimssb import Psimssb, encode_psimssb
from hilbench.report.external import compare_external_main
from hilbench.report.rawlog import _Origin, flat_earth, read_raw_log
from hilbench.yamlload import InputError


def sentence(body: str, lower: bool = False) -> str:
    """A framed sentence with its checksum, in lower-case hex if asked."""
    text = framed_sentence(body).strip()
    return text[:-2] + text[-2:].lower() if lower else text


GGA = "GNGGA,101522.00,6325.123400,N,01023.456700,E,4,12,0.80,2.10,M,41.00,M,,"


def test_real_receiver_forms_decode_leniently_and_the_strict_decoders_still_refuse_them() -> None:
    gga = sentence(GGA, lower=True)
    g = lenient.decode_gga_lenient(gga)
    assert math.degrees(g.latitude) == pytest.approx(63 + 25.1234 / 60, abs=1e-9)
    assert (g.fix_quality, g.satellites, g.seconds_of_day) == (4, 12, 36922.0)
    with pytest.raises(ProtocolError):
        decode_gga(gga + "\r\n")  # GN talker and lower-case hex: not the bench's wire form

    # RMC: NMEA 2.x (11 fields), 4.1 (13 fields, navigation status), magnetic variation
    base = "GPRMC,101522.00,A,6325.1234,N,01023.4567,E,0.50,12.30,030512,3.1,W"
    r11, var = lenient.decode_rmc_lenient(sentence(base))
    assert r11.valid and var == pytest.approx(-3.1)
    r13, _ = lenient.decode_rmc_lenient(sentence("GN" + base[2:] + ",A,V"))
    assert r13.utc_seconds == r11.utc_seconds  # 2012-05-03 10:15:22 UTC
    assert r11.utc_seconds == pytest.approx(1336040122.0)
    with pytest.raises(ProtocolError):
        decode_rmc(sentence(base + ",A") + "\r\n")  # strict: variation must be empty

    hdt = sentence("GPHDT,123.456,T")
    assert math.degrees(lenient.decode_hdt_lenient(hdt)) == pytest.approx(123.456)
    with pytest.raises(ProtocolError):
        decode_hdt(hdt + "\r\n")  # strict: the gyro's $HEHDT only

    zda = sentence("GPZDA,101522.00,03,05,2012,,")
    assert lenient.decode_zda_lenient(zda) == pytest.approx(1336040122.0)
    with pytest.raises(ProtocolError):
        decode_zda(zda + "\r\n")  # strict: zone fields 00,00

    assert lenient.decode_gga_lenient("$" + GGA).satellites == 12  # no checksum at all
    with pytest.raises(ProtocolError, match="does not match"):
        lenient.decode_gga_lenient(sentence(GGA)[:-2] + "00")  # a wrong one still counts
    rov = lenient.decode_rov_string_lenient("98.712,12.300,0,123.4567,0.1234")  # thesis's five
    assert rov.d == pytest.approx(98.712) and rov.roll is None


def test_lenient_positions_agree_with_pynmea2_an_independent_parser() -> None:
    pynmea2 = pytest.importorskip("pynmea2")
    for text in (sentence(GGA, lower=True), sentence("GL" + GGA[2:])):
        ours, theirs = lenient.decode_gga_lenient(text), pynmea2.parse(text)
        assert math.degrees(ours.latitude) == pytest.approx(theirs.latitude, abs=1e-12)
        assert math.degrees(ours.longitude) == pytest.approx(theirs.longitude, abs=1e-12)


def test_flat_earth_north_of_one_arc_minute_of_latitude_is_a_nautical_mile_near_63_deg() -> None:
    # 1' of latitude is M / 60 rad, M = a (1 - e^2) / (1 - e^2 sin^2 lat)^1.5 the meridian
    # radius: 6.3866e6 m at 63.4 deg, so 1857.8 m (1852 m is the average over latitudes)
    origin = _Origin()
    lat0, lon0 = math.radians(63.4), math.radians(10.4)
    flat_earth(lat0, lon0, origin)
    north, east = flat_earth(lat0 + math.radians(1 / 60), lon0, origin)
    assert north == pytest.approx(1857.8, abs=0.1) and east == 0.0


def write_raw(path: Path) -> Path:
    """As a logger writes it: ISO timestamps, $PSIMSSB (north = 2 k + e, e = +0.1 m for even
    k, -0.3 m for odd k), a GNSS compass's $GPHDT (our heading + 2 deg), lower-case
    checksums, a $GPVTG to skip and a corrupted line."""
    lines = ["# Minerva sea trial, 2012-05-03, HiPAP and gyro"]
    for k in range(20):
        e = 0.1 if k % 2 == 0 else -0.3
        stamp = f"2012-05-03T10:15:{k:02d}.000Z"
        ssb = Psimssb(36900.0 + k, "B01", True, "", "C", "N", "M", 0.0, 2.0 * k + e, 98.7, 0.5)
        lines.append(f"{stamp} {sentence(encode_psimssb(ssb).strip()[1:-3], lower=True)}")
        heading = encode_hdt(6.2 + 0.01 * k + math.radians(2.0)).strip()
        lines.append(f"{stamp} {sentence('GPHDT' + heading[6:-3])}")
    lines.append(f"2012-05-03T10:15:05.500Z {sentence('GPVTG,12.3,T,,M,0.5,N,0.9,K,A')}")
    lines.insert(8, "2012-05-03T10:15:03.200Z $PSIMSSB,garbage*7F")
    path.write_text("\n".join(lines) + "\n", encoding="ascii")
    return path


def test_a_raw_log_is_read_with_its_timestamps_and_bad_lines_named(tmp_path: Path) -> None:
    raw = read_raw_log(write_raw(tmp_path / "trial.nmea"))
    f = raw.frame
    assert f["time"].min() == 0.0 and f["time"].max() == 19.0
    north = f.dropna(subset=["psimssb.y"])
    assert len(north) == 20 and north["psimssb.B01.y"].tolist() == north["psimssb.y"].tolist()
    assert north["psimssb.y"].iloc[3] == pytest.approx(5.7)
    assert raw.skipped == 1  # the $GPVTG
    assert raw.bad_lines == 1
    assert [str(p).split(": ", 1)[0] for p in raw.problems] == [f"{tmp_path}/trial.nmea:9:1"]


def test_a_log_with_nothing_readable_is_an_input_error_naming_the_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.log"
    bad.write_text("hello\n$GPGGA,nonsense*00\n", encoding="ascii")
    with pytest.raises(InputError) as exc:
        read_raw_log(bad)
    assert "bad.log:1:" in str(exc.value) and "bad.log:2:" in str(exc.value)


RAW_MAPPING = """\
title: HiPAP and gyro, raw
time: {column: time, unit: s}
signals:
  - {column: psimssb.y, signal: sensor.hipap.north, unit: m}
  - {column: hdt.heading, signal: cs.estimate.yaw, unit: rad}
"""


def test_compare_external_reads_the_raw_log_and_gates_with_fail_above(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = setup_run(tmp_path)  # north = 2 t, yaw = 6.2 + 0.01 t
    log = write_raw(tmp_path / "trial.nmea")
    mapping = tmp_path / "map.yaml"
    mapping.write_text(RAW_MAPPING, encoding="utf-8")
    args = [str(run), "trial", str(log), str(mapping), "--out", str(tmp_path / "x.html")]
    # RMS north = sqrt((0.1^2 + 0.3^2) / 2) = 0.2236 m; heading 2 deg
    assert compare_external_main([*args, "--fail-above", "sensor.hipap.north=0.25"]) == 0
    out = capsys.readouterr().out
    assert "within    sensor.hipap.north: RMS 0.2236 m vs limit 0.25 m" in out
    assert compare_external_main([*args, "--fail-above", "sensor.hipap.north=20 cm"]) == 1
    assert "ABOVE" in capsys.readouterr().out
    gates = ["--fail-above", "cs.estimate.yaw=2.1 deg", "--fail-above", "cs.estimate.yaw=1.9"]
    assert compare_external_main([*args, *gates]) == 1
    # bad input: a signal not mapped, a limit in the wrong unit, no '='
    assert compare_external_main([*args, "--fail-above", "truth.north=1"]) == 2
    assert "not a mapped signal" in capsys.readouterr().err
    assert compare_external_main([*args, "--fail-above", "sensor.hipap.north=1 deg"]) == 2
    assert compare_external_main([*args, "--fail-above", "sensor.hipap.north"]) == 2
    page = (tmp_path / "x.html").read_text(encoding="utf-8")
    assert "records decoded" in page and "<svg" in page
