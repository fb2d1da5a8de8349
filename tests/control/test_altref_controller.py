"""AltDP's PID: pole placement and conditional integration with a bounded integral."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hilbench.control.altref.config import Controller
from hilbench.control.altref.controller import PidController, pole_placement_gains

M = np.array([753.0, 762.0, 786.0, 107.3])  # Minerva M_RB + M_A diagonal (A.1, A.2)
D_L = np.array([29.0, 41.0, 254.0, 0.2])  # A.4
D_NL = np.array([292.0, 584.0, 635.0, 1.0])


def test_gains_place_the_three_poles():
    omega, zeta, share = np.array([0.25, 0.3, 0.4, 0.8]), 0.9, 0.25
    Kp, Kd, Ki = pole_placement_gains(M, D_L, omega, zeta, share)
    for i in range(4):
        # M s^3 + (D_L + Kd) s^2 + Kp s + Ki = 0 has roots -a and -zeta w +- j w sqrt(1 - zeta^2)
        roots = np.sort_complex(np.roots([M[i], D_L[i] + Kd[i], Kp[i], Ki[i]]))
        w, a = omega[i], share * omega[i]
        expected = np.sort_complex(
            np.array(
                [
                    -a,
                    complex(-zeta * w, w * math.sqrt(1 - zeta**2)),
                    complex(-zeta * w, -w * math.sqrt(1 - zeta**2)),
                ]
            )
        )
        assert roots == pytest.approx(expected, abs=1e-9)


def make() -> PidController:
    capacity = np.array([431.0, 275.0, 438.0, 230.0])
    return PidController(Controller(), M, D_L, D_NL, capacity, 5.0)


def test_the_integral_force_never_exceeds_its_bound():
    pid = make()
    e = np.array([1.0, 0.0, 0.5, 0.05])  # inside the zone, for a long time
    for _ in range(20000):
        pid.integrate(e, 0.0, 0.1, np.zeros(4, bool), None)
    f = pid.integral_force(0.0)
    assert np.all(np.abs(f) <= pid.bound + 1e-9)
    # in NED the integral turns with the vehicle: the smaller horizontal bound holds its norm
    assert abs(f[0]) == pytest.approx(min(pid.bound[0], pid.bound[1]))  # it did reach it


def test_no_integration_outside_the_zone_or_into_a_shortfall():
    pid = make()
    outside = np.array([5.0, 0.0, 0.0, 0.0])  # 5 m > 4 m zone
    pid.integrate(outside, 0.0, 1.0, np.zeros(4, bool), None)
    assert pid.z[0] == 0.0
    pid.unmet = np.array([-10.0, 0.0, 0.0, 0.0])  # surge demand -Kp e not delivered
    pid.integrate(np.array([1.0, 0.0, 0.0, 0.0]), 0.0, 1.0, np.zeros(4, bool), None)
    assert pid.z[0] == 0.0
    back = np.array([-1.0, 0.0, 0.0, 0.0])  # unwinding is allowed
    pid.integrate(back, 0.0, 1.0, np.zeros(4, bool), None)
    assert pid.z[0] == pytest.approx(-1.0 * (1 - (1.0 / 4.0) ** 2))  # tapered by the 4 m zone


def test_buoyancy_is_fed_forward_in_heave():
    pid = make()
    zero = np.zeros(4)
    tau, _ = pid.law(np.array([0, 0, 100.0, 0]), zero, np.array([0, 0, 100.0, 0]), zero, zero)
    assert tau == pytest.approx([0.0, 0.0, 5.0, 0.0])  # B - W = 5 N: push down


def test_the_heading_error_is_taken_the_short_way():
    pid = make()
    zero = np.zeros(4)
    eta = np.array([0.0, 0.0, 0.0, math.radians(355.0)])
    _, e = pid.law(eta, zero, np.array([0.0, 0.0, 0.0, math.radians(5.0)]), zero, zero)
    assert e[3] == pytest.approx(math.radians(-10.0))


def test_during_a_move_only_the_error_across_the_motion_is_integrated():
    pid = make()
    moving = np.array([True, True, False, False])
    north = np.array([1.0, 0.0])  # moving north, heading east: level x is east
    pid.integrate(np.array([0.5, -1.0, 0.0, 0.0]), math.pi / 2, 1.0, moving, north)
    # level (x = east 0.5, y = starboard = south -1.0) is NED (north 1.0, east 0.5): the lag
    # north is not integrated, the 0.5 m east (a cross current) is, tapered by its 4 m zone
    assert pid.z[0] == pytest.approx(0.0, abs=1e-12)
    assert pid.z[1] == pytest.approx(0.5 * (1 - (0.5 / 4.0) ** 2))
