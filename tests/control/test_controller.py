"""The PID controller and the configuration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from harness import minerva_nominal

from hilbench.control.reference.config import (
    ControllerConfig,
    ReferenceDPConfig,
    config_from_parameters,
    tuning_for_model,
    with_parameter,
)
from hilbench.control.reference.controller import PidController, pole_placement_gains
from hilbench.control.reference.guidance import Desired
from hilbench.control.reference.model import control_plant
from hilbench.yamlload import InputError

PLANT = control_plant(minerva_nominal())


def pid(**kw: object) -> PidController:
    cfg = ControllerConfig.model_validate(kw)
    return PidController(PLANT, cfg, pole_placement_gains(PLANT, cfg))


def at(eta: list[float]) -> Desired:
    return Desired(np.array(eta), np.zeros(4), np.zeros(4))


def test_pole_placement_gains() -> None:
    g = pole_placement_gains(PLANT, ControllerConfig())
    m_surge = 460.0 + 293.0  # M_RB + M_A (A.1, A.2)
    assert g.Kp[0] == pytest.approx(m_surge * 0.3**2)
    assert g.Kd[0] == pytest.approx(2 * 0.9 * 0.3 * m_surge - 29.0)
    assert g.Ki[3] == pytest.approx((50.3 + 57.0) * 0.8**3 / 10.0)


def test_heading_error_is_taken_across_north() -> None:
    c = pid()
    tau = c.step(
        np.array([0, 0, 50, math.radians(359.0)]),
        np.zeros(4),
        at([0, 0, 50, math.radians(1.0)]),
        0.1,
    )
    assert c.last_error[3] == pytest.approx(math.radians(-2.0))
    assert tau[3] > 0  # turn to starboard, the short way


def test_buoyancy_feedforward_pushes_a_light_vehicle_down() -> None:
    tau = pid().step(np.array([0, 0, 50, 0.0]), np.zeros(4), at([0, 0, 50, 0.0]), 0.1)
    assert tau[2] == pytest.approx(5.0)  # B - W = 5 N (A.1.1)
    np.testing.assert_allclose(tau[[0, 1, 3]], 0.0)


def test_position_error_acts_in_body() -> None:
    # 1 m north of the setpoint, heading east: south is to starboard (+sway)
    c = pid(Ki=(0.0, 0.0, 0.0, 0.0))
    tau = c.step(np.array([1.0, 0, 50, math.pi / 2]), np.zeros(4), at([0, 0, 50, math.pi / 2]), 0.1)
    assert tau[0] == pytest.approx(0.0, abs=1e-9)
    assert tau[1] == pytest.approx(c.gains.Kp[1])


def test_anti_windup_bounds_and_freezes_the_integral() -> None:
    c = pid()
    c.saturated = np.array([True, True, False, False])
    for _ in range(3000):  # 300 s, 5 m off, allocation saturated in surge
        c.step(np.array([5.0, 0, 50, 0.0]), np.zeros(4), at([0, 0, 50, 0.0]), 0.1)
    assert abs(c.gains.Ki[0] * c.z[0]) <= 150.0 + 1e-9
    assert c.z[0] == 0.0  # never integrated into the saturation
    c.saturated[:] = False
    c.step(np.array([5.0, 0, 50, 0.0]), np.zeros(4), at([0, 0, 50, 0.0]), 0.1)
    assert c.z[0] == pytest.approx(0.5)


def test_without_anti_windup_the_integral_grows() -> None:
    c = pid(anti_windup=False)
    c.saturated = np.array([True, True, False, False])
    for _ in range(100):
        c.step(np.array([5.0, 0, 50, 0.0]), np.zeros(4), at([0, 0, 50, 0.0]), 0.1)
    assert c.z[0] == pytest.approx(50.0)


def test_tuning_is_chosen_from_the_model_name() -> None:
    assert tuning_for_model("minerva-kirkeby-master") == "minerva"
    assert tuning_for_model("SF 30k (Berg)") == "sf30k"
    assert config_from_parameters({}, "sf30k-berg").controller.bandwidth[0] == 0.25


def test_bad_parameter_names_its_field() -> None:
    with pytest.raises(InputError, match=r"reference_dp\.controller\.bandwidht"):
        config_from_parameters({"reference_dp": {"controller": {"bandwidht": [1, 1, 1, 1]}}}, "x")
    with pytest.raises(InputError, match="unknown tuning 'minvera'"):
        config_from_parameters({"reference_dp": {"tuning": "minvera"}}, "x")


def test_parameter_command_changes_one_field() -> None:
    cfg = with_parameter(ReferenceDPConfig(), "controller.bandwidth.3", 0.7)
    assert cfg.controller.bandwidth == (0.3, 0.3, 0.3, 0.7)
    cfg = with_parameter(cfg, "signal.wild_point_gate", None)
    assert cfg.signal.wild_point_gate is None
    with pytest.raises(InputError, match=r"unknown parameter 'controller\.nope'"):
        with_parameter(cfg, "controller.nope", 1.0)


def test_rewind_returns_the_integral_of_one_horizon_ago() -> None:
    # 1 m north for 10 s at 0.1 s: z_N grows by 0.1 m s per period; with a 6 s horizon the
    # oldest value kept is the one remembered at t = 4.0 s (after 41 steps: 4.1 m s)
    c = pid(integral_limit=(1e6, 1e6, 1e6, 1e6))
    for k in range(101):
        c.step(np.array([1.0, 0, 50, 0.0]), np.zeros(4), at([0, 0, 50, 0.0]), 0.1)
        c.remember(0.1 * k, 6.0)
    assert c.z[0] == pytest.approx(10.1)
    c.rewind_integral()
    assert c.z[0] == pytest.approx(4.1)
    assert not c.history  # the next rewind starts from here
