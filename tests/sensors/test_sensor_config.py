"""Sensor fixtures: the shipped ones load, and mistakes are reported file:line:col."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hilbench.sensors.config import load_sensor_suite
from hilbench.yamlload import InputError


@pytest.mark.parametrize("name", ["minerva", "sf30k"])
def test_shipped_fixtures_load(name: str) -> None:
    config = load_sensor_suite(name)
    assert {s.kind for s in config.sensors} == {"hipap", "gps", "pressure", "imu", "dvl"}
    assert all(s.source for s in config.sensors)


def test_minerva_numbers_from_the_thesis_and_degrees_become_radians() -> None:
    c = {s.name: s for s in load_sensor_suite("minerva").sensors}
    assert c["dvl"].beam_angle == pytest.approx(math.radians(30.0))  # type: ignore[union-attr]
    assert c["dvl"].position == (-0.79, 0.0, -0.10)
    assert c["imu"].noise == pytest.approx(math.radians(0.4))  # type: ignore[union-attr]
    assert c["hipap"].rate == 1.0


def test_overrides_merge_and_remove() -> None:
    c = load_sensor_suite("minerva", {"sensors": {"hipap": {"rate": 0.5}, "dvl": None}})
    names = [s.name for s in c.sensors]
    assert "dvl" not in names
    assert next(s for s in c.sensors if s.name == "hipap").rate == 0.5
    with pytest.raises(InputError, match="unknown sensor 'sonar'"):
        load_sensor_suite("minerva", {"sensors": {"sonar": {"rate": 1.0}}})
    with pytest.raises(InputError, match=r"with overrides\): overrides\.sensors\.hipap\.rate:"):
        load_sensor_suite("minerva", {"sensors": {"hipap": {"rate": -1.0}}})


def test_error_names_file_line_and_field(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "sensors:\n"
        "  - kind: hipap\n"
        "    name: hipap\n"
        "    rate: fast\n"
        "  - kind: sonar\n"
        "    name: s\n"
        "    rate: 1\n"
    )
    with pytest.raises(InputError) as info:
        load_sensor_suite(bad)
    text = str(info.value)
    assert f"{bad}:4:11: sensors[0].rate:" in text
    assert f"{bad}:5:11: sensors[1].kind: unknown sensor kind 'sonar'" in text


def test_unknown_key_and_duplicate_name(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("sensors:\n  - {kind: gps, name: gps, rate: 1, noize: 0.2}\n")
    with pytest.raises(InputError, match=r"bad.yaml:2:37: sensors\[0\].noize: unknown key"):
        load_sensor_suite(bad)
    bad.write_text(
        "sensors:\n  - {kind: gps, name: a, rate: 1}\n  - {kind: imu, name: a, rate: 1}\n"
    )
    with pytest.raises(InputError, match="sensor name 'a' used twice"):
        load_sensor_suite(bad)


def test_dump_speaks_degrees_again_so_a_dump_validates_to_the_same_config() -> None:
    from hilbench.sensors.config import SensorSuiteConfig

    config = load_sensor_suite("minerva")
    dumped = config.model_dump(mode="json")
    assert dumped["sensors"][4]["orientation"] == [0.0, 0.0, 45.0]
    assert dumped["origin"]["latitude"] == pytest.approx(63.46)
    assert SensorSuiteConfig.model_validate(dumped) == config


def test_behaviour_is_always_on(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "sensors:\n  - kind: hipap\n    name: hipap\n    rate: 1\n"
        "    behaviour:\n      - {kind: freeze, duration: 3}\n"
    )
    with pytest.raises(InputError, match=r"bad.yaml:6:7: sensors\[0\].behaviour: .*not duration"):
        load_sensor_suite(bad)
