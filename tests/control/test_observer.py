"""The Kalman filter: convergence, wild-point gate, exact fusion of late measurements."""

from __future__ import annotations

import numpy as np
import pytest
from harness import minerva_nominal

from hilbench.control.reference.config import ObserverConfig
from hilbench.control.reference.model import control_plant
from hilbench.control.reference.observer import (
    HEADING_AND_RATE,
    LINEAR_VELOCITY,
    POSITION,
    KalmanObserver,
    Observation,
    U,
)

SIGMA = 0.3


def observer() -> KalmanObserver:
    kf = KalmanObserver(control_plant(minerva_nominal()), ObserverConfig())
    kf.start(0.0, np.array([5.0, -3.0, 50.0] + [0.0] * 9), np.array([25.0] * 3 + [0.1] * 9))
    return kf


def position(t: float, z: np.ndarray, gate: float | None = 13.8) -> Observation:
    return Observation("position", t, POSITION, z, np.eye(2) * SIGMA**2, gate)


def still(t: float) -> list[Observation]:
    return [
        Observation("velocity", t, LINEAR_VELOCITY, np.zeros(3), np.eye(3) * 1e-4),
        Observation("heading", t, HEADING_AND_RATE, np.zeros(2), np.eye(2) * 1e-4),
    ]


def test_converges_to_a_vessel_at_rest_from_noisy_fixes() -> None:
    rng = np.random.default_rng(3)
    kf = observer()
    for k in range(200):  # 200 s of 1 Hz fixes of a vessel at rest at the origin
        for o in still(float(k)):
            kf.fuse(o)
        kf.fuse(position(float(k) + 0.5, rng.normal(0, SIGMA, 2), gate=None))
    # the error is that of a mean over many fixes: well below one fix's 0.3 m
    assert np.hypot(*kf.eta4[:2]) < 0.1
    assert kf.position_std() < SIGMA


def test_wild_point_is_rejected_and_leaves_the_estimate() -> None:
    kf = observer()
    for k in range(30):
        for o in still(float(k)):
            kf.fuse(o)
        kf.fuse(position(float(k) + 0.5, np.zeros(2)))
    before = kf.eta4.copy()
    assert not kf.fuse(position(30.5, np.array([15.0, -8.0])))
    assert kf.last_innovation["position"].d2 > 13.8
    np.testing.assert_allclose(kf.eta4[:2], before[:2], atol=1e-3)  # only prediction moved it
    assert kf.fuse(position(31.5, np.array([0.1, 0.0])))


def test_a_late_fix_gives_the_same_estimate_as_an_on_time_one() -> None:
    rng = np.random.default_rng(5)
    obs: list[Observation] = []
    for k in range(40):
        t = 0.1 * k
        obs.append(
            Observation("velocity", t, LINEAR_VELOCITY, rng.normal(0.1, 0.01, 3), np.eye(3) * 1e-4)
        )
        if k % 10 == 5:
            obs.append(position(t, rng.normal(0.1 * t, SIGMA, 2), gate=None))
    on_time, late = observer(), observer()
    for o in obs:
        on_time.fuse(o)
    # the same fixes, each arriving 1 s after it was measured
    for o in sorted(obs, key=lambda o: o.t + (1.0 if o.kind == "position" else 0.0)):
        late.fuse(o)
    for kf in (on_time, late):
        kf.predict_to(6.0)
    np.testing.assert_allclose(late.x, on_time.x, atol=1e-10)
    np.testing.assert_allclose(late.P, on_time.P, atol=1e-10)


def test_dead_reckoning_integrates_the_dvl_velocity() -> None:
    kf = observer()
    kf.x[:3] = 0.0
    for k in range(600):  # 60 s at 0.2 m/s surge, heading north, no position fixes
        t = 0.1 * k
        kf.fuse(
            Observation("velocity", t, LINEAR_VELOCITY, np.array([0.2, 0, 0]), np.eye(3) * 1e-4)
        )
        kf.fuse(Observation("heading", t, HEADING_AND_RATE, np.zeros(2), np.eye(2) * 1e-4))
    assert abs(kf.eta4[0] - 0.2 * 59.9) < 0.3


def test_jacobian_matches_finite_differences() -> None:
    kf = observer()
    kf.attitude = (0.05, 0.2)  # rolled and trimmed nose up
    x = np.array([1.0, 2.0, 50.0, 0.7, 0.3, -0.1, 0.05, 0.02, 20.0, -15.0, 3.0, 1.0])
    tau = np.array([10.0, -5.0, 2.0, 1.0])
    h = 1e-6
    for f, F in ((kf.f, kf.F), (kf.f_readable, kf.F_readable)):  # compiled, and its oracle
        numeric = np.column_stack(
            [(f(x + h * e, tau) - f(x - h * e, tau)) / (2 * h) for e in np.eye(12)]
        )
        np.testing.assert_allclose(F(x), numeric, atol=1e-6)


def test_without_velocity_aiding_the_velocity_noise_is_q_force_unaided() -> None:
    # from P = 0 a short prediction adds Qc dt: (q / m)^2 dt on u, so the ratio of the two
    # is (q_force_unaided / q_force)^2 in surge, (60 / 20)^2 = 9 by default
    grown = []
    for aided in (True, False):
        kf = observer()
        kf.start(0.0, np.zeros(12), np.zeros(12))
        kf.velocity_aided = aided
        kf.predict_to(0.01)
        grown.append(kf.P[U, U])
    cfg = ObserverConfig()
    expected = (cfg.q_force_unaided[0] / cfg.q_force[0]) ** 2
    assert expected == 9.0
    assert grown[1] / grown[0] == pytest.approx(expected, rel=1e-3)
    m_u = float(observer().plant.m[0])
    assert grown[0] == pytest.approx((cfg.q_force[0] / m_u) ** 2 * 0.01, rel=1e-3)
