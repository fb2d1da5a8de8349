"""The BlueROV2 Heavy fixtures: they validate, and ArduSub's mixing drives them the right way."""

from pathlib import Path

import numpy as np
import pytest

from hilbench.ardupilot.pwm import SUB_FRAMES, FrameMap
from hilbench.frames import RHO_SEAWATER, G, skew
from hilbench.vessel.thruster_params import PropulsionParams
from hilbench.yamlload import load_model, read_yaml

ROOT = Path(__file__).resolve().parents[2]
PROPULSION = ROOT / "fixtures" / "propulsion" / "bluerov2-heavy.yaml"


@pytest.fixture(scope="module")
def propulsion() -> PropulsionParams:
    return load_model(PropulsionParams, PROPULSION)


def _allocation(p: PropulsionParams) -> np.ndarray:
    """B with tau = B f: column i is [d_i; r_i x d_i] (unit force along each thruster)."""
    cols = []
    for t in p.thrusters:
        d = np.array(t.direction) / np.linalg.norm(t.direction)
        cols.append(np.concatenate([d, np.cross(np.array(t.position), d)]))
    return np.array(cols).T


def test_propulsion_fixture_validates_with_eight_t200s(propulsion: PropulsionParams) -> None:
    assert [t.id for t in propulsion.thrusters] == [str(n) for n in range(1, 9)]
    assert all(t.diameter == 0.076 for t in propulsion.thrusters)
    assert all(t.notes for t in propulsion.thrusters) and propulsion.power.notes


def test_bollard_thrust_at_full_command_is_the_t200_figure(propulsion: PropulsionParams) -> None:
    # T = K_T rho n^2 D^4: 5.25 kgf forward and 4.1 kgf reverse at 16 V
    t = propulsion.thrusters[0]
    scale = 1025.0 * t.max_speed**2 * t.diameter**4
    assert t.K_T_forward * scale == pytest.approx(5.25 * 9.81, rel=2e-3)
    assert t.K_T_reverse * scale == pytest.approx(4.1 * 9.81, rel=2e-3)
    assert t.dead_band == pytest.approx(25 / 400)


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
    B = _allocation(propulsion)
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


def test_vessel_fixture_is_consistent_with_eq_3_9_and_its_weight_and_buoyancy() -> None:
    data = read_yaml(ROOT / "fixtures" / "vessels" / "bluerov2-heavy.yaml").data
    m, r_g, I_b = data["mass"], np.array(data["r_g"]), np.array(data["inertia"])
    S = skew(r_g)
    M_RB = np.block([[m * np.eye(3), -m * S], [m * S, I_b]])  # thesis eq. 3.9
    np.testing.assert_allclose(np.array(data["M_RB"]), M_RB)
    assert data["weight"] == pytest.approx(m * G, abs=0.05)
    assert data["buoyancy"] == pytest.approx(RHO_SEAWATER * 0.0134 * G, abs=0.05)
    for key in ("M_A", "D_L"):
        mat = np.array(data[key])
        assert mat.shape == (6, 6) and np.allclose(mat, mat.T)
        assert np.all(np.linalg.eigvalsh(mat) >= 0)
    assert len(data["D_NL"]) == 6 and min(data["D_NL"]) > 0
    assert data["propulsion"] == "bluerov2-heavy"
    assert (ROOT / "fixtures" / "propulsion" / f"{data['propulsion']}.yaml").exists()
