"""Reference model and path following."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hilbench.control.reference.guidance import PathFollower, ReferenceModel3, lawnmower


def model(omega: float = 0.25) -> ReferenceModel3:
    return ReferenceModel3(
        np.full(4, omega),
        np.ones(4),
        np.array([0.5, 0.5, 0.3, 0.2]),
        np.array([0.1, 0.1, 0.1, 0.05]),
    )


def test_step_response_is_the_critically_damped_third_order_one() -> None:
    # zeta = 1: eta_d / r = w^3 / (s + w)^3, step response 1 - e^(-wt) (1 + wt + (wt)^2 / 2)
    w, step = 0.25, 0.05  # small enough to stay clear of the saturations
    ref = model(w)
    for k in range(1, 401):
        d = ref.step(np.array([step, 0, 0, 0]), 0.1)
        if k % 100 == 0:
            wt = w * k * 0.1
            expected = step * (1 - math.exp(-wt) * (1 + wt + wt**2 / 2))
            assert d.eta[0] == pytest.approx(expected, abs=1e-3 * step)  # Euler at 0.02 s


def test_large_step_respects_speed_and_acceleration_limits() -> None:
    ref = model()
    speeds, accels = [], []
    for _ in range(1500):
        d = ref.step(np.array([30.0, 40.0, 0, 0]), 0.1)
        speeds.append(math.hypot(d.eta_dot[0], d.eta_dot[1]))
        accels.append(abs(d.eta_ddot[0]))
    assert max(speeds) <= 0.5 + 1e-9 and max(accels) <= 0.1 + 1e-9
    assert d.eta[:2] == pytest.approx([30.0, 40.0], abs=0.01)


def test_heading_goes_the_short_way_round() -> None:
    ref = model()
    ref.reset(np.array([0, 0, 0, math.radians(10.0)]))
    for _ in range(20):
        d = ref.step(np.array([0, 0, 0, math.radians(350.0)]), 0.1)
    assert d.eta_dot[3] < 0  # turning to port, through north


def test_lawnmower_waypoints() -> None:
    pts = lawnmower((0.0, 0.0, 30.0), 0.0, 20.0, 5.0, 3)
    assert pts == [(0, 0, 30), (20, 0, 30), (20, 5, 30), (0, 5, 30), (0, 10, 30), (20, 10, 30)]


def test_los_heading_and_cross_track_sign() -> None:
    wp = [np.array([0.0, 0.0, 10.0]), np.array([100.0, 0.0, 10.0])]
    path = PathFollower(wp, 0.3, lookahead=5.0, acceptance_radius=1.0)
    # 5 m to starboard (east) of a northbound leg: e = +Delta, steer 45 deg to port
    assert path.cross_track_error(np.array([10.0, 5.0])) == pytest.approx(5.0)
    _, velocity, psi_d = path.step(np.array([0.0, 5.0, 10.0, 0.0]), 0.1)
    assert psi_d == pytest.approx(-math.pi / 4)
    assert velocity[:2] == pytest.approx([0.3, 0.0])


def test_path_switches_legs_and_finishes() -> None:
    wp = [np.array([0.0, 0.0, 10.0]), np.array([3.0, 0.0, 10.0]), np.array([3.0, 3.0, 12.0])]
    path = PathFollower(wp, 1.0, lookahead=5.0, acceptance_radius=1.0)
    eta = np.array([0.0, 0.0, 10.0, 0.0])
    legs = set()
    for _ in range(100):  # 6 m at 1 m/s: done within 10 s
        pos, _, _ = path.step(eta, 0.1)
        eta = np.array([*pos, 0.0])  # the vessel sits on the desired point
        legs.add(path.leg)
    assert legs == {0, 1}
    assert path.finished and pos == pytest.approx([3.0, 3.0, 12.0])


def test_float_step_is_the_readable_step_to_the_last_bit() -> None:
    # step() is step_readable() unrolled to floats: the same operations in the same order,
    # through both saturations (a 50 m, 90 deg move) and back inside them
    fast, readable = model(0.4), model(0.4)
    for ref in (fast, readable):
        ref.reset(np.array([1.0, -2.0, 30.0, math.radians(350.0)]))
    for k in range(600):
        r = np.array([40.0, 30.0, 35.0, math.radians(80.0)]) if k < 400 else np.zeros(4)
        a, b = fast.step(r, 0.1), readable.step_readable(r, 0.1)
        for x, y in ((a.eta, b.eta), (a.eta_dot, b.eta_dot), (a.eta_ddot, b.eta_ddot)):
            assert x.tolist() == y.tolist()
    assert max(abs(fast.v[0]), abs(fast.a[0])) > 0  # it moved
