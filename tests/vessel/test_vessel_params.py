"""Vessel fixtures: they load, equal the appendix's numbers, and bad input is refused clearly."""

from pathlib import Path

import numpy as np
import pytest

from hilbench.frames import G
from hilbench.vessel.dynamics import M_RB_from_mass, restoring
from hilbench.vessel.params import (
    FIXTURE_DIR,
    MooringUmbilical,
    MorisonUmbilical,
    known_vessels,
    load_vessel,
)
from hilbench.yamlload import InputError

SHIPPED = (
    "minerva-fernandes-1",
    "minerva-fernandes-2",
    "minerva-kirkeby-master",
    "minerva-kirkeby-project",
    "minerva-kirkeby-project-corrected",
    "sf30k-berg",
)


def diag6(*d: float) -> np.ndarray:
    return np.diag(np.array(d, dtype=float))


def test_the_appendix_sets_are_shipped_and_name_their_propulsion_and_sensors() -> None:
    assert set(SHIPPED) <= set(known_vessels())
    for name in SHIPPED:
        v = load_vessel(name)
        assert v.name == name
        expected = "sf30k" if name.startswith("sf30k") else "minerva"
        assert (v.propulsion, v.sensors) == (expected, expected)
        assert v.notes.strip()


def test_kirkeby_master_equals_a1_to_a6() -> None:
    v = load_vessel("minerva-kirkeby-master")
    M_RB = diag6(460, 460, 460, 111.9, 110.6, 50.3)
    M_RB[0, 4] = M_RB[4, 0] = 55.2
    M_RB[1, 3] = M_RB[3, 1] = -55.2
    np.testing.assert_array_equal(v.M_RB_matrix(), M_RB)
    np.testing.assert_array_equal(v.M_A_matrix(), diag6(293, 302, 326, 52, 52, 57))
    np.testing.assert_array_equal(v.D_NL_coefficients(), [292, 584, 635, 84, 148, 1])
    np.testing.assert_array_equal(v.D_L_matrix(), diag6(29, 41, 254, 34, 59, 0.2))
    np.testing.assert_allclose(v.W, 460 * G)
    np.testing.assert_allclose(v.B - v.W, 5.0)  # "Buoyancy: 5 N" is the net B - W
    assert v.cog == (0, 0, 0.12) and v.cob == (0, 0, -0.15)
    u = v.umbilical
    assert isinstance(u, MorisonUmbilical)
    assert (u.diameter, u.drag_coefficient, u.share_to_vehicle) == (0.022, 1.2, 0.5)
    assert u.attachment == (0, 0, -0.52) and u.cable_weight_per_metre == -2.83e-3
    # the printed M_RB is eq. 3.9 with m = 460 and z_g = 0.12: m z_g = 55.2
    assert v.consistency_report() == []


def test_kirkeby_project_keeps_a7_as_printed_and_flags_it() -> None:
    v = load_vessel("minerva-kirkeby-project")
    M_RB = diag6(475, 475, 475, 68509, 68507, 52)
    M_RB[0, 4] = M_RB[4, 0] = 5700
    M_RB[1, 3] = M_RB[3, 1] = -5700
    np.testing.assert_array_equal(v.M_RB_matrix(), M_RB)
    assert v.declared_inconsistent
    assert "M_RB[0][4] = 5700 but eq. 3.9 gives 57" in v.consistency_report()
    assert "FLAGGED" in v.notes
    # A.9-A.10: 0.3 times the printed matrices
    np.testing.assert_allclose(v.D_NL_coefficients(), 0.3 * np.array([292, 584, 635, 84, 148, 1]))
    np.testing.assert_allclose(v.D_L_matrix(), 0.3 * diag6(300, 600, 600, 100, 100, 1))
    np.testing.assert_allclose(v.B - v.W, 50.0)
    u = v.umbilical
    assert isinstance(u, MooringUmbilical)
    np.testing.assert_array_equal(np.array(u.K_cd), diag6(0.3, 0.3, 0.12, 0.12, 0, 0))


