"""Preconditions (`requires:`), fixture-drawn matrices, `${vessel.*}` capabilities and
`--vessel`: what a case needs of its vehicle, read from the fixtures."""

import math
from pathlib import Path

import pytest

from hilbench.frames import RHO_SEAWATER
from hilbench.runner.substitute import PRECONDITION, Substitution, substitute_case
from hilbench.scenario.loader import load_testcases, validate_paths
from hilbench.scenario.vehicle import VehicleFacts

HEAD = """\
duration: 10 s
initial: {depth: 100}
environment: {seabed: {depth: 150}}
"""


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / "testcases" / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def problems(tmp_path: Path) -> list[str]:
    return [str(p).replace(str(tmp_path) + "/", "") for p in validate_paths([tmp_path])]


def test_a_missing_sensor_kind_is_the_skip_reason_naming_what_the_pack_has(tmp_path: Path) -> None:
    path = write(tmp_path, "a.yaml", HEAD + "vessel: bluerov2\nrequires: {sensors: [hipap, dvl]}\n")
    [case] = load_testcases(path)
    assert case.unmet == "needs a HiPAP; sensor pack bluerov2 has: pressure, imu, dvl"
    _, _, skip = substitute_case(case, Substitution())
    assert skip == PRECONDITION + case.unmet  # skipped with or without a substitution


def test_a_vehicle_that_has_everything_meets_the_preconditions(tmp_path: Path) -> None:
    text = HEAD + (
        "vessel: minerva-kirkeby-master\n"
        "requires: {sensors: [hipap, dvl], thrusters: {horizontal: 3, vertical: 2},"
        " dvl_bottom_lock: true, vessel: [minerva-*]}\n"
    )
    [case] = load_testcases(write(tmp_path, "a.yaml", text))
    assert case.unmet == ""
    assert substitute_case(case, Substitution())[2] == ""


def test_thruster_counts_by_axis(tmp_path: Path) -> None:
    text = HEAD + "vessel: minerva-kirkeby-master\nrequires: {thrusters: {horizontal: 4}}\n"
    [case] = load_testcases(write(tmp_path, "a.yaml", text))
    assert case.unmet == "needs 4 horizontal thrusters; propulsion minerva has 3 (1, 4, 5)"


def test_bottom_lock_from_the_dvl_range_and_the_altitude(tmp_path: Path) -> None:
    # Minerva's DVL locks to 90 m (fixtures/sensors/minerva.yaml): 50 m above the seabed
    # it has bottom lock, 150 m above it has not
    lock = HEAD + "vessel: minerva-kirkeby-master\nrequires: {dvl_bottom_lock: true}\n"
    [case] = load_testcases(write(tmp_path, "a.yaml", lock))
    assert case.unmet == ""
    deep = lock.replace("depth: 150", "depth: 250")
    [case] = load_testcases(write(tmp_path, "a.yaml", deep))
    assert case.unmet.startswith("needs a DVL with bottom lock: the seabed is 150 m below")
    [case] = load_testcases(write(tmp_path, "a.yaml", deep.replace("true", "false")))
    assert case.unmet == ""  # a case about water track only


def test_a_case_about_one_vessel_says_why(tmp_path: Path) -> None:
    text = HEAD + "vessel: bluerov2\nrequires: {vessel: [sf30k-berg], because: its layout}\n"
    [case] = load_testcases(write(tmp_path, "a.yaml", text))
    assert case.unmet == "written for vessel sf30k-berg (its layout); this is bluerov2"


def test_a_bad_precondition_is_an_error_at_its_line(tmp_path: Path) -> None:
    write(tmp_path, "a.yaml", HEAD + "vessel: bluerov2\nrequires:\n  sensors: [usbl]\n")
    [message] = problems(tmp_path)
    assert message.startswith("testcases/a.yaml:6:")
    assert "requires.sensors[0]" in message and "'hipap'" in message


