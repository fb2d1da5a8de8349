"""The standard BlueROV2 (six T200s, ArduSub frame `vectored`): the fixtures validate, and
ArduSub's mixing through hilbench's thrusters gives the forces the geometry fixes."""

import math

import numpy as np
import pytest
from thruster_geometry import allocation

from hilbench.ardupilot.pwm import SUB_FRAMES, FrameMap
from hilbench.frames import RHO_SEAWATER, G
from hilbench.vessel.params import load_vessel
from hilbench.vessel.thruster_params import PropulsionParams
from hilbench.vessel.thrusters import ThrusterBank, load_propulsion

T_FORWARD, T_REVERSE = 51.4, 39.9  # N, T200 bollard thrust at 16 V, 1900 and 1100 us
COS45 = math.cos(math.radians(45.0))


@pytest.fixture(scope="module")
def propulsion() -> PropulsionParams:
    return load_propulsion("bluerov2")


def _tau_for_demand(p: PropulsionParams, demand: str, amount: float) -> np.ndarray:
    """tau at steady state when ArduSub mixes one demand: motor n gets thrust factor_n *
    amount, written as pwm = 1500 + 400 thrust, read back by the FrameMap, through the T200."""
    factors = [getattr(f, demand) for f in SUB_FRAMES["vectored"]]
    pwm = [round(1500 + 400 * max(-1.0, min(1.0, k * amount))) for k in factors] + [0] * 10
    fmap = FrameMap("vectored", tuple(t.id for t in p.thrusters))
    bank = ThrusterBank(list(p.thrusters), np.random.default_rng(0))
    commands = fmap.commands(pwm)
    u = np.array([commands[tid] for tid in bank.ids])
    for _ in range(400):  # 1 s at 400 Hz: ten time constants of 0.1 s
        thrust = bank.step(0.0025, u, np.zeros(6), powered=True)
    return allocation(p) @ thrust


def test_propulsion_fixture_is_six_t200s_in_motor_order(propulsion: PropulsionParams) -> None:
    assert [t.id for t in propulsion.thrusters] == [str(n) for n in range(1, 7)]
    assert all(t.diameter == 0.076 and t.dead_band == 0.07 for t in propulsion.thrusters)
    assert all(t.notes for t in propulsion.thrusters) and propulsion.power.notes
    FrameMap("vectored", tuple(t.id for t in propulsion.thrusters))  # six motors, six ids


def test_full_forward_stick_gives_two_forward_and_two_reverse_t200s_at_45_deg(
    propulsion: PropulsionParams,
) -> None:
    # forward +1: motors 3, 4 (rear) at +1 = 51.4 N, motors 1, 2 (front) at -1 = 39.9 N
    # reversed; each pushes forward along its 45 deg axis, the sway parts cancel in pairs
    tau = _tau_for_demand(propulsion, "forward", 1.0)
    X = 2.0 * (T_FORWARD + T_REVERSE) * COS45  # 129.1 N
    assert tau[0] == pytest.approx(X, rel=2e-3)
    assert abs(tau[1]) < 1e-9 and abs(tau[5]) < 1e-9 and abs(tau[2]) < 1e-9
    assert abs(tau[3]) < 1e-9  # no roll: no sway force
    assert tau[4] == pytest.approx(0.085 * X, rel=2e-3)  # pitch: z = 0.085 m below the CO


def test_full_lateral_stick_gives_the_same_force_to_starboard(
    propulsion: PropulsionParams,
) -> None:
    tau = _tau_for_demand(propulsion, "lateral", 1.0)
    Y = 2.0 * (T_FORWARD + T_REVERSE) * COS45
    assert tau[1] == pytest.approx(Y, rel=2e-3)
    assert abs(tau[0]) < 1e-9 and abs(tau[5]) < 1e-9
    assert tau[3] == pytest.approx(-0.085 * Y, rel=2e-3)  # K = -z F_y


def test_full_yaw_stick_turns_about_z_with_the_45_deg_lever_arm(
    propulsion: PropulsionParams,
) -> None:
    # each horizontal thruster's moment arm about z: (|x| + |y|) cos 45 = 0.267 * 0.7071
    tau = _tau_for_demand(propulsion, "yaw", 1.0)
    arm = (0.156 + 0.111) * COS45
    assert tau[5] == pytest.approx(2.0 * (T_FORWARD + T_REVERSE) * arm, rel=2e-3)
    assert np.all(np.abs(tau[:2]) < 1e-9)


@pytest.mark.parametrize(
    ("throttle", "Z"),
    [(+1.0, -2.0 * T_REVERSE), (-1.0, +2.0 * T_FORWARD), (0.5, -2.0 * 0.25 * T_REVERSE)],
)
def test_throttle_is_the_sum_of_the_two_vertical_thrusters(
    propulsion: PropulsionParams, throttle: float, Z: float
) -> None:
    # ArduSub's throttle + is up; its factor -1 on motors 5, 6 runs them in reverse (force
    # up, -z); c |c| T: half throttle gives a quarter of the reverse bollard thrust each
    tau = _tau_for_demand(propulsion, "throttle", throttle)
    assert tau[2] == pytest.approx(Z, rel=2e-3)
    assert np.all(np.abs(np.delete(tau, 2)) < 1e-9)  # verticals at +-y: roll cancels


def test_roll_demand_rolls_and_the_frame_has_no_pitch_authority(
    propulsion: PropulsionParams,
) -> None:
    # roll +1: motor 5 (starboard) +1 pushes down, motor 6 (port) -1 pushes up, arm 0.111 m
    tau = _tau_for_demand(propulsion, "roll", 1.0)
    assert tau[3] == pytest.approx(0.111 * (T_FORWARD + T_REVERSE), rel=2e-3)
    assert all(f.pitch == 0 for f in SUB_FRAMES["vectored"])
    B = allocation(propulsion)
    # no combination of the six thrusters pitches without heave or surge: the pitch row is
    # z = 0.085 times the surge row (horizontals) and x = 0 for the verticals
    np.testing.assert_allclose(B[4], 0.085 * B[0], atol=1e-9)


def test_vessel_fixture_is_statically_stable_and_its_buoyancy_follows_wu() -> None:
    v = load_vessel("bluerov2")
    assert v.propulsion == "bluerov2" and v.sensors == "bluerov2"
    assert pytest.approx(11.5 * G) == v.W  # 112.8 N
    # Wu's B = 114.8 N in fresh water; the same displaced volume in sea water
    assert v.displaced_volume == pytest.approx(114.8 / (1000.0 * G), rel=1e-3)
    assert pytest.approx(114.8 * RHO_SEAWATER / 1000.0, abs=0.01) == v.B
    # CoB at the origin, CoG 2 cm below: z_g W - z_b B = 0.02 W > 0
    assert v.cob[2] < v.cog[2]
    assert v.metacentric_moment() == pytest.approx(0.02 * v.W)
    M_RB = v.M_RB_matrix()
    assert M_RB[0, 4] == pytest.approx(11.5 * 0.02)  # m z_g (eq. 3.9)
    np.testing.assert_allclose(np.diag(M_RB), [11.5, 11.5, 11.5, 0.16, 0.16, 0.16])
    np.testing.assert_allclose(np.diag(v.M_A_matrix()), [5.5, 12.7, 14.57, 0.12, 0.12, 0.12])
    np.testing.assert_allclose(v.D_NL_coefficients(), [18.18, 21.66, 36.99, 1.55, 1.55, 1.55])
    np.testing.assert_allclose(np.diag(v.D_L_matrix()), [4.03, 6.22, 5.18, 0.07, 0.07, 0.07])
