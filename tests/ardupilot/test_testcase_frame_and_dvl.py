"""`control: ardupilot:` picks ArduSub's frame from the vessel, refuses one that does not fit,
and selects the DVL's protocol (MAVLink VISION_POSITION_DELTA or Water Linked TCP JSON)."""

import math
from pathlib import Path

import pytest

from hilbench.scenario.loader import load_testcases
from hilbench.sim.ardupilot_setup import ARDUSUB_ENV, ardusub_config
from hilbench.sim.build import BuildSkipped, build_simulation
from hilbench.yamlload import InputError

ROOT = Path(__file__).resolve().parents[2]
CASE = """\
id: ardusub-case
vessel: {vessel}
sensors: bluerov2
environment: {{seabed: {{depth: 20}}}}
duration: 10 s
control:
  ardupilot:
    sim_rate_hz: 400
    mode: ALT_HOLD
    arm: true
{extra}"""


def _case(tmp_path: Path, vessel: str = "bluerov2", extra: str = ""):
    path = tmp_path / "case.yaml"
    path.write_text(CASE.format(vessel=vessel, extra=extra))
    [case] = load_testcases(path)
    return case


@pytest.mark.parametrize(("vessel", "frame"), [("bluerov2", 1), ("bluerov2-heavy", 2)])
def test_the_frame_left_out_is_the_one_with_the_vessels_motor_count(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, vessel: str, frame: int
) -> None:
    pytest.importorskip("pymavlink")
    monkeypatch.setenv(ARDUSUB_ENV, "/bin/true")
    built = build_simulation(_case(tmp_path, vessel), 0)
    system = built.simulation.parts.control
    try:
        assert system.sut.frame_map.frame == ("vectored", "vectored_6dof")[frame - 1]
        system.workdir = tmp_path
        system.command_line((63.46, 10.38, 0.0))
    finally:
        system.close()
    assert f"FRAME_CONFIG {frame}\n" in (tmp_path / "hilbench.parm").read_text()
    assert len(system.sut.frame_map.thrusters) == len(built.simulation.parts.thrusters.ids)


def test_a_frame_that_does_not_fit_the_propulsion_is_refused_at_its_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(ARDUSUB_ENV, raising=False)
    case = _case(tmp_path, "bluerov2", "    frame: vectored_6dof\n")
    with pytest.raises(InputError) as err:
        build_simulation(case, 0)
    [p] = err.value.problems
    assert str(p).startswith(f"{tmp_path}/case.yaml:11:12:") and (
        "frame vectored_6dof has 8 motors, propulsion 'bluerov2' has 6 thrusters" in str(p)
    ), str(p)


def test_a_vessel_no_ardusub_frame_drives_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(ARDUSUB_ENV, raising=False)
    case = _case(tmp_path, "minerva-kirkeby-master")
    with pytest.raises(InputError, match="no ArduSub frame drives the"):
        build_simulation(case, 0)


def test_waterlinked_serves_the_dvl_instead_of_sending_it_to_serial1(tmp_path: Path) -> None:
    extra = "    instance: 2\n    dvl: {protocol: waterlinked}\n"
    setup = _case(tmp_path, extra=extra).control.ardupilot
    assert setup is not None
    config = ardusub_config(setup, started_here=True)
    assert config.dvl_url is None  # the DVL's driver forwards it to ArduSub
    assert config.waterlinked is not None
    assert config.waterlinked.bind == ("127.0.0.1", 16171 + 20)  # + 10 per instance
    mavlink = ardusub_config(_case(tmp_path).control.ardupilot, started_here=True)  # type: ignore[arg-type]
    assert mavlink.waterlinked is None and mavlink.dvl_url == "tcp:127.0.0.1:5762"


def test_the_waterlinked_dvl_takes_time_base_beam_angle_and_noise_from_the_suite(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("pymavlink")
    monkeypatch.setenv(ARDUSUB_ENV, "/bin/true")
    extra = "    dvl: {protocol: waterlinked, port: 0}\n"
    built = build_simulation(_case(tmp_path, extra=extra), 0)
    system = built.simulation.parts.control
    try:
        wl = system.sut.config.waterlinked
        assert wl.bind == ("127.0.0.1", 0)
        assert wl.utc_epoch == 1_717_236_000.0  # 2024-06-01T10:00:00Z, fixtures/sensors/bluerov2
        assert wl.beam_angle == pytest.approx(math.radians(22.5))  # the A50's
        assert wl.velocity_std == 0.002
    finally:
        system.close()
    assert built.setup["control_system"]["dvl_protocol"] == "waterlinked"


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ("    dvl: {protocol: nmea}\n", "11:21: control.ardupilot.dvl.protocol: Input should be"),
        ("    dvl: {port: 70000}\n", "11:17: control.ardupilot.dvl.port: Input should be"),
        ("    dvl: {host: 'a b'}\n", "11:17: control.ardupilot.dvl.host: String should match"),
    ],
)
def test_dvl_mistakes_are_reported_at_their_line(tmp_path: Path, extra: str, message: str) -> None:
    path = tmp_path / "case.yaml"
    path.write_text(CASE.format(vessel="bluerov2", extra=extra))
    with pytest.raises(InputError) as err:
        load_testcases(path)
    found = [str(p).replace(str(tmp_path) + "/", "") for p in err.value.problems]
    assert len(found) == 1 and found[0].startswith("case.yaml:" + message), found


def test_without_a_binary_the_standard_bluerov2_case_is_skipped(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(ARDUSUB_ENV, raising=False)
    with pytest.raises(BuildSkipped, match="no ArduSub SITL binary"):
        build_simulation(_case(tmp_path, extra="    dvl: {protocol: waterlinked}\n"), 0)
