"""Pressure gauge: hydrostatic inversion, accuracy model, mounting point."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sensorkit import run, suite_of

from hilbench.sensors.pressure import depth_from_pressure, pressure_from_depth

CLEAN = {"kind": "pressure", "name": "pressure", "rate": 4.0, "noise": 0.0, "accuracy": 0.0}


def test_depth_from_pressure_inverts_exactly_without_noise() -> None:
    m = run(suite_of(CLEAN), 0.1, eta=(0, 0, 123.456, 0, 0, 0))[0]
    assert m.depth == pytest.approx(123.456, abs=1e-9)
    # p = p_atm + rho g z with the thesis's g = 9.81 and rho = 1025
    assert m.pressure == pytest.approx(101_325.0 + 1025.0 * 9.81 * 123.456, rel=1e-12)
    for z in (0.0, 1.0, 270.0, 700.0):
        p = pressure_from_depth(z, 1025.0, 9.81, 101_325.0)
        assert depth_from_pressure(p, 1025.0, 9.81, 101_325.0) == pytest.approx(z, abs=1e-9)


def test_noise_is_floor_plus_a_fraction_of_the_reading() -> None:
    # sigma = sqrt(0.03^2 + (1e-4 * 270)^2) = 0.0404 m at 270 m (figure 4.11's descent depth)
    cfg = {**CLEAN, "rate": 20.0, "noise": 0.03, "accuracy": 1e-4}
    msgs = run(suite_of(cfg), 300.0, h=0.05, eta=(0, 0, 270.0, 0, 0, 0))
    err = np.array([m.depth for m in msgs]) - 270.0
    assert np.std(err) == pytest.approx(math.hypot(0.03, 0.027), rel=0.05)


def test_measures_the_depth_of_its_mounting_point() -> None:
    # 0.5 m forward, 0.2 m down, pitch 10 deg nose up: z = 50 - 0.5 sin 10 + 0.2 cos 10
    cfg = {**CLEAN, "position": [0.5, 0.0, 0.2]}
    th = math.radians(10.0)
    m = run(suite_of(cfg), 0.1, eta=(0, 0, 50.0, 0, th, 0))[0]
    assert m.depth == pytest.approx(50.0 - 0.5 * math.sin(th) + 0.2 * math.cos(th), abs=1e-9)
