import math

import numpy as np
import pytest
from pydantic import ValidationError

from hilbench.frames import RHO_SEAWATER
from hilbench.vessel.thruster_failures import ThrusterFailureSpec
from hilbench.vessel.thruster_params import ThrusterParams
from hilbench.vessel.thrusters import ThrusterBank

N_MAX, D, TC = 25.0, 0.22, 0.2
T_MAX = RHO_SEAWATER * D**4 * 0.24 * N_MAX**2
H = 0.01


def make_bank() -> ThrusterBank:
    t = ThrusterParams(
        id="a",
        position=(0.0, 0.0, 0.0),
        direction=(1.0, 0.0, 0.0),
        diameter=D,
        K_T_forward=0.24,
        K_T_reverse=0.15,
        max_speed=N_MAX,
        rate_limit=1e6,
        time_constant=TC,
    )
    other = t.model_copy(update={"id": "b"})
    return ThrusterBank([t, other], np.random.default_rng(7))


def run(b: ThrusterBank, command: float, seconds: float) -> list[float]:
    out = []
    for _ in range(round(seconds / H)):
        out.append(float(b.step(H, np.array([command, command]), np.zeros(6), powered=True)[0]))
    return out


def settled(command: float = 1.0) -> ThrusterBank:
    b = make_bank()
    run(b, command, 6.0)  # 30 time constants: settled to e^-30
    return b


def clears_to_nominal(b: ThrusterBank, command: float = 1.0) -> None:
    b.clear("a", b.t)
    assert b.active_failures() == {}
    run(b, command, 6.0)
    assert b.thrust[0] == pytest.approx(b.thrust[1], rel=1e-9, abs=1e-9)  # back in step with twin


def test_loss_gives_no_thrust_no_power_and_clears() -> None:
    b = settled()
    b.inject("a", "loss", {}, t=b.t)
    assert b.active_failures() == {"a": "loss"}
    run(b, 1.0, 0.5)
    assert b.thrust[0] == 0.0 and b.electrical_power[0] == 0.0
    assert b.thrust[1] == pytest.approx(T_MAX)  # the other thruster is unaffected
    clears_to_nominal(b)


def test_stuck_at_current_speed_ignores_new_commands() -> None:
    b = settled(1.0)
    b.inject("a", "stuck", {}, t=b.t)
    run(b, -1.0, 2.0)
    assert b.speed[0] == pytest.approx(N_MAX, rel=1e-6)
    assert b.thrust[1] < 0
    clears_to_nominal(b, -1.0)


def test_stuck_at_a_given_speed() -> None:
    b = settled(1.0)
    b.inject("a", "stuck", {"speed_fraction": 0.5}, t=b.t)
    run(b, 1.0, 0.1)
    assert b.speed[0] == pytest.approx(0.5 * N_MAX)
    assert b.thrust[0] == pytest.approx(0.25 * T_MAX)  # thrust ~ n^2
    clears_to_nominal(b)


def test_reduced_scales_thrust() -> None:
    b = settled()
    b.inject("a", "reduced", {"fraction": 0.4}, t=b.t)
    run(b, 1.0, 0.1)
    assert b.thrust[0] == pytest.approx(0.4 * T_MAX)
    clears_to_nominal(b)


def test_reversed_turns_the_shaft_the_other_way() -> None:
    b = settled()
    b.inject("a", "reversed", {}, t=b.t)
    run(b, 1.0, 4.0)
    assert b.speed[0] == pytest.approx(-N_MAX, rel=1e-6)
    assert b.thrust[0] == pytest.approx(-RHO_SEAWATER * D**4 * 0.15 * N_MAX**2, rel=1e-6)
    clears_to_nominal(b)


def test_slow_multiplies_the_time_constant() -> None:
    b = settled(0.0)
    b.inject("a", "slow", {"factor": 5.0}, t=b.t)
    run(b, 1.0, 5 * TC)
    assert b.speed[0] / N_MAX == pytest.approx(1 - math.exp(-1), rel=1e-6)
    assert b.speed[1] / N_MAX == pytest.approx(1 - math.exp(-5), rel=1e-6)
    clears_to_nominal(b)


