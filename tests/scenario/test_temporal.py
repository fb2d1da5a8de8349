"""Temporal forms over hand-built logs with known answers."""

import numpy as np
import pandas as pd
import pytest

from hilbench.runner.record import EventRecord
from hilbench.scenario.evaluate import WindowContext
from hilbench.scenario.expression import parse_expression
from hilbench.scenario.verdict import judge

DT = 0.1
T = np.round(np.arange(0, 101) * DT, 10)  # 0.0 .. 10.0 s


def log(**columns: np.ndarray) -> pd.DataFrame:
    return pd.DataFrame({"t": T, **columns})


def outcome(text: str, frame: pd.DataFrame, events: dict[str, float] | None = None, t0=None):
    ctx = WindowContext.of(frame, events or {}, t0, None)
    return judge(parse_expression(text).node, ctx)


def test_always_reports_the_worst_value_and_the_first_violation() -> None:
    frame = log(x=T.copy())  # a ramp x = t
    o = outcome("always(x < 3.05)", frame)
    assert not o.passed
    assert o.first_violation == pytest.approx(3.1)  # first sample with t >= 3.05
    assert o.measured == pytest.approx(10.0) and o.limit == 3.05 and o.sense == "<"
    assert outcome("always(x <= 10)", frame).passed
    # the limit on the left: measured is still x, the sense flips
    o = outcome("always(2 < x)", frame, t0=2.5)
    assert o.passed and o.measured == pytest.approx(2.5) and o.sense == ">"


def test_eventually_measures_the_time_from_the_window_start() -> None:
    frame = log(x=T.copy())
    o = outcome("eventually(x > 4.95)", frame)
    assert o.passed and o.measured == pytest.approx(5.0)
    o = outcome("eventually(x > 4.95)", frame, t0=2.0)
    assert o.passed and o.measured == pytest.approx(3.0)
    o = outcome("eventually(x > 11)", frame)
    assert not o.passed and o.first_violation == pytest.approx(10.0)
    # within T of the window start: true at 5.0, 3.0 s after t0 = 2
    o = outcome("eventually(x > 4.95, within=3 s)", frame, t0=2.0)
    assert o.passed and o.limit == 3.0 and o.sense == "<="
    o = outcome("eventually(x > 4.95, within=2.5 s)", frame, t0=2.0)
    assert not o.passed and o.measured == pytest.approx(3.0)
    assert o.first_violation == pytest.approx(4.5)


def test_holds_for_measures_the_longest_stretch() -> None:
    on = ((T >= 2.0 - 1e-9) & (T <= 5.0 + 1e-9)) | ((T >= 7.0 - 1e-9) & (T <= 8.0 + 1e-9))
    frame = log(c=on.astype(float))
    o = outcome("holds_for(c > 0.5, 3 s)", frame)
    assert o.passed and o.measured == pytest.approx(3.0)  # 2.0 .. 5.0
    o = outcome("holds_for(c > 0.5, 3.2 s)", frame)
    assert not o.passed and o.measured == pytest.approx(3.0) and o.limit == pytest.approx(3.2)


def test_settles_within_a_time_into_a_band() -> None:
    tau = 1.5
    frame = log(e=np.exp(-T / tau))
    # |e| <= 0.1 from t = tau ln 10 = 3.4539 on: first sample 3.5
    o = outcome("settles(e, 0.1, 4 s)", frame)
    assert o.passed and o.measured == pytest.approx(3.5)
    o = outcome("settles(e, band=0.1, within=3 s)", frame)
    assert not o.passed and o.first_violation == pytest.approx(3.1)  # first late sample out
    assert not outcome("settles(e - 0.5, 0.1, 9 s)", frame).passed


def test_raised_within_the_time_after_the_event_and_not_before() -> None:
    alarm = (T >= 12.3 - 10 + 1e-9).astype(float)  # becomes active at t = 2.4
    frame = log(a=alarm)
    o = outcome("raised(a, within=1 s, after=ev)", frame, {"ev": 2.0})
    assert o.passed and o.measured == pytest.approx(0.4)
    o = outcome("raised(a, within=0.3 s, after=ev)", frame, {"ev": 2.0})
    assert not o.passed and o.first_violation == pytest.approx(2.3)
    o = outcome("raised(a, within=5 s, after=ev)", frame, {"ev": 3.0})  # before the event
    assert not o.passed and o.first_violation == pytest.approx(2.4)
    o = outcome("raised(a, within=5 s, after=ev)", log(a=0 * T), {"ev": 3.0})
    assert not o.passed and o.detail == "never raised"


def test_max_comparison_gives_the_first_sample_past_the_limit() -> None:
    frame = log(x=np.sin(T))
    o = outcome("max(x) < 0.5", frame)
    assert not o.passed and o.first_violation == pytest.approx(0.6)  # sin(0.6) = 0.565
    assert o.measured == pytest.approx(1.0, abs=2e-3)


def test_logic_of_forms() -> None:
    frame = log(x=T.copy())
    o = outcome("always(x < 20) and eventually(x > 11)", frame)
    assert not o.passed and o.first_violation == pytest.approx(10.0)
    assert outcome("always(x < 5) or eventually(x > 9)", frame).passed
    assert outcome("not always(x < 5)", frame).passed


def test_evaluate_log_accepts_event_records() -> None:
    frame = log(a=(T >= 4.0).astype(float))
    events = [EventRecord(name="ev", kind="fault", t=3.5), EventRecord(name="ev", kind="x", t=9)]
    e = parse_expression("raised(a, within=1 s, after=ev)")
    assert e.evaluate_log(frame, events) is True  # the first occurrence counts


def test_undefined_samples_violate_always() -> None:
    x = T.copy()
    x[:10] = np.nan  # e.g. a setpoint not given before t = 1 s
    o = outcome("always(x < 20)", log(x=x))
    assert not o.passed and o.first_violation == 0.0 and o.measured == pytest.approx(10.0)
    assert o.detail == "first violated at t = 0.000 s (undefined there)"


def test_text_misuse_is_an_expression_error_not_a_crash() -> None:
    from hilbench.scenario.expression import ExpressionError

    frame = log(mode=np.array(["dp"] * len(T), dtype=object))
    with pytest.raises(ExpressionError, match="text signal"):
        outcome("max(mode) < 1", frame)
    with pytest.raises(ExpressionError, match="cannot evaluate"):
        parse_expression("mode < 1").evaluate_row({"mode": "dp"}, 0.0)


def test_undefined_alarm_samples_are_false_as_conditions() -> None:
    a = np.where(T < 2.0 - 1e-9, np.nan, 0.0)  # not reported before 2 s, then inactive
    a[T >= 5.0 - 1e-9] = 1.0  # raised at 5 s
    frame = log(a=a)
    o = outcome("raised(a, within=1 s, after=ev)", frame, {"ev": 4.5})
    assert o.passed and o.measured == pytest.approx(0.5)
    assert outcome("eventually(a and t < 3)", frame).passed is False
    e = parse_expression("cs.alarm.x")
    assert e.holds_row({"cs.alarm.x": float("nan")}, 0.0) is False
    assert e.holds_row({"cs.alarm.x": 1.0}, 0.0) is True
