"""Reductions over a window against answers fixed by formulas."""

import math

import numpy as np
import pandas as pd
import pytest

from hilbench.scenario.expression import parse_expression


def reduce(text: str, log: pd.DataFrame, window: tuple[float | None, float | None] = (None, None)):
    return parse_expression(text).evaluate_log(log, [], window)


@pytest.fixture
def sine() -> pd.DataFrame:
    # A sin(2 pi f t), 10 whole periods, 100 samples per period, no repeated end point
    A, f, dt = 0.4, 1.0, 0.01
    t = np.arange(1000) * dt
    return pd.DataFrame({"t": t, "x": A * np.sin(2 * np.pi * f * t), "y": 3.0 + 0 * t})


def test_rms_mean_std_of_a_sine_over_whole_periods(sine: pd.DataFrame) -> None:
    A = 0.4
    assert reduce("rms(x)", sine) == pytest.approx(A / math.sqrt(2), rel=1e-12)
    assert reduce("mean(x)", sine) == pytest.approx(0.0, abs=1e-14)
    assert reduce("std(x)", sine) == pytest.approx(A / math.sqrt(2), rel=1e-12)
    # rms of a sine plus a constant c: sqrt(c^2 + A^2 / 2)
    assert reduce("rms(x + y)", sine) == pytest.approx(math.sqrt(9 + A**2 / 2), rel=1e-12)


def test_max_min_final_over_a_window(sine: pd.DataFrame) -> None:
    assert reduce("max(x)", sine) == pytest.approx(0.4)  # sin = 1 at t = 0.25 (a sample)
    assert reduce("min(x)", sine) == pytest.approx(-0.4)
    assert reduce("final(x)", sine, (None, 0.25)) == pytest.approx(0.4)
    assert reduce("max(x)", sine, (0.5, 1.0)) == pytest.approx(0.0, abs=1e-12)


def test_integral_is_the_trapezoid_rule() -> None:
    t = np.linspace(0.0, 10.0, 101)  # h = 0.1
    log = pd.DataFrame({"t": t, "x": 2 * t, "x2": t**2})
    assert reduce("integral(x)", log) == pytest.approx(100.0, rel=1e-12)  # exact for a line
    # trapezoid on t^2 over [0, T]: T^3/3 + h^2 T / 6
    assert reduce("integral(x2)", log) == pytest.approx(1000 / 3 + 0.01 * 10 / 6, rel=1e-12)


def test_undefined_samples_are_skipped() -> None:
    log = pd.DataFrame({"t": [0.0, 1.0, 2.0, 3.0], "x": [math.nan, 1.0, 3.0, math.nan]})
    assert reduce("mean(x)", log) == 2.0
    assert reduce("final(x)", log) == 3.0
    assert reduce("max(x)", log) == 3.0
    assert reduce("integral(x)", log) == 2.0  # only the interval [1, 2] is defined
    assert math.isnan(reduce("max(x)", log, (3.0, 3.0)))


def test_settling_time_of_a_sampled_exponential() -> None:
    # x = e^(-t/tau) is inside |x| <= b from t* = -tau ln b on; the first sample there is
    # ceil(t*/dt) dt
    tau, b, dt = 2.0, 0.05, 0.01
    t = np.arange(0, 2001) * dt
    log = pd.DataFrame({"t": t, "x": np.exp(-t / tau)})
    expected = math.ceil(-tau * math.log(b) / dt) * dt
    assert reduce("settling_time(x, 0.05)", log) == pytest.approx(expected, abs=1e-9)
    # measured from the window start (here 1 s in)
    assert reduce("settling_time(x, 0.05)", log, (1.0, None)) == pytest.approx(expected - 1.0)
    # a band it never reaches for good: infinity
    assert math.isinf(reduce("settling_time(x - 0.5, 0.1)", log))


def test_constants_inside_reductions_are_repeated_over_the_window(sine: pd.DataFrame) -> None:
    assert reduce("mean(2)", sine) == 2.0