def test_corrected_project_model_is_eq_3_9_with_the_recovered_inertia() -> None:
    v = load_vessel("minerva-kirkeby-project-corrected")
    m, zg = 475.0, 0.12
    # A.7's 68509 = I_G + m * 12^2 (z_g taken in cm): I_G = 109; back at z_g = 0.12 m
    I_G = np.diag([68509 - m * 12**2, 68507 - m * 12**2, 52.0])
    I_b = I_G + np.diag([m * zg**2, m * zg**2, 0.0])
    np.testing.assert_allclose(v.M_RB_matrix(), M_RB_from_mass(m, np.array([0, 0, zg]), I_b))
    assert v.M_RB_matrix()[0, 4] == pytest.approx(57.0)
    assert v.consistency_report() == []


@pytest.mark.parametrize(
    ("name", "D_L", "yaw_nl"),
    [
        ("minerva-fernandes-1", (233.6, 292, 64, 16, 30, 25), 100),
        ("minerva-fernandes-2", (29, 41, 254, 34, 59, 45), 100),
    ],
)
def test_fernandes_sets_equal_a13_to_a20(name: str, D_L: tuple[float, ...], yaw_nl: float) -> None:
    v = load_vessel(name)
    np.testing.assert_array_equal(v.M_RB_matrix(), diag6(460, 460, 460, 105.26, 104.02, 50.31))
    np.testing.assert_array_equal(v.M_A_matrix(), diag6(293, 302, 326, 52, 52, 57))
    np.testing.assert_array_equal(v.D_NL_coefficients(), [292, 584, 635, 84, 148, yaw_nl])
    np.testing.assert_array_equal(v.D_L_matrix(), diag6(*D_L))
    assert v.cog == (0, 0, 0.15) and v.cob == (0, 0, -0.12)
    assert v.declared_inconsistent  # diagonal M_RB about the CoG, CoG 0.15 below the origin


def test_sf30k_equals_a21_to_a25_with_the_cob_flipped_to_z_down() -> None:
    v = load_vessel("sf30k-berg")
    M_A = np.array(
        [
            [779.8, -68.8, -103.3, 8.5, -165.5, -7.8],
            [-68.8, 1222.0, 51.3, 409.4, -5.8, 62.7],
            [-103.3, 51.3, 3659.9, 6.1, -386.4, 10.8],
            [8.5, 409.4, 6.1, 534.9, -10.0, 21.0],
            [-165.5, -5.8, -386.4, -10.0, 842.7, -1.1],
            [-7.8, 62.7, 10.8, 21.0, -1.1, 224.3],
        ]
    )
    np.testing.assert_array_equal(v.M_A_matrix(), M_A)
    M_RB = diag6(1862.9, 1862.9, 1862.9, 0, 0, 0)
    M_RB[3:, 3:] = [[525.4, 1.4, 33.4], [1.4, 794.2, 2.6], [33.4, 2.6, 691.2]]
    np.testing.assert_array_equal(v.M_RB_matrix(), M_RB)
    np.testing.assert_array_equal(v.D_NL_coefficients(), [748.2, 992.5, 1821.0, 672, 774.4, 523.3])
    np.testing.assert_array_equal(v.D_L_matrix(), diag6(74.8, 69.5, 728.4, 268.8, 309.8, 105.0))
    np.testing.assert_allclose(v.B - v.W, 209.4)
    assert v.cob == (0.0822, -0.0077, -0.3872)  # A.3 prints +0.3872 in a z-up frame
    u = v.umbilical
    assert isinstance(u, MorisonUmbilical)
    # A.25's 8.30 is a rho d C_d / 2 with a = 0.5
    assert u.share_to_vehicle * 0.5 * 1025 * u.diameter * u.drag_coefficient == pytest.approx(
        8.30, abs=0.005
    )


def test_every_fixture_in_the_folder_loads() -> None:
    for name in known_vessels():
        assert load_vessel(name).name == name


