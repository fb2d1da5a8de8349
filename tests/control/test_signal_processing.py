"""Signal processing: heading unwrapping, mounting corrections, timeouts and freezes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hilbench.control.contract import SensorMounting
from hilbench.control.reference.signal_processing import (
    SensorHealth,
    continuous_heading,
    cross,
    dvl_body_velocity,
    hipap_origin_north_east,
    pressure_origin_depth,
)
from hilbench.frames import Rzyx
from hilbench.sensors.messages import HipapFix

R_DVL = np.array([-0.79, 0.0, -0.10])
DVL_ANGLES = np.array([0.0, 0.0, math.radians(-45.0)])


def test_heading_unwraps_across_north() -> None:
    # 359 deg in turn 0, then 1 deg in turn 1: the continuous heading moves by +2 deg
    before = continuous_heading(0, math.radians(359.0))
    after = continuous_heading(1, math.radians(1.0))
    assert after - before == pytest.approx(math.radians(2.0))
    assert continuous_heading(-1, math.radians(350.0)) == pytest.approx(math.radians(-10.0))


def dvl_reading_of(nu: np.ndarray) -> np.ndarray:
    """What a DVL at R_DVL rotated by DVL_ANGLES measures (rigid body: nu_1 + omega x r)."""
    return Rzyx(*DVL_ANGLES).T @ (nu[:3] + np.cross(nu[3:], R_DVL))


def test_dvl_correction_removes_the_lever_arm_under_pure_yaw() -> None:
    nu = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.2])  # turning on the spot at 0.2 rad/s
    measured = dvl_reading_of(nu)
    assert np.linalg.norm(measured) == pytest.approx(0.2 * 0.79)  # |omega x r| in the xy plane
    np.testing.assert_allclose(
        dvl_body_velocity(measured, DVL_ANGLES, R_DVL, nu[3:]), 0.0, atol=1e-12
    )


def test_dvl_correction_recovers_surge_while_turning() -> None:
    nu = np.array([0.3, -0.1, 0.05, 0.01, -0.02, 0.15])
    corrected = dvl_body_velocity(dvl_reading_of(nu), DVL_ANGLES, R_DVL, nu[3:])
    np.testing.assert_allclose(corrected, nu[:3], atol=1e-12)


def test_hipap_lever_arm_at_east_heading() -> None:
    # transponder 1 m forward: heading east puts it 1 m east of the origin
    n, e = hipap_origin_north_east(
        np.array([10.0, 21.0, 50.0]), np.array([1.0, 0, 0]), 0, 0, math.pi / 2
    )
    assert (n, e) == pytest.approx((10.0, 20.0))


def test_pressure_gauge_forward_of_origin_with_nose_up() -> None:
    theta = math.radians(10.0)  # nose up: a forward gauge sits higher by x sin(theta)
    z = pressure_origin_depth(50.0, np.array([0.3, 0, 0]), 0.0, theta, 0.0)
    assert z == pytest.approx(50.0 + 0.3 * math.sin(theta))


def fix(t: float, north: float, valid: bool = True) -> HipapFix:
    return HipapFix("hipap", t, t + 1.0, valid, "B01", 0, 0, 0, 0, 50, north, 0.0, 0.2, t)


def health() -> SensorHealth:
    mount = SensorMounting("hipap", "hipap", np.zeros(3), np.zeros(3), 1.0)
    h = SensorHealth((mount,), 3.0, 1.0, {"hipap": 4})
    h.start(0.0)
    return h


def test_timeout_after_three_periods_without_a_valid_fix() -> None:
    h = health()
    h.observe(fix(0.0, 1.0))  # arrives at 1.0
    assert not h.is_lost("hipap", 3.9)
    h.observe(fix(3.0, 1.1, valid=False))  # invalid messages do not count
    assert h.is_lost("hipap", 4.1)
    assert h.is_lost("hipap", 10.0)


def test_a_sensor_that_never_speaks_is_lost() -> None:
    h = health()
    assert not h.is_lost("hipap", 2.9) and h.is_lost("hipap", 3.1)


def test_freeze_after_four_identical_valid_values_and_recovery() -> None:
    h = health()
    for k in range(3):
        h.observe(fix(float(k), 5.0))
    assert not h.is_frozen("hipap")
    h.observe(fix(3.0, 5.0))
    assert h.is_frozen("hipap")
    h.observe(fix(4.0, 5.2))
    assert not h.is_frozen("hipap")


def test_cross_is_numpys_cross_to_the_last_bit() -> None:
    rng = np.random.default_rng(11)
    for _ in range(500):
        a, b = rng.normal(0, 10, 3), rng.normal(0, 10, 3)
        assert cross(a, b).tolist() == np.cross(a, b).tolist()
    assert cross(np.array([1.0, 0, 0]), np.array([0, 1.0, 0])).tolist() == [0.0, 0.0, 1.0]