DRAWN = (
    HEAD
    + """\
vessel: VESSEL
matrix: {thruster: {from: thrusters, where: {axis: AXIS}}}
events:
  - {at: 5 s, thruster_failure: {thruster: "${thruster}", mode: loss}}
"""
)


@pytest.mark.parametrize(
    ("vessel", "axis", "ids"),
    [
        ("minerva-kirkeby-master", "horizontal", ["1", "4", "5"]),
        ("minerva-kirkeby-master", "vertical", ["2", "3"]),
        ("bluerov2-heavy", "vertical", ["5", "6", "7", "8"]),
        ("sf30k-berg", "horizontal", ["1", "2", "3", "4"]),
    ],
)
def test_a_drawn_matrix_expands_over_the_vessels_thrusters(
    tmp_path: Path, vessel: str, axis: str, ids: list[str]
) -> None:
    text = DRAWN.replace("VESSEL", vessel).replace("AXIS", axis)
    cases = load_testcases(write(tmp_path, "loss.yaml", text))
    assert [c.id for c in cases] == [f"loss[thruster={i}]" for i in ids]
    assert [c.events[0].thruster_failure.thruster for c in cases] == ids  # type: ignore[union-attr]


def test_drawn_values_sort_as_numbers(tmp_path: Path) -> None:
    from hilbench.scenario.matrix import natural_key

    assert sorted(["10", "2", "1", "a"], key=natural_key) == ["1", "2", "10", "a"]


def test_a_draw_that_finds_nothing_is_one_skipped_item(tmp_path: Path) -> None:
    text = DRAWN.replace("VESSEL", "minerva-kirkeby-master").replace("AXIS", "oblique")
    [case] = load_testcases(write(tmp_path, "loss.yaml", text))
    assert case.id == "loss"
    assert case.unmet == "needs a thruster with axis oblique; minerva has none (thruster)"


def test_a_bad_draw_is_an_error_at_its_key(tmp_path: Path) -> None:
    text = DRAWN.replace("VESSEL", "bluerov2").replace("axis: AXIS", "side: port")
    write(tmp_path, "loss.yaml", text)
    [message] = problems(tmp_path)
    assert message.startswith("testcases/loss.yaml:5:")
    assert "thrusters are selected by axis, not 'side'" in message


def t200(K_T: float) -> float:
    # T = rho D^4 K_T n_max^2: fixtures/propulsion/bluerov2.yaml, D 0.076 m, n_max 60 rev/s
    return RHO_SEAWATER * 0.076**4 * K_T * 60.0**2


def test_capability_placeholders_come_from_the_fixture(tmp_path: Path) -> None:
    text = HEAD + (
        "vessel: bluerov2\n"
        "criteria:\n"
        "  - {name: s, expect: 'max(truth.u) < ${vessel.max_speed.surge} m/s'}\n"
        "  - {name: f, expect: 'max(force.thrust.x) < ${vessel.bollard.surge} N'}\n"
    )
    [case] = load_testcases(write(tmp_path, "cap.yaml", text))
    # four horizontal T200s at 45 deg: two push forward, two reverse, sway and yaw cancel
    force = 2 * math.cos(math.pi / 4) * (t200(0.418) + t200(0.324))
    # d_L u + d_NL u^2 = F, Wu's BlueROV2 surge damping 4.03 and 18.18
    speed = (-4.03 + math.sqrt(4.03**2 + 4 * 18.18 * force)) / (2 * 18.18)
    assert case.criteria[0].expect == f"max(truth.u) < {float(f'{speed:.4g}')} m/s"
    assert case.criteria[1].expect == f"max(force.thrust.x) < {float(f'{force:.4g}')} N"


def test_an_unknown_capability_lists_the_known_ones(tmp_path: Path) -> None:
    text = (
        HEAD + "vessel: bluerov2\ncriteria: [{name: s, expect: 'max(truth.u) < ${vessel.top}'}]\n"
    )
    write(tmp_path, "cap.yaml", text)
    message = problems(tmp_path)[0]  # then the expression that holds it cannot parse
    assert "unknown placeholder ${vessel.top}" in message and "${vessel.max_speed.surge}" in message


