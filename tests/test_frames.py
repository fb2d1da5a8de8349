import math

import numpy as np
import pytest

from hilbench.frames import J, Rzyx, Tzyx, skew, wrap_2pi, wrap_pi


def test_skew_is_the_cross_product() -> None:
    a, b = np.array([1.0, -2.0, 0.5]), np.array([0.3, 4.0, -1.0])
    np.testing.assert_allclose(skew(a) @ b, np.cross(a, b))


def test_rotation_is_orthonormal_with_unit_determinant() -> None:
    R = Rzyx(0.1, -0.3, 2.0)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)


def test_pure_yaw_rotates_surge_into_north_east() -> None:
    psi = math.radians(30.0)
    np.testing.assert_allclose(Rzyx(0, 0, psi) @ [1.0, 0, 0], [math.cos(psi), math.sin(psi), 0])


def test_euler_rate_transform_at_level_attitude_is_identity() -> None:
    np.testing.assert_allclose(Tzyx(0.0, 0.0), np.eye(3))
    np.testing.assert_allclose(J(np.zeros(6)), np.eye(6))


def test_angle_wrapping() -> None:
    assert wrap_pi(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_2pi(-math.pi / 2) == pytest.approx(3 * math.pi / 2)
