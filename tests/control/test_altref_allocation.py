"""AltDP's allocation: the configuration matrix, exact delivery, clamping, priority."""

from __future__ import annotations

import numpy as np
import pytest

from hilbench.control.altref.allocation import Allocator, configuration_matrix
from tests.control.harness import minerva_thrusters

PRIORITY = np.array([1.0, 1.0, 1e6, 1e6])


def test_minerva_matrix_is_the_published_one():
    # fixtures/propulsion/minerva.yaml header, rows X Y Z N (issue #3)
    T = configuration_matrix(minerva_thrusters())
    published = np.array(
        [
            [0, 0, 0, 0.985, 0.985],
            [1, 0, 0, -0.174, 0.174],
            [0, 1, 1, 0, 0],
            [0.166, 0, 0, 0.335, -0.335],
        ]
    )
    assert pytest.approx(published, abs=2e-3) == T


def test_a_feasible_demand_is_delivered_exactly_with_the_least_thrust():
    a = Allocator(minerva_thrusters(), PRIORITY, 1e-9)
    tau = np.array([80.0, -30.0, 5.0, 6.0])
    f, delivered = a.allocate(tau)
    assert delivered == pytest.approx(tau, abs=1e-3)
    assert f == pytest.approx(np.linalg.pinv(a.T) @ tau, abs=1e-3)  # minimum norm


def test_a_saturated_thruster_is_clamped_and_the_rest_redistributed():
    a = Allocator(minerva_thrusters(), PRIORITY, 1e-9)
    tau = np.array([0.0, 250.0, 0.0, 50.0])  # lateral 318 N max: 250 N sway + yaw overloads it
    f, delivered = a.allocate(tau)
    assert f[0] <= a.f_max[0] + 1e-9
    assert np.all(f <= a.f_max + 1e-9) and np.all(f >= a.f_min - 1e-9)
    assert delivered[3] == pytest.approx(50.0, abs=1e-2)  # heading before position


def test_without_the_lateral_thruster_heading_is_kept_before_sway():
    a = Allocator(minerva_thrusters(), PRIORITY, 1e-9)
    a.healthy[0] = False
    f, delivered = a.allocate(np.array([40.0, 60.0, 10.0, 4.0]))
    assert f[0] == 0.0
    assert delivered[3] == pytest.approx(4.0, abs=1e-3)
    assert delivered[2] == pytest.approx(10.0, abs=1e-3)
    # the aft pair alone: sway comes only with surge (0.174 / 0.985), far short of 60 N
    assert abs(delivered[1]) < 30.0


def test_commands_follow_the_shaft_speed_law():
    a = Allocator(minerva_thrusters(), PRIORITY, 1e-9)
    f = np.array([a.f_max[0] / 4, 0.0, 0.0, a.f_min[3] / 9, 0.0])
    c = a.commands(f)
    assert c["1"] == pytest.approx(0.5)  # thrust c|c| T_max
    assert c["4"] == pytest.approx(-1.0 / 3.0)