def test_on_another_vessel_the_pack_changes_and_foreign_overrides_go(tmp_path: Path) -> None:
    text = HEAD + (
        "vessel: {fixture: minerva-kirkeby-master, overrides: {net_buoyancy: 2.0}}\n"
        "sensors: {overrides: {hipap: {behaviour: []}, dvl: {noise: 0.003}}}\n"
        "requires: {sensors: [dvl]}\n"
    )
    path = write(tmp_path, "a.yaml", text)
    [case] = load_testcases(path, vessel="bluerov2")
    assert case.vessel.fixture == "bluerov2"
    assert case.vessel.overrides == {"net_buoyancy": 2.0}
    assert list(case.sensors.overrides) == ["dvl"]
    assert case.on_vessel["replaced_vessel"] == "minerva-kirkeby-master"
    assert case.on_vessel["dropped"] == ["sensors.overrides.hipap"]
    assert case.unmet == ""
    _, note, skip = substitute_case(case, Substitution(vessel="bluerov2"))
    assert skip == "" and note is not None and note["options"] == "--vessel bluerov2"
    assert note["vessel"]["sensors"] == "bluerov2"


def test_an_unknown_vessel_says_where_it_looked(tmp_path: Path) -> None:
    path = write(tmp_path, "a.yaml", HEAD + "vessel: bluerov2\n")
    from hilbench.yamlload import InputError

    with pytest.raises(InputError, match=r"--vessel no-such-rov: .*no-such-rov"):
        load_testcases(path, vessel="no-such-rov")


def test_a_factor_of_a_capability_and_the_thruster_fragments(tmp_path: Path) -> None:
    text = HEAD + (
        "vessel: minerva-kirkeby-master\n"
        "events:\n"
        "  - {at: 1 s, environment: {current: {model: constant, speed: "
        '"${2 * vessel.max_speed.sway}"}}}\n'
        "criteria:\n"
        "  - {name: a, expect: 'always(not ${vessel.any_thruster_alarm.horizontal})'}\n"
        "  - {name: b, expect: 'always(${vessel.total_abs_thrust.vertical} < 1)'}\n"
    )
    [case] = load_testcases(write(tmp_path, "cap.yaml", text))
    # Minerva's sway: the lateral thruster's 317 N and the aft pair's 10 deg toe (one ahead,
    # one astern, at 78 N each to balance the lateral's yaw moment): 344.8 N, against d_L 41
    # and d_NL 584 (A.3, A.4): 0.7341 m/s; twice that 1.468
    current = case.events[0].environment.current  # type: ignore[union-attr]
    assert current is not None and current.speed == pytest.approx(1.468)
    assert case.criteria[0].expect == (
        "always(not (cs.alarm.thruster_failure_1 or cs.alarm.thruster_failure_4 or "
        "cs.alarm.thruster_failure_5))"
    )
    assert (
        case.criteria[1].expect == "always((abs(thruster.2.thrust) + abs(thruster.3.thrust)) < 1)"
    )


def test_not_vessel_skips_only_the_named_vessels() -> None:
    from hilbench.scenario.requires import Requires, unmet

    req = Requires.model_validate({"not_vessel": ["bluerov2*"], "because": "capsizes"})
    assert req.given
    on = {name: unmet(req, _facts_named(name), 150.0, 100.0) for name in ("bluerov2", "my-rov")}
    assert on["bluerov2"] == "not qualified on vessel bluerov2 (capsizes)"
    assert on["my-rov"] == ""  # a user's own vehicle runs the case


def _facts_named(name: str) -> VehicleFacts:
    return VehicleFacts(
        vessel=name, fixture=name, sensor_pack=name, propulsion=name, thrusters=(), sensors=()
    )
