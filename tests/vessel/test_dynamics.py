"""The readable oracle (dynamics.py) against the physics it writes down."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from hilbench.frames import J
from hilbench.vessel import kernel
from hilbench.vessel.dynamics import (
    M_RB_from_mass,
    PlantModel,
    coriolis_from_inertia,
    coriolis_rigid_body_newton_euler,
    current_body,
    current_body_derivative,
    kirkeby_linear_damping,
    restoring,
    restoring_from_forces,
    rk4_step,
    wave_convective_acceleration,
    wave_kinematics,
)
from hilbench.vessel.params import Damping, load_vessel

RNG = np.random.default_rng(20140601)


def random_nu() -> np.ndarray:
    return RNG.uniform(-1.0, 1.0, 6)


@pytest.mark.parametrize("name", ["minerva-kirkeby-master", "sf30k-berg"])
def test_C_RB_and_C_A_are_skew_symmetric(name: str) -> None:
    v = load_vessel(name)
    for _ in range(5):
        nu = random_nu()
        for M in (v.M_RB_matrix(), v.M_A_matrix()):
            C = coriolis_from_inertia(M, nu)
            np.testing.assert_allclose(C, -C.T, atol=1e-12)


def test_C_RB_nu_equals_the_newton_euler_form() -> None:
    # a CoG off every axis and a full inertia tensor, so no term can hide behind a zero
    m, r_g = 300.0, np.array([0.05, -0.03, 0.11])
    I_b = np.array([[90.0, -2.0, 3.0], [-2.0, 110.0, 1.5], [3.0, 1.5, 60.0]])
    M_RB = M_RB_from_mass(m, r_g, I_b)
    for _ in range(5):
        nu = random_nu()
        np.testing.assert_allclose(
            coriolis_from_inertia(M_RB, nu) @ nu,
            coriolis_rigid_body_newton_euler(m, r_g, I_b, nu),
            rtol=1e-12,
            atol=1e-12,
        )


def test_eq_3_9_matches_the_printed_master_matrix() -> None:
    v = load_vessel("minerva-kirkeby-master")
    I_b = v.M_RB_matrix()[3:, 3:]
    np.testing.assert_allclose(M_RB_from_mass(460.0, np.array([0, 0, 0.12]), I_b), v.M_RB_matrix())


def test_restoring_eq_4_6_equals_weight_and_buoyancy_rotated_into_body() -> None:
    r_g, r_b = np.array([0.02, -0.01, 0.12]), np.array([0.08, 0.01, -0.2])
    for _ in range(5):
        eta = np.concatenate([RNG.uniform(-5, 5, 3), RNG.uniform(-0.6, 0.6, 3)])
        np.testing.assert_allclose(
            restoring(eta, 4500.0, 4600.0, r_g, r_b),
            restoring_from_forces(eta, 4500.0, 4600.0, r_g, r_b),
            atol=1e-9,
        )


def test_restoring_reduces_to_eq_3_12_on_the_z_axis() -> None:
    W, B, zg, zb = 4512.6, 4517.6, 0.12, -0.15
    phi, theta = 0.1, -0.2
    eta = np.array([0, 0, 10, phi, theta, 1.0])
    expected = [
        (W - B) * math.sin(theta),
        -(W - B) * math.cos(theta) * math.sin(phi),
        -(W - B) * math.cos(theta) * math.cos(phi),
        (zg * W - zb * B) * math.cos(theta) * math.sin(phi),
        (zg * W - zb * B) * math.sin(theta),
        0.0,
    ]
    np.testing.assert_allclose(
        restoring(eta, W, B, np.array([0, 0, zg]), np.array([0, 0, zb])), expected, atol=1e-12
    )


def test_current_in_body_turns_against_the_yaw_rate() -> None:
    # a current constant in NED seen from a turning vehicle: d/dt (R^T v_c) = -omega x nu_c
    eta, nu = np.array([0, 0, 10, 0.1, -0.05, 0.4]), np.array([0, 0, 0, 0.02, -0.03, 0.2])
    v_c = np.array([0.3, -0.2, 0.01])
    dt = 1e-6
    # eta advanced by the Euler-angle kinematics (eq. 3.3)
    eta2 = eta + dt * (J(eta) @ nu)
    numeric = (current_body(eta2, v_c) - current_body(eta, v_c)) / dt
    np.testing.assert_allclose(
        current_body_derivative(nu, current_body(eta, v_c)), numeric, atol=1e-6
    )


def test_kirkeby_a5_fades_with_speed_and_is_asymmetric_in_surge() -> None:
    D_L, d = np.diag([29.0, 41, 254, 34, 59, 0.2]), np.array([292.0, 584, 635, 84, 148, 1])
    for u in (0.05, 0.5, -0.5):
        nu_r = np.array([u, -0.3, 0.1, 0.02, 0.0, 0.1])
        out = kirkeby_linear_damping(D_L, d, nu_r)
        c = 2.0 if u > 0 else 1.0
        assert out[0] == pytest.approx(0.8 * 292 * math.exp(-c * u * u) * u)
        assert out[1] == pytest.approx(0.5 * 584 * math.exp(-8 * 0.09) * -0.3)
        np.testing.assert_allclose(out[2:], (D_L @ nu_r)[2:])


def test_wave_acceleration_is_the_time_derivative_of_the_velocity() -> None:
    waves = SimpleNamespace(
        amplitude=np.array([1.0, 0.3]),
        omega=np.array([2 * math.pi / 5, 1.1]),
        k=np.array([(2 * math.pi / 5) ** 2 / 9.81, 1.1**2 / 9.81]),
        direction=np.array([0.3, 2.0]),
        phase=np.array([0.1, 1.7]),
    )
    t, dt = 3.2, 1e-6
    v1, a1 = wave_kinematics(waves, t, 4.0, -2.0, 3.0)
    v2, _ = wave_kinematics(waves, t + dt, 4.0, -2.0, 3.0)
    np.testing.assert_allclose((v2 - v1) / dt, a1, atol=1e-5)
    # one component: speed omega a e^{-k d} along its direction
    one = SimpleNamespace(**{k: v[:1] for k, v in vars(waves).items()})
    v, _ = wave_kinematics(one, 0.0, 0.0, 0.0, 3.0)
    amplitude = one.omega[0] * one.amplitude[0] * math.exp(-one.k[0] * 3.0)
    assert math.hypot(*v) == pytest.approx(amplitude)
    assert math.atan2(v[1], v[0]) == pytest.approx(0.3)  # cos(theta) > 0 at theta = phase


def test_kinetic_energy_is_conserved_without_damping_restoring_or_forces() -> None:
    # d/dt (1/2 nu^T M nu) = -nu^T C(nu) nu = 0 by skew-symmetry (eq. 3.6); RK4 keeps it.
    # Run on the compiled kernel (equal to the oracle, test_kernel.py) for speed.
    v = load_vessel("sf30k-berg")
    zero6 = np.zeros(6)
    P = kernel.pack_params(
        v.M_RB_matrix(),
        v.M_A_matrix(),
        np.zeros((6, 6)),
        zero6,
        0.0,
        0.0,
        v.r_g,
        v.r_b,
        0.0,
        Damping(D_L=((0.0,) * 6,) * 6, D_NL=(0.0,) * 6),
        None,
    )
    M = v.M_RB_matrix() + v.M_A_matrix()
    Minv = np.linalg.inv(M)
    x0 = np.concatenate([[0, 0, 50, 0.05, -0.05, 0.2], [0.3, -0.2, 0.1, 0.03, -0.02, 0.2]])
    x = x0.copy()

    def energy(x: np.ndarray) -> float:
        return 0.5 * float(x[6:] @ M @ x[6:])

    e0, h = energy(x), 0.02
    out, forces, nu_dot = np.empty(12), np.empty((2, kernel.N_TERMS, 6)), np.empty(6)
    no_waves, no_profile = np.zeros((5, 0)), np.zeros((0, 4))
    for i in range(round(100 / h)):
        status = kernel.rk4_step(
            x,
            i * h,
            h,
            zero6,
            np.zeros(3),
            no_waves,
            0.0,
            0.0,
            no_profile,
            P,
            Minv,
            out,
            forces,
            nu_dot,
        )
        assert status == kernel.OK  # stays clear of 90 deg pitch (it reaches 77 deg)
        x = out.copy()
    assert abs(energy(x) - e0) / e0 < 1e-6
    assert np.abs(x[9:]).max() > 0.05  # still tumbling: the test exercised C(nu)
    # the oracle conserves it too (shorter run: it is slow)
    model = PlantModel(
        M_RB=v.M_RB_matrix(),
        M_A=v.M_A_matrix(),
        D_L=np.zeros((6, 6)),
        D_NL=zero6,
        W=0.0,
        B=0.0,
        r_g=v.r_g,
        r_b=v.r_b,
        displaced_volume=0.0,
    )
    y = x0.copy()
    for i in range(round(10 / h)):
        y, _ = rk4_step(model, y, i * h, h, zero6, np.zeros(3))
    assert abs(energy(y) - e0) / e0 < 1e-7


def test_convective_acceleration_is_velocity_dot_the_numerical_gradient() -> None:
    waves = SimpleNamespace(
        amplitude=np.array([1.0, 0.5]),
        omega=np.array([1.2566, 0.8]),
        k=np.array([1.2566**2 / 9.81, 0.8**2 / 9.81]),
        direction=np.array([0.4, -2.0]),
        phase=np.array([0.3, 2.0]),
    )
    t, p = 1.7, np.array([3.0, -1.0, 4.0])
    v, _ = wave_kinematics(waves, t, *p)
    eps = 1e-6
    grad = np.zeros((3, 3))
    for j in range(3):
        dp = np.zeros(3)
        dp[j] = eps
        grad[:, j] = (
            wave_kinematics(waves, t, *(p + dp))[0] - wave_kinematics(waves, t, *(p - dp))[0]
        ) / (2 * eps)
    np.testing.assert_allclose(wave_convective_acceleration(waves, t, *p), grad @ v, atol=1e-8)
