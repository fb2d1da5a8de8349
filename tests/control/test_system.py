"""ReferenceDP's commands, modes and alarms, stepped by hand (no plant)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from harness import minerva_config

from hilbench.control.contract import ControlInput, OperatorCommand
from hilbench.control.reference import ReferenceDP
from hilbench.sensors.messages import DepthReading, DvlReading, HipapFix, ImuReading


def messages(t: float, north: float = 0.0, heading: float = 0.0) -> tuple:
    turns = math.floor(heading / (2 * math.pi))
    return (
        ImuReading(
            "imu",
            t,
            t,
            True,
            heading % (2 * math.pi),
            turns,
            heading - 2 * math.pi * turns,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ),
        DvlReading("dvl", t, t, True, True, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        DepthReading("pressure", t, t, True, 0.0, 50.0),
        HipapFix("hipap", t, t, True, "B01", 0, 0, 0, 0, 50.4, north + 0.01 * t, 0.0, 0.2, t),
    )


def started(parameters: dict | None = None) -> ReferenceDP:
    cs = ReferenceDP()
    cs.reset(minerva_config(parameters))
    cs.step(ControlInput(0.0, messages(0.0)))
    return cs


def test_holds_its_first_fix_and_reports_status() -> None:
    cs = started()
    out = cs.step(ControlInput(0.1, messages(0.1)))
    assert out.status.mode == "dp"
    assert out.status.eta_hat[2] == pytest.approx(50.0 - 0.0, abs=0.01)
    assert set(out.thruster_commands) == {"1", "2", "3", "4", "5"}
    assert all(-1.0 <= c <= 1.0 for c in out.thruster_commands.values())
    assert out.status.signals["desired.depth"] == pytest.approx(50.0, abs=0.01)
    # every alarm is declared from the start, all inactive
    assert {"hipap_lost", "sensor_lost_dvl", "thruster_failure_5"} <= set(out.status.alarms)
    assert not any(out.status.alarms.values())


def test_idle_gives_zero_thrust() -> None:
    cs = started()
    out = cs.step(ControlInput(0.1, messages(0.1), (OperatorCommand("mode", {"mode": "idle"}),)))
    assert out.status.mode == "idle"
    assert all(c == 0.0 for c in out.thruster_commands.values())


def test_a_silent_dvl_is_lost_after_three_periods() -> None:
    cs = started()
    t, out = 0.0, None
    while t < 1.2:  # DVL at 5 Hz: lost after max(1 s, 3 / 5 Hz) = 1 s
        t = round(t + 0.1, 1)
        out = cs.step(ControlInput(t, tuple(m for m in messages(t) if m.sensor != "dvl")))
        lost = out.status.alarms["sensor_lost_dvl"]
        assert lost == (t > 1.0)
    assert out is not None and out.status.mode == "dp"  # DVL alone is no position reference


def test_power_limit_alarm() -> None:
    cs = started({"alarms": {"power_limit": 100.0, "thruster_rated_power": 1500.0}})
    far = OperatorCommand("setpoint", {"north": 200.0})
    out = None
    for k in range(1, 300):
        out = cs.step(ControlInput(0.1 * k, messages(0.1 * k), (far,) if k == 1 else ()))
    assert out is not None
    power = sum(1500.0 * abs(c) ** 3 for c in out.thruster_commands.values())
    assert out.status.alarms["power_limit"] == (power > 100.0) and power > 100.0


def test_unknown_commands_and_modes_are_refused() -> None:
    cs = started()
    with pytest.raises(ValueError, match="unknown operator command 'dance'"):
        cs.step(ControlInput(0.1, (), (OperatorCommand("dance"),)))
    with pytest.raises(ValueError, match="unknown mode 'auto'"):
        cs.step(ControlInput(0.2, (), (OperatorCommand("mode", {"mode": "auto"}),)))


def test_parameter_command_retunes_without_losing_state() -> None:
    cs = started()
    cmd = OperatorCommand("parameter", {"name": "controller.bandwidth.3", "value": 1.0})
    cs.step(ControlInput(0.1, messages(0.1), (cmd,)))
    assert cs.controller.gains.Kp[3] == pytest.approx((50.3 + 57.0) * 1.0**2)  # Kp = M w^2
    assert "position" in cs.known


def test_non_finite_readings_are_ignored() -> None:
    cs = started()
    bad = HipapFix("hipap", 0.1, 0.1, True, "B01", 0, 0, 0, 0, 50, math.nan, 0.0, 0.2, 0.1)
    out = cs.step(ControlInput(0.1, (bad,)))
    assert np.isfinite(out.status.eta_hat).all()


def test_heading_crossing_north_stays_continuous() -> None:
    cs = started()
    out = None
    for k in range(1, 40):  # the compass turns through north: 359.5 deg -> 0.5 deg
        psi = math.radians(-0.5 + 0.025 * k) if k > 20 else math.radians(-0.5)
        out = cs.step(ControlInput(0.1 * k, messages(0.1 * k, heading=psi)))
    assert out is not None
    assert abs(out.status.eta_hat[5]) < math.radians(1.0)  # no 360 deg jump


def test_without_unwrapping_the_estimate_jumps_across_north() -> None:
    cs = started({"signal": {"unwrap_heading": False}})
    out = None
    for k in range(1, 40):
        psi = math.radians(-0.5 + 0.025 * k) if k > 20 else math.radians(-0.5)
        out = cs.step(ControlInput(0.1 * k, messages(0.1 * k, heading=psi)))
    assert out is not None
    assert abs(out.status.eta_hat[5]) > math.radians(30.0)
