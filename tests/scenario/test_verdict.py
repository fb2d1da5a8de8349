"""Criteria judged on a log: measured value, limit, marginal band, windows, units."""

import math

import numpy as np
import pandas as pd
import pytest

from hilbench.runner.record import EventRecord
from hilbench.scenario.criteria import Criterion
from hilbench.scenario.verdict import evaluate_criterion

T = np.arange(0, 2001) * 0.01  # 0 .. 20 s
A = 0.4


@pytest.fixture
def frame() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "t": T,
            "x": A * np.sin(2 * np.pi * T),
            "ramp": T.copy(),
            "heading_error": np.radians(3.0) + 0 * T,
            "alarm": (T >= 12.5).astype(float),
        }
    )


EVENTS = {"fault": 10.0}


def judge(frame: pd.DataFrame, **spec: object):
    return evaluate_criterion(Criterion.model_validate({"name": "c", **spec}), frame, EVENTS)


def test_limit_and_marginal_band(frame: pd.DataFrame) -> None:
    rms = A / math.sqrt(2)  # 0.2828 over whole periods (window [0, 19.99])
    window = {"during": [0, 19.99]}
    r = judge(frame, expect="rms(x) < 0.3 m", marginal="0.29 m", **window)
    assert r.verdict == "pass" and r.measured == pytest.approx(rms) and r.limit == 0.3
    assert r.marginal == pytest.approx(0.29)
    r = judge(frame, expect="rms(x) < 0.3 m", marginal=0.28, **window)
    assert r.verdict == "marginal"
    r = judge(frame, expect="rms(x) < 0.28 m", **window)
    assert r.verdict == "fail" and r.first_violation is None


def test_greater_than_limits_have_their_marginal_above(frame: pd.DataFrame) -> None:
    r = judge(frame, expect="final(ramp) > 15", marginal=21)
    assert r.measured == pytest.approx(20.0) and r.verdict == "marginal"
    assert judge(frame, expect="final(ramp) > 15", marginal=19).verdict == "pass"


def test_windows_after_an_event(frame: pd.DataFrame) -> None:
    r = judge(frame, expect="min(ramp) > 0", after="fault + 2 s")
    assert r.measured == pytest.approx(12.0)
    r = judge(frame, expect="max(ramp) > 0", after="fault", within="3 s")
    assert r.measured == pytest.approx(13.0)
    r = judge(frame, expect="max(ramp) > 0", after="fault - 5 s", until="fault")
    assert r.measured == pytest.approx(10.0)
    r = judge(frame, expect="max(ramp) > 0", during=["2 s", "end - 10 s"])
    assert r.measured == pytest.approx(10.0)


def test_unit_converts_the_report_not_the_verdict(frame: pd.DataFrame) -> None:
    r = judge(frame, expect="always(abs(heading_error) < 5 deg)", unit="deg", marginal=2)
    assert r.measured == pytest.approx(3.0) and r.limit == pytest.approx(5.0)
    assert r.unit == "deg" and r.marginal == pytest.approx(2.0) and r.verdict == "marginal"


def test_alarm_criterion_in_seconds(frame: pd.DataFrame) -> None:
    r = judge(frame, expect="raised(alarm, within=5 s, after=fault)", marginal="2 s")
    assert r.measured == pytest.approx(2.5) and r.unit == "s" and r.verdict == "marginal"
    r = judge(frame, expect="raised(alarm, within=2 s, after=fault)")
    assert r.verdict == "fail" and r.first_violation == pytest.approx(12.0)


def test_a_missing_event_fails_and_an_unknown_signal_is_an_error(frame: pd.DataFrame) -> None:
    r = judge(frame, expect="max(ramp) < 100", after="other")
    assert r.verdict == "fail" and "event 'other' did not happen" in r.detail
    r = judge(frame, expect="max(rampp) < 100")
    assert r.verdict == "error" and r.detail == (
        "unknown signal 'rampp': not in the log; did you mean ramp?"
    )
    r = judge(frame, expect="max(ramp) < 100", during=[30, 40])
    assert r.verdict == "error" and "no samples" in r.detail
    r = judge(frame, expect="raised(cs.alarm.hipap_lost, within=5 s)")  # another system's names
    assert r.verdict == "error" and "publishes no such alarm" in r.detail
    assert "docs/control.md" in r.detail


def test_undefined_measurement_fails(frame: pd.DataFrame) -> None:
    frame["gap"] = math.nan
    r = judge(frame, expect="max(gap) < 1")
    assert r.verdict == "fail" and r.measured is None


def test_event_records_from_the_run() -> None:
    from hilbench.scenario.testcase import TestCase
    from hilbench.scenario.verdict import evaluate_criteria

    case = TestCase.model_validate(
        {
            "vessel": "minerva",
            "duration": 4,
            "events": [{"name": "go", "at": 1, "end": True}],
            "criteria": [{"name": "ramp late", "expect": "min(x) >= 2", "after": "go + 1 s"}],
        }
    )
    frame = pd.DataFrame({"t": [0.0, 1.0, 2.0, 3.0], "x": [0.0, 1.0, 2.0, 3.0]})
    [r] = evaluate_criteria(case, frame, [EventRecord(name="go", kind="end", t=1.0)])
    assert r.verdict == "pass" and r.measured == 2.0 and r.expression == "min(x) >= 2"


def test_the_unit_written_on_the_limit_is_the_report_unit(frame: pd.DataFrame) -> None:
    # heading_error is 3 deg (in rad in the log); the limit is written in deg
    r = judge(frame, expect="always(abs(heading_error) < 5 deg)", marginal=2)
    assert r.unit == "deg" and r.measured == pytest.approx(3.0) and r.limit == pytest.approx(5)
    assert r.marginal == pytest.approx(2.0) and r.verdict == "marginal"  # 2 means 2 deg
    r = judge(frame, expect="max(ramp) < 2500 cm")
    assert r.unit == "cm" and r.measured == pytest.approx(2000.0)
    r = judge(frame, expect="max(ramp) < 25")  # no unit anywhere: SI, unnamed
    assert r.unit == "" and r.measured == pytest.approx(20.0)
