"""Umbilical forces against eq. 3.13-3.15, A.6 and A.11-A.12."""

import math

import numpy as np
import pytest

from hilbench.environment.umbilical import (
    integrated_square_velocity,
    morison_drag_per_metre,
    sample_current_profile,
    umbilical_mooring,
    umbilical_morison,
)

RHO, D, CD = 1025.0, 0.022, 1.2
ARM = np.array([0.0, 0.0, -0.52])  # z_arm = 0.52 m above the origin (z down)


def morison(eta: np.ndarray, nu: np.ndarray, current: np.ndarray, **kw: object) -> np.ndarray:
    return umbilical_morison(eta, nu, current, D, CD, 0.5, ARM, **kw)  # type: ignore[arg-type]


def test_force_equals_eq_3_15_for_given_relative_velocities_and_depth() -> None:
    h, u, v = 120.0, 0.4, -0.25
    eta = np.array([0, 0, h, 0, 0, 0.0])
    nu = np.array([u, v, 0.1, 0, 0, 0])
    current = np.array([0.1, 0.05, 0.0])  # level, yaw 0: BODY = NED
    u_r, v_r = u - 0.1, v - 0.05
    tau = morison(eta, nu, current)
    # eq. 3.15: -1/4 rho d C_d int_0^h |u_r| u_r dz, the integral h |u_r| u_r in uniform water
    assert tau[0] == pytest.approx(-0.25 * RHO * D * CD * h * abs(u_r) * u_r)
    assert tau[1] == pytest.approx(-0.25 * RHO * D * CD * h * abs(v_r) * v_r)
    assert tau[2] == 0.0 and tau[5] == 0.0
    # moments r x F from an attachment 0.52 m above the origin: K = -z F_y, M = z F_x
    assert tau[3] == pytest.approx(0.52 * tau[1])
    assert tau[4] == pytest.approx(-0.52 * tau[0])


def test_zero_at_rest_and_at_the_surface() -> None:
    still = np.zeros(3)
    np.testing.assert_array_equal(morison(np.array([0, 0, 80, 0, 0, 0.0]), np.zeros(6), still), 0)
    at_surface = morison(np.array([0, 0, 0, 0, 0, 0.0]), np.array([1, 1, 0, 0, 0, 0.0]), still)
    np.testing.assert_array_equal(at_surface, 0)


def test_drag_per_metre_is_eq_3_13() -> None:
    V = np.array([0.5, -0.2])
    np.testing.assert_allclose(morison_drag_per_metre(D, CD, V), 0.5 * RHO * D * CD * np.abs(V) * V)


def test_cable_weight_term_is_a6_heave_row() -> None:
    h = 500.0
    tau = morison(
        np.array([0, 0, h, 0, 0, 0.0]), np.zeros(6), np.zeros(3), cable_weight_per_metre=-2.83e-3
    )
    assert tau[2] == pytest.approx(1.2 * -2.83e-3 * h)
    assert -2.0 < tau[2] < 0  # A.1.1: "a lift of less than 2 N" at 500 m


def test_current_is_taken_in_body_axes() -> None:
    # heading east (yaw 90 deg): body y points south, so a north current is -0.2 m/s in y
    eta = np.array([0, 0, 50, 0, 0, math.pi / 2])
    I = integrated_square_velocity(eta, np.zeros(6), np.array([0.2, 0, 0]))
    np.testing.assert_allclose(I, [0.0, 50 * 0.2**2], atol=1e-12)  # v_r = 0 - (-0.2)


def test_profile_integral_matches_the_analytic_integral_of_a_linear_shear() -> None:
    # current falls linearly from 0.5 m/s at the surface to 0 at 100 m; vehicle still at 60 m:
    # u_r(z) = -0.5 (1 - z/100); int_0^60 -u_c^2 dz = -0.25 int_0^60 (1 - z/100)^2 dz
    z = np.linspace(0.0, 100.0, 2001)
    profile = (z, np.column_stack([0.5 * (1 - z / 100), np.zeros_like(z), np.zeros_like(z)]))
    eta = np.array([0, 0, 60, 0, 0, 0.0])
    I = integrated_square_velocity(eta, np.zeros(6), np.zeros(3), profile)
    exact = -0.25 * (100 / 3) * (1 - (1 - 0.6) ** 3)
    assert I[0] == pytest.approx(exact, rel=1e-5)
    # a uniform profile gives the closed form h |u_r| u_r
    flat = (np.array([0.0, 30.0, 200.0]), np.tile([0.3, -0.1, 0.0], (3, 1)))
    np.testing.assert_allclose(
        integrated_square_velocity(eta, np.zeros(6), np.zeros(3), flat),
        [60 * -(0.3**2), 60 * 0.1**2],
    )


def test_mooring_form_is_a11_at_level_attitude() -> None:
    K = np.diag([0.3, 0.3, 0.12, 0.12, 0.0, 0.0])
    eta = np.array([12.0, -4.0, 90.0, 0.0, 0.0, 0.0])
    tau = umbilical_mooring(eta, K, (2.0, 1.0))
    np.testing.assert_allclose(tau, -K @ (eta - np.array([2.0, 1.0, 0, 0, 0, 0])))


def test_mooring_force_turns_with_the_vehicle() -> None:
    # heading east, 10 m north of the ship: the pull to the south is +y in BODY (R^T f)
    K = np.diag([0.3, 0.3, 0.0, 0.0, 0.0, 0.0])
    eta = np.array([10.0, 0.0, 0.0, 0.0, 0.0, math.pi / 2])
    tau = umbilical_mooring(eta, K, (0.0, 0.0))
    np.testing.assert_allclose(tau[:3], [0.0, 3.0, 0.0], atol=1e-12)  # f_ned = [-3, 0, 0]


def test_a_sampled_profile_integrates_a_depth_dependent_current() -> None:
    # current 0.4 m/s at the surface falling linearly to 0 at 80 m; the vehicle still at 80 m:
    # int_0^80 -(0.4 (1 - z/80))^2 dz = -0.16 * 80 / 3; 64 samples: trapezoid error ~ 1e-3
    profile = sample_current_profile(lambda z: np.array([0.4 * (1 - z / 80), 0.0, 0.0]), 80.0, 64)
    assert profile[0][0] == 0.0 and profile[0][-1] == 80.0 and profile[1].shape == (64, 3)
    eta = np.array([0, 0, 80.0, 0, 0, 0])
    I = integrated_square_velocity(eta, np.zeros(6), np.zeros(3), profile)
    assert I[0] == pytest.approx(-0.16 * 80 / 3, rel=1e-3)
