import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hilbench.frames import RHO_SEAWATER
from hilbench.vessel.thruster_params import ThrusterParams
from hilbench.vessel.thrusters import ThrusterBank, load_propulsion, thrust_configuration
from hilbench.yamlload import InputError

# issue #3: the public Minerva model's matrix, rows X Y Z K M N, columns thrusters 1-5
MINERVA_T = np.array(
    [
        [0, 0, 0, 0.985, 0.985],
        [1, 0, 0, -0.174, 0.174],
        [0, 1, 1, 0, 0],
        [0, 0.20, -0.20, 0, 0],
        [0, 0, 0, 0, 0],
        [0.166, 0, 0, 0.335, -0.335],
    ]
)
HP = 745.7  # W


def one_thruster(**overrides: object) -> ThrusterParams:
    values: dict[str, object] = dict(
        id="a",
        position=(0.0, 0.0, 0.0),
        direction=(1.0, 0.0, 0.0),
        diameter=0.22,
        K_T_forward=0.24,
        K_T_reverse=0.15,
        max_speed=25.0,
        rate_limit=1e6,  # effectively none: isolates the shaft lag
        time_constant=0.2,
    )
    values.update(overrides)
    return ThrusterParams.model_validate(values)


def bank(*thrusters: ThrusterParams) -> ThrusterBank:
    return ThrusterBank(list(thrusters), np.random.default_rng(1))


def run(b: ThrusterBank, command: float, seconds: float, h: float = 0.01, nu_r=None) -> None:
    nu_r = np.zeros(6) if nu_r is None else nu_r
    for _ in range(round(seconds / h)):
        b.step(h, np.full(len(b.ids), command), nu_r, powered=True)


def test_computed_matrix_reproduces_the_minerva_matrix() -> None:
    T = thrust_configuration(load_propulsion("minerva").thrusters)
    assert T.shape == (6, 5)
    np.testing.assert_allclose(T, MINERVA_T, atol=1e-3)  # the source prints 3 decimals


def test_unit_thrust_on_each_thruster_gives_its_column() -> None:
    b = bank(*load_propulsion("minerva").thrusters)
    for i in range(5):
        f = np.zeros(5)
        f[i] = 1.0
        np.testing.assert_allclose(b.T @ f, MINERVA_T[:, i], atol=1e-3)
    # lateral thruster 1 at x = 0.166 pushing starboard: Y = 1 N, N = x * Y = 0.166 N m
    tau = b.T @ np.array([1.0, 0, 0, 0, 0])
    assert tau[5] == pytest.approx(0.166, abs=1e-9)


def test_matrix_column_is_direction_and_moment_arm() -> None:
    t = one_thruster(position=(1.0, 2.0, 3.0), direction=(0.0, 0.0, 2.0))  # normalised
    col = thrust_configuration([t])[:, 0]
    # r x d = (1, 2, 3) x (0, 0, 1) = (2*1 - 3*0, 3*0 - 1*1, 0) = (2, -1, 0)
    np.testing.assert_allclose(col, [0, 0, 1, 2, -1, 0])


def test_shaft_reaches_63_percent_at_the_time_constant() -> None:
    b = bank(one_thruster(time_constant=0.2, dead_band=0.0))
    run(b, 1.0, 0.2, h=0.001)
    assert b.speed[0] / 25.0 == pytest.approx(1 - math.exp(-1), rel=0.02)
    # exact discretisation: the same after one 0.2 s step as after 200 small ones
    b2 = bank(one_thruster(time_constant=0.2))
    b2.step(0.2, np.array([1.0]), np.zeros(6), powered=True)
    assert b2.speed[0] == pytest.approx(b.speed[0], rel=1e-12)


def test_rate_limit_bounds_the_reference_ramp() -> None:
    b = bank(one_thruster(rate_limit=10.0, time_constant=0.05))
    b.step(0.5, np.array([1.0]), np.zeros(6), powered=True)
    assert b.reference[0] == pytest.approx(5.0)  # 10 rev/s^2 * 0.5 s, not 25


def test_bollard_thrust_at_full_speed_is_rho_D4_KT_n2() -> None:
    b = bank(one_thruster())
    run(b, 1.0, 5.0)
    assert b.thrust[0] == pytest.approx(RHO_SEAWATER * 0.22**4 * 0.24 * 25.0**2, rel=1e-9)
    assert b.max_thrust_forward[0] == pytest.approx(b.thrust[0], rel=1e-9)
    run(b, -1.0, 5.0)
    assert b.thrust[0] == pytest.approx(-RHO_SEAWATER * 0.22**4 * 0.15 * 25.0**2, rel=1e-9)


def test_command_is_a_shaft_speed_so_bollard_thrust_is_quadratic_in_it() -> None:
    b = bank(one_thruster())
    run(b, 0.6, 5.0)  # n = 0.6 n_max, thrust = 0.36 T_max
    assert b.speed[0] == pytest.approx(0.6 * 25.0, rel=1e-9)
    assert b.thrust[0] == pytest.approx(0.36 * b.max_thrust_forward[0], rel=1e-9)
    run(b, -0.5, 5.0)  # reverse: 0.25 of the reverse maximum
    assert b.thrust[0] == pytest.approx(-0.25 * b.max_thrust_reverse[0], rel=1e-9)


