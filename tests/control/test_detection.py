"""Thruster failure detection: the thrust it expects from a command."""

from __future__ import annotations

import math

import numpy as np
import pytest
from harness import minerva_nominal

from hilbench.control.contract import ThrusterInfo
from hilbench.control.reference.allocation import ThrustAllocator
from hilbench.control.reference.config import AlarmConfig, ObserverConfig
from hilbench.control.reference.detection import ThrusterMonitor
from hilbench.control.reference.model import control_plant
from hilbench.control.reference.observer import KalmanObserver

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
