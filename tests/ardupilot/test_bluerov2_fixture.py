"""The BlueROV2 Heavy fixtures: they validate, and ArduSub's mixing drives them the right way."""

from pathlib import Path

import numpy as np
import pytest
from thruster_geometry import allocation

from hilbench.ardupilot.pwm import SUB_FRAMES, FrameMap
from hilbench.frames import G
from hilbench.vessel.params import load_vessel
from hilbench.vessel.thruster_params import PropulsionParams
from hilbench.vessel.thrusters import ThrusterBank, load_propulsion
from hilbench.yamlload import load_model

ROOT = Path(__file__).resolve().parents[2]
PROPULSION = ROOT / "fixtures" / "propulsion" / "bluerov2-heavy.yaml"


@pytest.fixture(scope="module")
def propulsion() -> PropulsionParams:
    return load_model(PropulsionParams, PROPULSION)


def test_propulsion_fixture_validates_with_eight_t200s(propulsion: PropulsionParams) -> None:
    assert [t.id for t in propulsion.thrusters] == [str(n) for n in range(1, 9)]
    assert all(t.diameter == 0.076 for t in propulsion.thrusters)
    assert all(t.notes for t in propulsion.thrusters) and propulsion.power.notes


def test_bollard_thrust_at_full_command_is_the_t200_figure(propulsion: PropulsionParams) -> None:
    # T = K_T rho n^2 D^4: 51.4 N forward and 39.9 N reverse at 16 V, dead band 1472..1528 us
    t = propulsion.thrusters[0]
    scale = 1025.0 * t.max_speed**2 * t.diameter**4
    assert t.K_T_forward * scale == pytest.approx(51.4, rel=2e-3)
    assert t.K_T_reverse * scale == pytest.approx(39.9, rel=2e-3)
    assert t.dead_band == pytest.approx(28 / 400)


@pytest.mark.parametrize(
    ("demand", "dof", "sign"),
    [
        ("forward", 0, +1),  # surge X
        ("lateral", 1, +1),  # sway Y, starboard
        ("throttle", 2, -1),  # ArduSub throttle + is up: Z (down) negative
        ("roll", 3, +1),  # K
        ("pitch", 4, +1),  # M, nose up
        ("yaw", 5, +1),  # N, clockwise seen from above
    ],
)
def test_each_ardusub_demand_makes_its_own_generalised_force(
    propulsion: PropulsionParams, demand: str, dof: int, sign: int
) -> None:
    # ArduSub sets motor i's thrust to factor_i * demand; the plant turns that into B c.
    B = allocation(propulsion)
    c = np.array([getattr(f, demand) for f in SUB_FRAMES["vectored_6dof"]])
    tau = B @ c
    assert np.sign(tau[dof]) == sign
    # the symmetric layout cancels every other DOF except where the horizontal thrusters sit
    # z = 0.085 m below the origin: (r x F)_y = z F_x (pitch with surge) and
    # (r x F)_x = -z F_y (roll with sway)
    coupled = {0: (4, 0.085), 1: (3, -0.085)}.get(dof)
    for k in set(range(6)) - {dof}:
        if coupled and k == coupled[0]:
            assert tau[k] == pytest.approx(coupled[1] * tau[dof])
        else:
            assert abs(tau[k]) < 1e-9


def test_frame_map_for_the_heavy_uses_the_fixture_ids(propulsion: PropulsionParams) -> None:
    fmap = FrameMap("vectored_6dof", tuple(t.id for t in propulsion.thrusters))
    assert fmap.commands([1900] + [1500] * 15)["1"] == 1.0


def test_vessel_fixture_validates_and_its_weight_and_buoyancy_follow_m_and_v() -> None:
    v = load_vessel("bluerov2-heavy")
    np.testing.assert_allclose(v.M_RB_matrix(), np.diag([13.5, 13.5, 13.5, 0.26, 0.23, 0.37]))
    assert pytest.approx(13.5 * G) == v.W  # 132.4 N
    assert v.displaced_volume == pytest.approx(0.0134, rel=1e-3)  # B = rho V g
    # CoB 1 cm above the CoG at the origin: z_g W - z_b B = 0.01 B
    assert v.metacentric_moment() == pytest.approx(0.01 * v.B)
    assert v.propulsion == "bluerov2-heavy"
    assert len(load_propulsion(v.propulsion).thrusters) == 8


@pytest.mark.parametrize(
    ("pwm", "thrust"),
    [(1900, 51.4), (1100, -39.9), (1700, 0.5**2 * 51.4), (1520, 0.0), (1500, 0.0)],
)
def test_ardusub_pwm_through_the_thruster_model_gives_the_t200_bollard_thrust(
    propulsion: PropulsionParams, pwm: int, thrust: float
) -> None:
    # command c = (pwm - 1500) / 400 is a shaft speed, thrust = c |c| T_max (docs/thrusters.md),
    # zero inside the 1472..1528 us dead band
    fmap = FrameMap("vectored_6dof", tuple(t.id for t in propulsion.thrusters))
    bank = ThrusterBank(list(propulsion.thrusters), np.random.default_rng(0))
    commands = fmap.commands([pwm] + [1500] * 15)
    u = np.array([commands[tid] for tid in bank.ids])
    for _ in range(400):  # 1 s at 400 Hz: many time constants of 0.1 s
        out = bank.step(0.0025, u, np.zeros(6), powered=True)
    assert out[0] == pytest.approx(thrust, rel=2e-3, abs=1e-9)
    assert np.all(out[1:] == 0.0)