def test_dead_band_and_clipping() -> None:
    b = bank(one_thruster(dead_band=0.05))
    run(b, 0.04, 2.0)
    assert b.thrust[0] == 0.0
    run(b, 3.0, 5.0)  # clipped to +1
    assert b.thrust[0] == pytest.approx(b.max_thrust_forward[0], rel=1e-9)


def test_thrust_falls_with_axial_inflow_as_modelled() -> None:
    b = bank(one_thruster(inflow_slope=0.3))
    V_a = 1.0  # m/s, vehicle moving along the thrust direction
    run(b, 1.0, 5.0, nu_r=np.array([V_a, 0, 0, 0, 0, 0]))
    J = V_a / (25.0 * 0.22)
    expected = RHO_SEAWATER * 0.22**4 * (0.24 - 0.3 * J) * 25.0**2
    assert b.advance_ratio[0] == pytest.approx(J)
    assert b.thrust[0] == pytest.approx(expected, rel=1e-9)
    assert b.thrust[0] < b.max_thrust_forward[0]


def test_inflow_includes_rotation_at_the_thruster() -> None:
    # yaw rate r with the thruster at y = -0.5 pushing along x: omega x r = (-r y, ...)
    b = bank(one_thruster(position=(0.0, -0.5, 0.0)))
    nu_r = np.array([0, 0, 0, 0, 0, 2.0])
    assert b.axial_inflow(nu_r)[0] == pytest.approx(1.0)  # -r * y = -2 * -0.5


def test_shaft_power_scales_with_speed_cubed_at_bollard() -> None:
    b = bank(one_thruster())
    powers = []
    for c in (0.5, 1.0):  # n = 0.5 n_max and n_max
        run(b, c, 5.0)
        powers.append(b.shaft_power[0])
    assert powers[1] / powers[0] == pytest.approx(8.0, rel=1e-6)
    n = 25.0
    assert powers[1] == pytest.approx(2 * math.pi * RHO_SEAWATER * 0.22**5 * 0.03 * n**3)
    assert b.electrical_power[0] == pytest.approx(powers[1] / 0.7)


def test_fixtures_are_sized_to_their_rated_power() -> None:
    for name, rated in (("minerva", 2 * HP), ("sf30k", 4 * HP)):
        b = bank(*load_propulsion(name).thrusters)
        full = b.shaft_power_from_speed(b.n_max)
        np.testing.assert_allclose(full, rated, rtol=0.01)


def test_unpowered_drive_coasts_down_and_draws_nothing() -> None:
    b = bank(one_thruster(time_constant=0.2))
    run(b, 1.0, 5.0)
    b.step(0.2, np.array([1.0]), np.zeros(6), powered=False)
    assert b.speed[0] == pytest.approx(25.0 * math.exp(-1.0), rel=1e-6)
    assert b.electrical_power[0] == 0.0


def test_info_gives_what_a_control_system_may_know() -> None:
    b = bank(*load_propulsion("minerva").thrusters)
    info = b.info()
    assert [i.id for i in info] == ["1", "2", "3", "4", "5"]
    assert info[3].max_thrust_forward == pytest.approx(RHO_SEAWATER * 0.22**4 * 0.24 * 24.65**2)
    np.testing.assert_allclose(np.linalg.norm(info[3].direction), 1.0)


def test_bad_commands_are_refused_by_name() -> None:
    b = bank(*load_propulsion("minerva").thrusters)
    with pytest.raises(ValueError, match="thruster\\(s\\) 3"):
        b.step(0.01, np.array([0, 0, np.nan, 0, 0]), np.zeros(6), powered=True)
    with pytest.raises(ValueError, match="expected 5"):
        b.step(0.01, np.zeros(4), np.zeros(6), powered=True)


