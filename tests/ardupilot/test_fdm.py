import math

import numpy as np
import pytest

from hilbench.ardupilot.fdm import (
    acceleration_ned,
    downward_range,
    fdm_from_truth,
    quaternion_from_euler,
    specific_force_body,
)
from hilbench.frames import G, Rzyx
from hilbench.sensors.truth import ShipState, VehicleTruth


def _rotation_of(q: tuple[float, float, float, float]) -> np.ndarray:
    """Rotation matrix of a unit quaternion (Fossen 2011 eq. 2.72), the test's oracle."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _truth(eta: list[float], nu: list[float], nu_dot: list[float]) -> VehicleTruth:
    return VehicleTruth(
        t=3.0,
        eta=np.array(eta),
        nu=np.array(nu),
        nu_dot=np.array(nu_dot),
        current_ned=np.zeros(3),
        ship=ShipState(0.0, 0.0, 0.0),
        seabed_depth=50.0,
    )


def test_quaternion_of_roll_30_yaw_90_matches_the_hand_product() -> None:
    # q_z(90) q_x(30) = [c45 c15, c45 s15, s45 s15, s45 c15]
    c45, c15, s15 = math.cos(math.pi / 4), math.cos(math.pi / 12), math.sin(math.pi / 12)
    q = quaternion_from_euler(math.radians(30), 0.0, math.radians(90))
    assert q == pytest.approx((c45 * c15, c45 * s15, c45 * s15, c45 * c15), abs=1e-12)
    assert q == pytest.approx((0.6830127, 0.1830127, 0.1830127, 0.6830127), abs=1e-7)


@pytest.mark.parametrize(
    "angles", [(0.0, 0.0, 0.0), (0.3, -0.2, 2.5), (-1.0, 1.2, -3.0), (3.0, 0.1, 0.5)]
)
def test_quaternion_rotates_like_rzyx(angles: tuple[float, float, float]) -> None:
    q = quaternion_from_euler(*angles)
    assert sum(c * c for c in q) == pytest.approx(1.0)
    assert q[0] >= 0.0
    np.testing.assert_allclose(_rotation_of(q), Rzyx(*angles), atol=1e-12)


def test_specific_force_at_rest_and_level_is_minus_g_along_body_z() -> None:
    np.testing.assert_allclose(specific_force_body(np.zeros(6), np.zeros(3)), [0.0, 0.0, -G])


def test_specific_force_at_rest_pitched_up_30_deg_reads_g_sin_theta_forward() -> None:
    theta = math.radians(30)
    eta = np.array([0, 0, 5, 0, theta, 1.0])  # yaw must not matter
    f = specific_force_body(eta, np.zeros(3))
    np.testing.assert_allclose(f, [G * math.sin(theta), 0.0, -G * math.cos(theta)], atol=1e-12)


def test_specific_force_under_pure_north_acceleration_heading_east() -> None:
    # heading east (psi = 90 deg): 2 m/s^2 north is 2 m/s^2 to port (-y) in BODY
    eta = np.array([0, 0, 5, 0, 0, math.pi / 2])
    f = specific_force_body(eta, np.array([2.0, 0.0, 0.0]))
    np.testing.assert_allclose(f, [0.0, -2.0, -G], atol=1e-12)


def test_acceleration_includes_the_centripetal_term_in_a_steady_turn() -> None:
    # u = 1 m/s, r = 0.5 rad/s, nu_dot = 0: omega x v = [0, r u, 0] = 0.5 m/s^2 to starboard
    eta, nu = np.zeros(6), np.array([1.0, 0, 0, 0, 0, 0.5])
    np.testing.assert_allclose(acceleration_ned(eta, nu, np.zeros(6)), [0.0, 0.5, 0.0])


def test_fdm_reply_from_truth_carries_ned_velocity_and_body_rates() -> None:
    psi = math.radians(90)
    reply = fdm_from_truth(_truth([1, 2, 10, 0, 0, psi], [0.5, 0, 0.1, 0.01, 0.02, 0.03], [0] * 6))
    assert reply.timestamp == 3.0
    assert reply.position == (1.0, 2.0, 10.0)  # depth 10 m is down = 10
    assert reply.velocity == pytest.approx((0.0, 0.5, 0.1), abs=1e-12)  # surge heading east
    assert reply.gyro == (0.01, 0.02, 0.03)
    # omega x v = [q w - r v, r u - p w, p v - q u] = [0.002, 0.014, -0.01]
    assert reply.accel_body == pytest.approx((0.002, 0.014, -0.01 - G), abs=1e-12)


def test_downward_range_is_altitude_over_cos_roll_cos_pitch() -> None:
    # 50 m seabed, 10 m depth: 40 m altitude; rolled 60 deg: 40 / cos 60 = 80 m
    truth = _truth([0, 0, 10, math.radians(60), 0, 0], [0] * 6, [0] * 6)
    assert downward_range(truth) == pytest.approx(80.0)
    assert fdm_from_truth(truth, rangefinder=True).rng_1 == pytest.approx(80.0)
    assert fdm_from_truth(truth).rng_1 is None
    assert downward_range(_truth([0, 0, 60, 0, 0, 0], [0] * 6, [0] * 6)) == 0.0
