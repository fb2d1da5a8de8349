"""IMU / compass: heading noise, turns + angle, misalignment."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sensorkit import run, suite_of, truth

from hilbench.sensors.imu import split_turns

CLEAN = {
    "kind": "imu",
    "name": "imu",
    "rate": 10.0,
    "noise": 0.0,
    "tilt_noise": 0.0,
    "rate_noise": 0.0,
    "tilt_rate_noise": 0.0,
}


def test_heading_and_yaw_rate_noise_std_within_five_percent() -> None:
    suite = suite_of({**CLEAN, "rate": 20.0, "noise": 0.4, "rate_noise": 0.3})
    msgs = run(suite, 300.0, h=0.05, eta=(0, 0, 50.0, 0, 0, 1.0), nu=(0, 0, 0, 0, 0, 0.02))
    heading = np.array([m.heading for m in msgs])
    r = np.array([m.r for m in msgs])
    assert len(msgs) > 5000
    assert np.std(heading - 1.0) == pytest.approx(math.radians(0.4), rel=0.05)
    assert np.std(r - 0.02) == pytest.approx(math.radians(0.3), rel=0.05)


def test_turns_and_angle_follow_a_continuous_rotation() -> None:
    # three and a half turns at 0.5 rad/s: psi_cont = 2 pi n_turns + phi_C = psi_0 + r t
    suite = suite_of(CLEAN)
    r, psi0 = 0.5, 0.2
    msgs = []
    for k in range(450):
        t = k * 0.1
        suite.sample(truth(t, eta=(0, 0, 50.0, 0, 0, math.remainder(psi0 + r * t, 2 * math.pi))))
        msgs.extend(suite.deliver(t))
    for m in msgs:
        assert 2 * math.pi * m.n_turns + m.phi_c == pytest.approx(psi0 + r * m.t, abs=1e-9)
        assert 0.0 <= m.phi_c < 2 * math.pi
    assert msgs[-1].n_turns == math.floor((psi0 + r * msgs[-1].t) / (2 * math.pi)) == 3


def test_turning_backwards_gives_negative_turns() -> None:
    assert split_turns(-0.1) == (-1, pytest.approx(2 * math.pi - 0.1))
    assert split_turns(4 * math.pi + 0.3) == (2, pytest.approx(0.3))


def test_mounting_misalignment() -> None:
    # yaw misalignment 2 deg: heading reads psi + 2 deg; yaw 90 deg turns p into -q
    m = run(suite_of({**CLEAN, "orientation": [0, 0, 2.0]}), 0.05, eta=(0, 0, 50, 0, 0, 0.5))[0]
    assert m.heading == pytest.approx(0.5 + math.radians(2.0), abs=1e-12)
    m = run(suite_of({**CLEAN, "orientation": [0, 0, 90.0]}), 0.05, nu=(0, 0, 0, 0.1, 0, 0))[0]
    assert (m.p, m.q, m.r) == pytest.approx((0.0, -0.1, 0.0), abs=1e-12)
    # a roll misalignment of 3 deg shows as roll on a level vehicle
    m = run(suite_of({**CLEAN, "orientation": [3.0, 0, 0]}), 0.05)[0]
    assert m.roll == pytest.approx(math.radians(3.0), abs=1e-12)


def test_optional_heading_bias_wanders_with_its_time_constant() -> None:
    # Gauss-Markov, exact: lag-1 autocorrelation exp(-dt / T) at dt = 1 s, T = 10 s
    cfg = {**CLEAN, "rate": 1.0, "heading_bias": 1.0, "bias_time": 10.0}
    msgs = run(suite_of(cfg), 20_000.0, h=1.0, eta=(0, 0, 50.0, 0, 0, 2.0))
    e = np.array([m.heading for m in msgs]) - 2.0
    assert np.corrcoef(e[:-1], e[1:])[0, 1] == pytest.approx(math.exp(-0.1), abs=0.02)
    assert np.std(e) == pytest.approx(math.radians(1.0), rel=0.1)