def test_unknown_fixture_and_bad_field_are_positioned(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"known: (.*, )?minerva, sf30k"):
        load_propulsion("minervaa")
    text = Path("fixtures/propulsion/minerva.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("diameter: 0.19", "diameter: -0.19", 1))
    line = next(i for i, s in enumerate(bad.read_text().splitlines(), 1) if "-0.19" in s)
    with pytest.raises(InputError, match=rf"bad.yaml:{line}:\d+: thrusters\[0\]\.diameter"):
        load_propulsion(bad)


def test_repeated_thruster_ids_are_refused_with_the_position(tmp_path: Path) -> None:
    text = Path("fixtures/propulsion/minerva.yaml").read_text()
    bad = tmp_path / "twice.yaml"
    bad.write_text(text.replace('id: "2"', 'id: "1"', 1))
    line = next(i for i, s in enumerate(bad.read_text().splitlines(), 1) if s == "thrusters:")
    with pytest.raises(InputError, match=rf"twice.yaml:{line + 1}:\d+: thrusters: .*repeated: 1"):
        load_propulsion(bad)


def test_axial_inflow_is_d_dot_velocity_of_the_thruster_point() -> None:
    b = bank(*load_propulsion("sf30k").thrusters)
    rng = np.random.default_rng(3)
    for _ in range(20):
        nu_r = rng.normal(size=6)
        v_point = nu_r[:3] + np.cross(nu_r[3:], b.positions)  # v + omega x r, per thruster
        expected = np.einsum("ij,ij->i", v_point, b.directions)
        np.testing.assert_allclose(b.axial_inflow(nu_r), expected, atol=1e-12)


def test_compiled_step_matches_the_readable_stages() -> None:
    # the oracle: stages 1-6 of thrusters.py composed from the readable numpy functions
    b = bank(*load_propulsion("minerva").thrusters)
    rng = np.random.default_rng(5)
    ref = np.zeros(5)
    shaft = np.zeros(5)
    for k in range(400):
        h = (0.01, 0.02, 0.05)[k % 3]
        c = rng.uniform(-1.2, 1.2, 5) * (rng.uniform(size=5) > 0.1)  # some exact zeros
        c[rng.uniform(size=5) < 0.1] = 0.01  # inside the dead band
        nu_r = rng.normal(scale=0.5, size=6)
        powered = k % 50 < 40
        if powered:
            ref = ref + np.clip(b.commanded_speed(c) - ref, -b.rate_limit * h, b.rate_limit * h)
        else:
            ref = np.zeros(5)
        shaft = ref + (shaft - ref) * np.exp(-h / b.time_constant)
        n = np.clip(shaft, -b.n_max, b.n_max)
        thrust = b.thrust_from_speed(n, b.axial_inflow(nu_r))
        power = b.shaft_power_from_speed(n) if powered else np.zeros(5)

        out = b.step(h, c, nu_r, powered)
        np.testing.assert_allclose(out, thrust, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(b.speed, n, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(b.shaft_power, power, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(b.electrical_power, power / b.efficiency, rtol=1e-12, atol=1e-9)


def test_forward_motion_unloads_the_aft_thrusters_of_minerva() -> None:
    # u = 1 m/s: aft thrusters see V_a = cos 10 deg, J = V_a / (n D); verticals see nothing
    b = bank(*load_propulsion("minerva").thrusters)
    nu_r = np.array([1.0, 0, 0, 0, 0, 0])
    for _ in range(500):
        b.step(0.01, np.ones(5), nu_r, powered=True)
    n = 24.65
    J = math.cos(math.radians(10)) / (n * 0.22)
    assert b.thrust[3] == pytest.approx(RHO_SEAWATER * 0.22**4 * (0.24 - 0.3 * J) * n**2, rel=1e-4)
    assert b.thrust[1] == pytest.approx(b.max_thrust_forward[1], rel=1e-9)


MINERVA = load_propulsion("minerva").thrusters


@settings(max_examples=100, deadline=None)
@given(
    commands=st.lists(st.floats(-3, 3), min_size=5, max_size=5),
    nu_r=st.lists(st.floats(-3, 3), min_size=6, max_size=6),
    powered=st.booleans(),
    steps=st.integers(1, 20),
)
def test_thrust_never_exceeds_bollard_maximum_and_power_is_not_negative(
    commands: list[float], nu_r: list[float], powered: bool, steps: int
) -> None:
    b = bank(*MINERVA)
    for _ in range(steps):
        b.step(0.05, np.array(commands), np.array(nu_r), powered)
        limit = np.where(b.thrust >= 0, b.max_thrust_forward, b.max_thrust_reverse)
        assert np.all(np.abs(b.thrust) <= limit * (1 + 1e-12))
        assert np.all(b.shaft_power >= 0) and np.all(b.electrical_power >= b.shaft_power)


def test_log_row_names_each_thruster_signal() -> None:
    b = bank(one_thruster(id="7"))
    run(b, 1.0, 5.0, nu_r=np.array([0.5, 0, 0, 0, 0, 0]))
    row = b.log_row()
    assert row["thruster.7.reference"] == pytest.approx(25.0)
    assert row["thruster.7.advance_ratio"] == pytest.approx(0.5 / (25.0 * 0.22))
    assert row["thruster.7.electrical_power"] == pytest.approx(row["thruster.7.shaft_power"] / 0.7)


def test_minerva_fixture_gives_about_the_thesis_top_speed() -> None:
    # Thesis 3.2.1: Minerva's top speed is 2 knots. Full forward on the two aft thrusters,
    # with the inflow loss, against the Kirkeby master damping (A.3, A.4: 292 |u| u + 29 u)
    # and no umbilical, the balance speed must be a little above 2 kn, below 3 kn.
    b = bank(*MINERVA)
    n = b.n_max.copy()
    n[:3] = 0.0  # lateral and verticals off

    def surplus(u: float) -> float:
        nu_r = np.array([u, 0, 0, 0, 0, 0])
        X = (b.T @ b.thrust_from_speed(n, b.axial_inflow(nu_r)))[0]
        return float(X - (292 * u * u + 29 * u))

    lo, hi = 0.0, 3.0
    for _ in range(60):  # bisection on the monotone surplus
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if surplus(mid) > 0 else (lo, mid)
    knots = lo * 3600 / 1852
    assert 2.0 < knots < 3.0
