"""The criteria language: tokens, grammar, units, static checks and pointwise evaluation."""

import math

import numpy as np
import pandas as pd
import pytest

from hilbench.scenario.expression import ExpressionError, parse_expression


def value(text: str, **values: float) -> object:
    return parse_expression(text).evaluate_row(values, t=values.pop("t", 0.0))


def test_precedence_follows_arithmetic() -> None:
    assert value("1 + 2 * 3") == 7
    assert value("(1 + 2) * 3") == 9
    assert value("2 ** 3 ** 2") == 512  # right-associative
    assert value("-2 ** 2") == -4  # ** binds tighter than unary minus
    assert value("10 - 4 - 3") == 3  # left-associative
    assert value("8 / 4 / 2") == 1


def test_logic_and_comparisons() -> None:
    assert value("1 < 2 and not 2 < 1") is True
    assert value("1 > 2 or 3 >= 3") is True
    assert value("not 1 == 1") is False
    assert value("x != 2", x=2.0) is False


def test_units_convert_to_si_and_degrees_to_radians() -> None:
    assert value("10 min") == 600
    assert value("5 deg") == pytest.approx(5 * math.pi / 180)
    assert value("2 deg/s") == pytest.approx(2 * math.pi / 180)
    assert value("1 kn") == pytest.approx(1852 / 3600)
    assert value("30 cm + 0.7 m") == pytest.approx(1.0)
    assert value("1.5e3 mm") == pytest.approx(1.5)


def test_functions_pointwise() -> None:
    assert value("hypot(3, 4)") == 5
    assert value("norm(1, 2, 2)") == 3
    assert value("abs(-2) + sqrt(9)") == 5
    assert value("max(1, 7, 3)") == 7 and value("min(4, 2)") == 2
    # wrap: to [-pi, pi); 350 deg - 10 deg is a -20 deg error, not 340
    assert value("wrap(350 deg - 10 deg)") == pytest.approx(-20 * math.pi / 180)
    assert value("wrap(180 deg)") == pytest.approx(-math.pi)
    assert value("deg(1 rad)") == pytest.approx(180 / math.pi)
    assert value("rad(180)") == pytest.approx(math.pi)


def test_signals_are_dotted_names_including_numeric_parts() -> None:
    e = parse_expression("cmd.thruster.1 + truth.north * 2 > t")
    assert e.signals() == {"cmd.thruster.1", "truth.north", "t"}
    assert e.evaluate_row({"cmd.thruster.1": 1.0, "truth.north": 2.0}, t=4.0) is True


def test_text_signals_compare_with_strings() -> None:
    e = parse_expression("cs.mode == 'dp'")
    assert e.evaluate_row({"cs.mode": "dp"}, 0.0) is True
    assert e.evaluate_row({"cs.mode": "idle"}, 0.0) is False


def test_events_are_not_signals() -> None:
    e = parse_expression("raised(cs.alarm.hipap_lost, within=5 s, after=hipap_freeze)")
    assert e.signals() == {"cs.alarm.hipap_lost"}
    assert e.events() == {"hipap_freeze"}


@pytest.mark.parametrize(
    ("text", "offset", "message"),
    [
        ("1 +", 3, "expected a number"),
        ("x < y < z", 6, "do not chain"),
        ("(1 + 2", 6, "to close the"),
        ("10 furlongs", 3, "unknown unit 'furlongs'"),
        ("1 2", 2, "unexpected '2'"),
        ("x # y", 2, "unexpected character '#'"),
        ("foo(1)", 0, "unknown function 'foo'"),
        ("max()", 0, "one signal"),
        ("hypot(x)", 0, "at least 2"),
        ("rms(x, y, z)", 7, "takes 1 argument"),
        ("holds_for(x > 1, x)", 17, "must be a constant"),
        ("settles(x, band=1, within=y)", 26, "must be a constant"),
        ("raised(a, after=b.c)", 16, "name of an event"),
        ("raised(a, before=b)", 17, "no argument 'before'"),
        ("rms(x) < 'dp'", 9, "string can only be compared"),
        ("'abc", 0, "string not closed"),
        ("truth.north(3)", 0, "not a function"),
    ],
)
def test_syntax_errors_name_the_character(text: str, offset: int, message: str) -> None:
    with pytest.raises(ExpressionError, match=message) as err:
        parse_expression(text)
    assert err.value.offset == offset


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os')",
        "__import__('os').system('true')",
        "().__class__.__bases__",
        "exec('1')",
        "lambda: 1",
        "[x for x in y]",
        "x[0]",
        "x; y",
    ],
)
def test_python_is_not_the_language(text: str) -> None:
    with pytest.raises(ExpressionError):
        parse_expression(text)


def test_deep_nesting_and_long_text_are_refused() -> None:
    with pytest.raises(ExpressionError, match="nested too deeply"):
        parse_expression("(" * 200 + "1" + ")" * 200)
    with pytest.raises(ExpressionError, match="longer than"):
        parse_expression("1 + " * 2000 + "1")


def test_when_conditions_see_only_the_latest_values() -> None:
    e = parse_expression("rms(x) < 1")
    with pytest.raises(ExpressionError, match="needs a window"):
        e.evaluate_row({"x": 0.0}, 0.0)
    with pytest.raises(ExpressionError, match="unknown signal 'y'"):
        parse_expression("y > 1").evaluate_row({"x": 0.0}, 0.0)


def test_static_properties() -> None:
    assert parse_expression("abs(truth.north) < 1").varies
    assert not parse_expression("max(abs(truth.north)) < 1").varies
    assert parse_expression("max(a, b)").varies  # two arguments: elementwise
    assert parse_expression("always(x < 1) and rms(y) < 2").window_functions == ["always", "rms"]


def test_evaluate_log_is_elementwise_over_the_window() -> None:
    log = pd.DataFrame({"t": np.arange(5.0), "x": [0.0, 1.0, 2.0, 3.0, 4.0]})
    got = parse_expression("2 * x + t").evaluate_log(log, [], window=(1.0, 3.0))
    np.testing.assert_array_equal(got, [3.0, 6.0, 9.0])
    assert parse_expression("max(x)").evaluate_log(log, [], window=(None, 2.0)) == 2.0
