"""A number's unit must fit what it is compared with, added to, or passed as: the signals
fix the dimension (truth.east is a length), so `< 2 s` on a position is refused where it
stands, not printed as "6.05 s vs 2 s" in a FAT report."""

from pathlib import Path

import pytest

from hilbench.scenario.dimensions import dimension_of, signal_dimension
from hilbench.scenario.expression import ExpressionError, parse_expression
from hilbench.scenario.loader import validate_paths

REFUSED = [
    ("max(abs(truth.east - cmd.setpoint.east)) < 2 s", "needs a length; '2 s' is a time", 43),
    ("raised(cs.alarm.hipap_lost, within=5 m)", "within needs a time; '5 m' is a length", 35),
    ("settles(truth.down, 2 deg, within=60 s)", "band needs a length; '2 deg' is an angle", 20),
    ("holds_for(truth.u < 0.1 m/s, 20 m)", "duration needs a time; '20 m' is a length", 29),
    ("truth.east + 2 s > 0", "this sum needs a length", 13),
    ("always(abs(wrap(truth.yaw - cmd.setpoint.heading)) < 0.5 m)", "needs an angle", 53),
    ("mean(truth.u) > -1 deg/s", "needs a speed; '1 deg/s' is an angular rate", 17),
]


@pytest.mark.parametrize(("text", "message", "pos"), REFUSED)
def test_a_unit_of_another_dimension_is_refused_at_its_position(
    text: str, message: str, pos: int
) -> None:
    with pytest.raises(ExpressionError, match=message) as info:
        parse_expression(text)
    assert info.value.offset == pos and text[pos].isdigit()


ACCEPTED = [
    "max(abs(truth.east)) < 2 m",
    "max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 150 cm",
    "settles(wrap(truth.heading - cmd.setpoint.heading), 2 deg, within=1 min)",
    "max(abs(wrap(truth.yaw - rad(330)))) < 130 deg",  # rad() of a plain number: no dimension
    "mean(truth.u) > 1.4 kn",
    "settling_time(truth.north - cmd.setpoint.north, 0.5 m) < 60 s",
    "integral(power.total) < 2000 kW * 1 s",  # products are not checked
    "eventually(cs.mode == 'dp', within=5 s)",
    "max(cs.signal.anything) < 3 s",  # a column the bench knows nothing of
]


@pytest.mark.parametrize("text", ACCEPTED)
def test_units_that_fit_or_cannot_be_checked_pass(text: str) -> None:
    parse_expression(text)


def test_dimensions_of_signals_and_of_what_carries_them() -> None:
    assert signal_dimension("truth.east") == "length"
    assert signal_dimension("sensor.hipap.north_true") == "length"
    assert signal_dimension("force.thrust.n") == "moment"
    assert signal_dimension("cs.signal.x") is None
    node = parse_expression("rms(hypot(truth.north - 1 m, truth.east))").node
    assert dimension_of(node) == "length"
    assert dimension_of(parse_expression("truth.u * truth.u").node) is None


def test_in_a_test_case_the_problem_names_the_file_and_line(tmp_path: Path) -> None:
    case = tmp_path / "c.yaml"
    case.write_text(
        "id: c\ntitle: t\nvessel: minerva-kirkeby-master\nduration: 10 s\ncriteria:\n"
        "  - name: east\n    expect: max(abs(truth.east)) < 2 s\n"
    )
    [problem] = validate_paths([case])
    assert f"{case}:7:" in str(problem) and "needs a length" in str(problem)
