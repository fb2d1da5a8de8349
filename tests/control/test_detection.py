"""Thruster failure detection: the thrust it expects from a command."""

from __future__ import annotations

import math

import numpy as np
import pytest
from harness import minerva_nominal

from hilbench.control.contract import ThrusterInfo
from hilbench.control.reference.allocation import ThrustAllocator
from hilbench.control.reference.config import AlarmConfig, ObserverConfig
from hilbench.control.reference.detection import K_OBSERVER, SETTLE_TIME, ThrusterMonitor
from hilbench.control.reference.model import control_plant
from hilbench.control.reference.observer import KalmanObserver, U

THRUSTER = ThrusterInfo("1", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 100.0, 80.0)


def monitor(time_constant: float) -> ThrusterMonitor:
    allocator = ThrustAllocator((THRUSTER,), np.ones(1), np.ones(4))
    cfg = AlarmConfig(thruster_time_constant=time_constant)
    return ThrusterMonitor(allocator, control_plant(minerva_nominal()), cfg)


def test_delivered_command_follows_a_first_order_lag() -> None:
    m = monitor(0.3)
    assert m.delivered(0.1, {"1": 0.0})["1"] == 0.0
    # a step to 1: after n periods of 0.1 s, c = 1 - exp(-0.1 n / 0.3)
    for _ in range(3):
        c = m.delivered(0.1, {"1": 1.0})["1"]
    assert c == pytest.approx(1.0 - math.exp(-1.0))


def test_without_a_time_constant_the_command_is_delivered_at_once() -> None:
    m = monitor(0.0)
    m.delivered(0.1, {"1": 0.0})
    assert m.delivered(0.1, {"1": 0.7})["1"] == 0.7


def test_water_track_residual_is_the_thrust_the_relative_flow_does_not_absorb() -> None:
    # Steady in the water at u_r = 0.2 m/s with full forward command (100 N expected): the
    # relative-velocity model says M nu_r_dot = tau - D(nu_r) nu_r, so a vessel that does not
    # accelerate is missing tau - D(nu_r) nu_r in surge: r_surge -> -(100 - D(0.2)).
    m = monitor(0.0)
    plant = m.plant
    observer = KalmanObserver(plant, ObserverConfig())
    nu_r = np.array([0.2, 0.0, 0.0, 0.0])
    for k in range(300):  # 30 s: the residual's 1 s lag has settled
        m.update(0.1 * k, 0.1, {"1": 1.0}, observer, nu_r=nu_r)
    expected = -(100.0 - float(plant.damping(nu_r)[0]))
    assert m.r[0] == pytest.approx(expected, rel=1e-6)


DT = 0.1


def run_for(
    m: ThrusterMonitor,
    observer: KalmanObserver,
    t0: float,
    seconds: float,
    command: float,
    **flags: bool,
) -> float:
    """Periods of DT from t0 with one command; returns the time reached."""
    steps = round(seconds / DT)
    for k in range(steps):
        m.update(t0 + k * DT, DT, {"1": command}, observer, **flags)
    return t0 + steps * DT


@pytest.mark.parametrize(
    ("flags", "declared"),
    [
        ({}, {"1"}),
        ({"velocity_aided": False}, set()),  # nu_hat is the model's: no evidence
        ({"engaged": False}, set()),  # idle or manual: no evidence
        ({"manoeuvring": True}, set()),
    ],
)
def test_a_thruster_that_gives_nothing_is_declared_only_on_aided_velocity_in_closed_loop(
    flags: dict[str, bool], declared: set[str]
) -> None:
    # At rest after the settling time, full forward command (100 N expected), and nu_hat does
    # not move: the whole thrust is missing, alpha -> 1. Only with a measured velocity and the
    # loop closed is that evidence.
    m = monitor(0.0)
    observer = KalmanObserver(m.plant, ObserverConfig())
    t = run_for(m, observer, 0.0, SETTLE_TIME + 5.0, 0.0, **flags)
    run_for(m, observer, t, 10.0, 1.0, **flags)
    assert m.detected == declared
    if declared:
        assert m.alpha[0] == pytest.approx(1.0, abs=0.05)


def test_the_momentum_starts_again_when_bottom_track_returns() -> None:
    # Back on bottom track the observer's nu_hat jumps from its model's 0 to the measured
    # u = 0.3 m/s. Taken as momentum, M (nu+ - nu-) would read K_o m_u 0.3 ~ 226 N of force in
    # one period. Started again at the new velocity, the first residual is only the drag the
    # model gives a steady 0.3 m/s, K_o D(0.3) dt (the integral of -D(nu) nu over one period).
    m = monitor(0.0)
    observer = KalmanObserver(m.plant, ObserverConfig())
    t = run_for(m, observer, 0.0, 30.0, 0.0)
    t = run_for(m, observer, t, 10.0, 0.0, velocity_aided=False)
    observer.x[U] = 0.3
    m.update(t, DT, {"1": 0.0}, observer, velocity_aided=True)
    nu = np.array([0.3, 0.0, 0.0, 0.0])
    assert m.r[0] == pytest.approx(K_OBSERVER * float(m.plant.damping(nu)[0]) * DT, rel=1e-9)
    assert K_OBSERVER * float(m.plant.m[0]) * 0.3 > 200.0  # what it would have read
