"""Ship GPS: latitude/longitude from the antenna position, noise statistics, fix data."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sensorkit import run, suite_of

from hilbench.sensors.geodesy import geodetic_to_ned
from hilbench.sensors.truth import ShipState

CLEAN = {"kind": "gps", "name": "gps", "rate": 1.0, "noise": 0.0, "heading_noise": 0.0}
LAT0, LON0 = math.radians(63.46), math.radians(10.38)


def test_lat_lon_are_the_antenna_position_about_the_origin() -> None:
    # antenna 5 m forward on a ship heading 90 deg at (100, -40): antenna at (100, -35)
    cfg = {**CLEAN, "position": [5.0, 0.0, -10.0]}
    ship = ShipState(100.0, -40.0, math.pi / 2)
    m = run(suite_of(cfg), 0.5, ship=ship)[0]
    assert (m.north, m.east) == pytest.approx((100.0, -35.0), abs=1e-9)
    n, e, d = geodetic_to_ned(m.latitude, m.longitude, 10.0, LAT0, LON0)
    assert (n, e, d) == pytest.approx((100.0, -35.0, -10.0), abs=1e-3)
    assert m.heading == pytest.approx(math.pi / 2)
    assert (m.fix_quality, m.satellites, m.hdop) == (2, 9, 0.9)
    assert m.utc_seconds == m.t


def test_white_noise_std_within_five_percent() -> None:
    msgs = run(suite_of({**CLEAN, "noise": 0.3}), 4000.0, h=1.0)
    err = np.array([[m.north, m.east] for m in msgs])
    assert np.std(err) == pytest.approx(0.3, rel=0.05)


def test_gauss_markov_error_has_the_configured_correlation() -> None:
    # exact discretisation: lag-1 autocorrelation exp(-dt / T), stationary std sigma
    msgs = run(suite_of({**CLEAN, "noise": 0.3, "correlation_time": 5.0}), 20_000.0, h=1.0)
    x = np.array([m.north for m in msgs])
    rho = np.corrcoef(x[:-1], x[1:])[0, 1]
    assert rho == pytest.approx(math.exp(-1.0 / 5.0), abs=0.02)
    assert np.std(x) == pytest.approx(0.3, rel=0.1)
