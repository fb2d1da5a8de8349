"""baseline(x, E, span): the level of x before event E, on synthetic logs with known answers."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from pydantic import ValidationError

from hilbench.runner.record import CriterionResult
from hilbench.scenario.criteria import Criterion
from hilbench.scenario.verdict import evaluate_criterion

E = "hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)"


@pytest.fixture
def fault_log() -> pd.DataFrame:
    """A standing 0.3 m offset north, then from the fault at 50 s a ramp of 1 cm/s; the
    start-up (0-10 s) had an error of 2 m that a window from 0 would see."""
    t = np.round(np.arange(0.0, 100.0 + 1e-9, 0.1), 10)
    north = np.where(t < 10, 2.0, 0.3) + np.where(t >= 50, 0.01 * (t - 50), 0.0)
    zero = np.zeros_like(t)
    return pd.DataFrame(
        {
            "t": t,
            "truth.north": north,
            "truth.east": zero,
            "cmd.setpoint.north": zero,
            "cmd.setpoint.east": zero,
        }
    )


def judge(
    expect: str, log: pd.DataFrame, events: dict[str, float], **window: str
) -> CriterionResult:
    return evaluate_criterion(Criterion(name="c", expect=expect, **window), log, events)


def test_the_fault_s_added_error_is_measured_against_the_pre_fault_level(fault_log) -> None:
    # over [50, 100] the error grows from 0.3 to 0.3 + 0.01 * 50 = 0.8 m; the level over the
    # 20 s before the fault is 0.3 m, so the fault added 0.5 m
    result = judge(
        f"max({E} - baseline({E}, fault, 20 s)) < 1 m", fault_log, {"fault": 50.0}, after="fault"
    )
    assert result.verdict == "pass"
    assert result.measured == pytest.approx(0.5, abs=1e-9)
    assert result.unit == "m"


def test_the_baseline_ignores_the_criterion_s_window(fault_log) -> None:
    # the same level whether the criterion's window holds the span or lies after it
    whole = judge(f"baseline({E}, fault, 20 s) < 1 m", fault_log, {"fault": 50.0})
    assert whole.measured == pytest.approx(0.3, abs=1e-12)
    after = judge(f"baseline({E}, fault, 20 s) < 1 m", fault_log, {"fault": 50.0}, after="fault")
    assert after.measured == pytest.approx(0.3, abs=1e-12)
    late = judge(
        f"baseline({E}, fault, 20 s) < 1 m",
        fault_log,
        {"fault": 50.0},
        during=["fault + 40 s", "end"],
    )
    assert late.measured == pytest.approx(0.3, abs=1e-12)


def test_the_span_ends_before_the_event_sample(fault_log) -> None:
    # a jump exactly at the event must not leak into the level before it: a step of 1 m at
    # t = 50 s (a sample) and the mean over [49, 50) stays the pre-step value
    log = fault_log.copy()
    log["truth.north"] = np.where(log["t"] >= 50, 1.3, 0.3)
    result = judge("baseline(truth.north, fault, 1 s) < 1 m", log, {"fault": 50.0})
    assert result.measured == pytest.approx(0.3, abs=1e-12)


def test_a_start_up_in_the_window_no_longer_dominates(fault_log) -> None:
    # the absolute maximum over the whole log is the start-up's 2 m; relative to the
    # pre-fault level and after the fault, only the fault's 0.5 m counts
    absolute = judge(f"max({E}) < 1 m", fault_log, {})
    assert absolute.measured == pytest.approx(2.0)
    relative = judge(
        f"max({E} - baseline({E}, fault, 20 s)) < 1 m", fault_log, {"fault": 50.0}, after="fault"
    )
    assert relative.measured == pytest.approx(0.5, abs=1e-9)


def test_a_displacement_from_the_pre_fault_position(fault_log) -> None:
    # a standing offset does not count: the vehicle moved 0.5 m from where it was
    expect = (
        "max(hypot(truth.north - baseline(truth.north, fault, 10 s), "
        "truth.east - baseline(truth.east, fault, 10 s))) < 1 m"
    )
    result = judge(expect, fault_log, {"fault": 50.0}, after="fault")
    assert result.measured == pytest.approx(0.5, abs=1e-9)


def test_a_missing_event_fails_and_an_empty_span_is_an_error(fault_log) -> None:
    missing = judge(f"max({E} - baseline({E}, fault, 20 s)) < 1 m", fault_log, {})
    assert missing.verdict == "fail"
    assert "did not happen" in missing.detail
    empty = judge(f"max({E} - baseline({E}, fault, 20 s)) < 1 m", fault_log, {"fault": 0.0})
    assert empty.verdict == "error"
    assert "no defined sample" in empty.detail


def test_the_arguments_are_checked_where_they_are_written() -> None:
    with pytest.raises(ValidationError, match="span"):
        Criterion(name="c", expect="baseline(truth.north, fault, truth.east) < 1 m")
    with pytest.raises(ValidationError, match="name of an event"):
        Criterion(name="c", expect="baseline(truth.north, 3, 10 s) < 1 m")
    with pytest.raises(ValidationError, match="time"):
        Criterion(name="c", expect="baseline(truth.north, fault, 10 m) < 1 m")
    with pytest.raises(ValidationError, match="length"):
        Criterion(name="c", expect="max(truth.north - baseline(truth.north, fault, 10 s)) < 1 s")
