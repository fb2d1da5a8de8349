"""Thrust allocation on the Minerva layout of issue #3."""

from __future__ import annotations

import math

import numpy as np
import pytest
from harness import minerva_thrusters

from hilbench.control.reference.allocation import ThrustAllocator, thrust_configuration_matrix

# Issue #3's Minerva thrust configuration matrix (rows X Y Z K M N, thrusters 1-5)
ISSUE3_T = np.array(
    [
        [0, 0, 0, 0.985, 0.985],
        [1, 0, 0, -0.174, 0.174],
        [0, 1, 1, 0, 0],
        [0, 0.20, -0.20, 0, 0],
        [0, 0, 0, 0, 0],
        [0.166, 0, 0, 0.335, -0.335],
    ]
)


def allocator(priority: tuple[float, ...] = (1.0, 1.0, 1e4, 1e4)) -> ThrustAllocator:
    return ThrustAllocator(minerva_thrusters(), np.ones(5), np.asarray(priority))


def test_configuration_matrix_from_positions_reproduces_issue3_matrix() -> None:
    T = thrust_configuration_matrix(minerva_thrusters())
    np.testing.assert_allclose(T, ISSUE3_T, atol=1.5e-3)


def test_feasible_demand_is_met_exactly_with_least_weighted_thrust() -> None:
    a = allocator()
    tau = np.array([50.0, -20.0, 10.0, 5.0])
    result = a.allocate(tau)
    np.testing.assert_allclose(result.tau_achieved, tau, atol=1e-9)
    assert not result.saturated.any()
    # minimum-norm solution, computed independently: f = pinv(T) tau
    np.testing.assert_allclose(result.thrust, np.linalg.pinv(a.T) @ tau, atol=1e-9)


def test_weights_shift_thrust_to_the_cheaper_thruster() -> None:
    # W-weighted pseudo-inverse = W^-1/2 pinv(T W^-1/2): an independent formula
    w = np.array([1.0, 4.0, 1.0, 1.0, 1.0])
    a = ThrustAllocator(minerva_thrusters(), w, np.ones(4))
    tau = np.array([0.0, 0.0, 40.0, 0.0])
    f = a.allocate(tau).thrust
    Wm = np.diag(w**-0.5)
    np.testing.assert_allclose(f, Wm @ np.linalg.pinv(a.T @ Wm) @ tau, atol=1e-9)
    assert f[2] == pytest.approx(4 * f[1])  # f_i proportional to 1 / w_i


def test_saturation_clamps_and_keeps_the_other_dofs() -> None:
    result = allocator().allocate(np.array([2000.0, 0.0, 0.0, 0.0]))
    c10 = math.cos(math.radians(10.0))
    assert result.thrust[3] == pytest.approx(350.2) and result.thrust[4] == pytest.approx(350.2)
    assert result.tau_achieved[0] == pytest.approx(2 * 350.2 * c10)
    np.testing.assert_allclose(result.tau_achieved[1:], 0.0, atol=1e-6)
    assert result.saturated[0] and not result.saturated[1:].any()


def test_failed_thruster_gets_nothing_and_priority_keeps_heading() -> None:
    a = allocator()
    a.set_failed("4", True)
    result = a.allocate(np.array([50.0, 0.0, 0.0, 0.0]))
    assert result.thrust[3] == 0.0
    assert abs(result.tau_achieved[3]) < 0.05  # heading before position (weight 1e4)
    # with N = 0: f1 = -(N5/N1) f5, so (X, Y) = f5 (X5, Y5 + Y1 f1/f5): least squares on X, Y
    T = a.T
    k = -T[3, 4] / T[3, 0]
    x5, y5 = T[0, 4], T[1, 4] + k * T[1, 0]
    f5 = 50.0 * x5 / (x5**2 + y5**2)
    assert result.tau_achieved[0] == pytest.approx(x5 * f5, rel=1e-2)


def test_unknown_thruster_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown thruster '9'"):
        allocator().set_failed("9", True)


def test_linear_command_law_inverts_thrust() -> None:
    a = ThrustAllocator(minerva_thrusters(), np.ones(5), np.ones(4), command_law="linear")
    f = np.array([35.0, -39.0, 0.0, 350.2, -300.0])
    c = a.command(f)
    assert c["1"] == pytest.approx(35.0 / 317.5) and c["2"] == pytest.approx(-39.0 / 218.8)
    assert c["3"] == 0.0 and c["4"] == pytest.approx(1.0) and c["5"] == pytest.approx(-1.0)
    np.testing.assert_allclose(a.thrust_of_command(c), [35.0, -39.0, 0.0, 350.2, -218.8])


def test_quadratic_command_law_is_the_default() -> None:
    a = allocator()
    c = a.command(np.array([35.0, -39.0, 0.0, 0.0, 0.0]))
    assert c["1"] == pytest.approx(math.sqrt(35.0 / 317.5))
    assert c["2"] == pytest.approx(-math.sqrt(39.0 / 218.8))
    np.testing.assert_allclose(a.thrust_of_command(c), [35.0, -39.0, 0.0, 0.0, 0.0])