@pytest.mark.parametrize("name", known_vessels())
def test_every_shipped_vessel_is_statically_stable(name: str) -> None:
    # Linearise g(eta) (Fossen eq. 4.6) about the equilibrium attitude: the roll/pitch block
    # of the stiffness d g / d(phi, theta) must be positive definite.
    v = load_vessel(name)
    r_g, r_b = v.r_g, v.r_b
    # equilibrium pitch from (z_g W - z_b B) sin(theta) + (x_g W - x_b B) cos(theta) = 0
    theta0 = np.arctan2(-(r_g[0] * v.W - r_b[0] * v.B), r_g[2] * v.W - r_b[2] * v.B)
    phi0 = 0.0
    eps = 1e-6
    K = np.zeros((2, 2))
    for j in range(2):
        d = np.zeros(6)
        d[3 + j] = eps
        base = np.array([0, 0, 10, phi0, theta0, 0.0])
        K[:, j] = (
            restoring(base + d, v.W, v.B, r_g, r_b) - restoring(base - d, v.W, v.B, r_g, r_b)
        )[3:5] / (2 * eps)
    assert np.all(np.linalg.eigvals(0.5 * (K + K.T)) > 0), K


def test_sf30k_printed_cob_is_refused_as_unstable(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"cob: .*not above the CoG.*unstable"):
        load_vessel("sf30k-berg", {"cob": [0.0822, -0.0077, 0.3872]})


def test_errors_name_file_line_and_field(tmp_path: Path) -> None:
    text = (FIXTURE_DIR / "minerva-kirkeby-master.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    lines = text.splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith("mass:"))
    lines[i] = "mass: -460.0"
    j = next(k for k, line in enumerate(lines) if "[ 0.0, 41.0," in line)
    lines[j] = lines[j].replace("41.0", "-41.0")
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as err:
        load_vessel(str(bad))
    text_err = str(err.value)
    assert f"{bad}:{i + 1}:7: mass: " in text_err
    # the matrix's position (its first row) and the offending entry
    d_l_line = next(k for k, line in enumerate(lines) if line.strip().startswith("D_L:")) + 2
    assert f"{bad}:{d_l_line}:5: damping.D_L: [1][1] = -41: must be >= 0" in text_err


def test_asymmetric_mass_and_unknown_keys_are_refused() -> None:
    M = np.array(load_vessel("minerva-kirkeby-master").M_RB_matrix())
    M[0, 4] = 60.0
    with pytest.raises(InputError, match=r"M_RB: .*symmetric"):
        load_vessel("minerva-kirkeby-master", {"M_RB": M.tolist()})
    with pytest.raises(InputError, match=r"damping\.D_LL: unknown key"):
        load_vessel("minerva-kirkeby-master", {"damping": {"D_LL": 1}})


def test_a_printed_M_RB_that_disagrees_with_mass_must_be_declared() -> None:
    with pytest.raises(InputError, match=r"M_RB: .*declared_inconsistent"):
        load_vessel("minerva-kirkeby-project", {"declared_inconsistent": False})


def test_unit_errors_in_the_cog_are_caught() -> None:
    with pytest.raises(InputError, match=r"cog: .*outside the vehicle's box"):
        load_vessel("minerva-kirkeby-master", {"cog": [0, 0, 12.0]})


def test_unknown_vessel_lists_the_known_ones() -> None:
    with pytest.raises(InputError, match=r"unknown vessel 'minerva'; known: .*minerva-fernandes-1"):
        load_vessel("minerva")


def test_overrides_are_deep_merged_before_validation() -> None:
    v = load_vessel("minerva-kirkeby-master", {"damping": {"scale": 0.5}, "net_buoyancy": 0.0})
    np.testing.assert_allclose(v.D_NL_coefficients(), 0.5 * np.array([292, 584, 635, 84, 148, 1]))
    assert v.B == v.W
    assert v.damping.linear_model == "standard"  # sibling keys kept