def test_oscillating_adds_a_sinusoid_of_the_given_amplitude_and_frequency() -> None:
    b = settled(0.5)  # n = 0.5 n_max
    t0 = b.t
    b.inject("a", "oscillating", {"amplitude": 0.1, "frequency": 2.0}, t=t0)
    speeds = []
    for _ in range(100):  # 1 s = two periods
        b.step(H, np.array([0.5, 0.5]), np.zeros(6), powered=True)
        speeds.append(b.speed[0] - b.speed[1])
    expected = [0.1 * N_MAX * math.sin(2 * math.pi * 2.0 * (k + 1) * H) for k in range(100)]
    np.testing.assert_allclose(speeds, expected, atol=1e-9)
    clears_to_nominal(b, 0.5)


def test_noisy_adds_noise_of_the_given_standard_deviation() -> None:
    b = settled(0.5)
    b.inject("a", "noisy", {"amplitude": 0.05, "correlation_time": 0.05}, t=b.t)
    d = []
    for _ in range(20000):
        b.step(H, np.array([0.5, 0.5]), np.zeros(6), powered=True)
        d.append(b.speed[0] - b.speed[1])
    assert np.std(d) == pytest.approx(0.05 * N_MAX, rel=0.05)
    assert abs(np.mean(d)) < 0.01 * N_MAX
    clears_to_nominal(b, 0.5)


def test_ignores_commands_keeps_its_last_speed() -> None:
    b = settled(0.8)
    b.inject("a", "ignores_commands", {}, t=b.t)
    run(b, 0.0, 6.0)
    assert b.speed[0] == pytest.approx(0.8 * N_MAX, rel=1e-6)
    assert b.speed[1] == pytest.approx(0.0, abs=1e-6)
    clears_to_nominal(b, 0.0)


def test_failure_log_records_begin_and_end() -> None:
    b = settled()
    b.inject("a", "loss", {}, t=3.0)
    b.inject("a", "slow", {"factor": 2}, t=4.0)  # replaces loss
    b.clear("a", 5.0)
    assert b.failure_events == [
        (3.0, "a", "begin loss"),
        (4.0, "a", "end loss"),
        (4.0, "a", "begin slow"),
        (5.0, "a", "end slow"),
    ]


def test_bad_failures_are_refused_clearly() -> None:
    b = make_bank()
    with pytest.raises(ValueError, match="unknown failure mode 'lost'"):
        b.inject("a", "lost", {}, t=0.0)
    with pytest.raises(ValueError, match="'reduced': fraction: Input should be less"):
        b.inject("a", "reduced", {"fraction": 1.5}, t=0.0)
    with pytest.raises(ValueError, match="'loss': speed: unknown parameter"):
        b.inject("a", "loss", {"speed": 1.0}, t=0.0)
    with pytest.raises(ValueError, match="unknown thruster 'c'"):
        b.inject("c", "loss", {}, t=0.0)
    with pytest.raises(ValueError, match="no active failure"):
        b.clear("a", 0.0)
    with pytest.raises(ValueError, match="'slow': factor"):
        b.check_failure("a", "slow", {"factor": 0.5})
    b.check_failure("b", "slow", {"factor": 3})  # valid: nothing injected
    assert b.active_failures() == {}


def test_failure_spec_validates_params_per_mode() -> None:
    spec = ThrusterFailureSpec.model_validate({"mode": "stuck", "params": {"speed_fraction": 0.5}})
    assert spec.mode == "stuck"
    with pytest.raises(ValidationError, match=r"slow.*factor"):
        ThrusterFailureSpec.model_validate({"mode": "slow", "params": {"factor": 0.5}})
    with pytest.raises(ValidationError, match="mode"):
        ThrusterFailureSpec.model_validate({"mode": "melted"})


def test_noisy_failure_is_deterministic_for_a_seed() -> None:
    def record() -> list[float]:
        b = make_bank()
        b.inject("a", "noisy", {"amplitude": 0.1}, t=0.0)
        return [float(b.step(H, np.array([0.5, 0.5]), np.zeros(6), True)[0]) for _ in range(200)]

    assert record() == record()
