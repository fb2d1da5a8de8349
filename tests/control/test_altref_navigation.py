"""AltDP's navigation: latency compensation by the fix's time stamp, heading blend, gate."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hilbench.control.altref.config import Gate
from hilbench.control.altref.gate import FixGate
from hilbench.control.altref.heading import HeadingFilter
from hilbench.control.altref.navigation import TranslationFilter, fix_gains
from hilbench.sensors.messages import ImuReading

M = np.array([753.0, 762.0, 786.0])
ZERO = np.zeros(3)


def moving_filter(speed: float) -> TranslationFilter:
    """A filter whose estimate is exact: a vehicle at constant speed north, no forces."""
    nav = TranslationFilter(M, ZERO, ZERO, 0.0)
    nav.initialise([0, 1, 2], np.zeros(3))
    nav.v = np.array([speed, 0.0, 0.0])
    for k in range(1, 31):
        nav.predict(0.1 * k, ZERO, np.eye(3))
    return nav


def test_a_late_fix_of_an_exact_estimate_has_no_innovation():
    # at 3.0 s a fix taken at 2.0 s arrives: it is compared with the estimate at 2.0 s (0.5 m),
    # not with the estimate now (0.75 m), so a correct estimate is left alone
    nav = moving_filter(0.25)
    p_then, _ = nav.at(2.0)
    assert p_then[0] == pytest.approx(0.5)
    assert nav.p[0] == pytest.approx(0.75)


def test_a_correction_at_the_fix_time_is_carried_to_now():
    nav = moving_filter(0.0)
    # dv at t_m = 2.0 s shows 1 s later, at 3.0 s, as dp + dv * 1 s + db / 2 * 1 s^2
    nav.correct(2.0, [0], np.array([0.1]), np.array([0.02]), np.array([0.004]), ZERO[:1])
    assert nav.p[0] == pytest.approx(0.1 + 0.02 * 1.0 + 0.5 * 0.004)
    assert nav.v[0] == pytest.approx(0.02 + 0.004)
    assert nav.at(2.5)[0][0] == pytest.approx(0.1 + 0.02 * 0.5 + 0.5 * 0.004 * 0.25)
    assert nav.at(1.5)[0][0] == pytest.approx(0.0)  # before the fix: untouched


def test_unaided_gains_place_a_triple_pole():
    # discrete gains L = [3w, 3w^2, w^3] T: the continuous error dynamics s^3 + 3w s^2 + ...
    w, T = 0.12, 1.0
    L = fix_gains("none", 20.0, w, T)
    roots = np.roots([1.0, L[0] / T, L[1] / T, L[2] / T])
    assert roots == pytest.approx(np.full(3, -w), abs=2e-4)


def imu(t: float, heading: float, r: float) -> ImuReading:
    h = heading % (2 * math.pi)
    return ImuReading("imu", t, t + 0.02, True, h, 0, h, 0.0, 0.0, 0.0, 0.0, r)


def test_heading_through_north_stays_continuous():
    f = HeadingFilter(107.3, 0.2, 1.0, 1.0, 0.3)
    rate = math.radians(-5.0)  # turning to port through north
    for k in range(100):
        t = 0.1 * k
        f.update(imu(t, math.radians(10.0) + rate * t, rate), np.eye(3))
    assert f.heading_at(9.9) == pytest.approx(math.radians(10.0) + rate * 9.9, abs=1e-3)
    assert f.heading_at(9.9) < 0.0  # continuous, not 2 pi minus something


def test_the_gate_rejects_an_isolated_wild_point_and_takes_a_lasting_offset():
    g = FixGate(Gate())
    noise = np.random.default_rng(1).normal(0.0, 0.2, (40, 2))
    for e in noise[:10]:
        assert g.judge(e, 0.3, 0.005, 1.0, 1.0, level_test=False).accept
    wild = g.judge(np.array([8.0, 0.0]), 0.3, 0.005, 1.0, 1.0, level_test=False)
    assert wild.wild and not wild.accept
    jump = np.array([0.0, 3.0])
    verdicts = [g.judge(e + jump, 0.3, 0.005, 1.0, 1.0, False) for e in noise[10:16]]
    assert not verdicts[0].accept  # the first fix of a 3 m jump looks wild
    assert all(v.accept for v in verdicts[3:])  # once it is the median, it is the estimate


def test_the_level_test_catches_a_reference_drifting_away_from_bottom_track():
    g = FixGate(Gate())
    # innovations of a 5 cm/s drift seen through a 20 s first-order filter: r T (1 - e^-t/T)
    lags = [0.05 * 20.0 * (1 - math.exp(-t / 20.0)) for t in range(60)]
    verdicts = [g.judge(np.array([lag, 0.0]), 0.35, 0.005, 1.0, 1.0, True) for lag in lags]
    first = next(i for i, v in enumerate(verdicts) if v.drifting)
    assert 20 <= first <= 50
    honest = FixGate(Gate())
    noise = np.random.default_rng(2).normal(0.0, 0.35, (300, 2))
    assert not any(honest.judge(e, 0.35, 0.005, 1.0, 1.0, True).drifting for e in noise)
