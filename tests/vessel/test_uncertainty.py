"""Seeded model uncertainty: deterministic, in range, symmetric, recorded, applied."""

import numpy as np
import pytest

from hilbench.vessel.params import load_vessel
from hilbench.vessel.plant import Plant
from hilbench.vessel.uncertainty import UncertaintyFactors


def test_same_seed_same_factors_and_all_within_the_spread() -> None:
    a = UncertaintyFactors.draw(np.random.default_rng(7))
    b = UncertaintyFactors.draw(np.random.default_rng(7))
    c = UncertaintyFactors.draw(np.random.default_rng(8))
    assert a.to_dict() == b.to_dict() != c.to_dict()
    for f in (a.M_A, a.D_L, a.D_NL):
        assert f.min() >= 0.7 and f.max() <= 1.3
    np.testing.assert_array_equal(a.M_A, a.M_A.T)
    assert (a.mass, a.buoyancy) == (1.0, 1.0)  # not asked for


def test_mass_and_buoyancy_and_a_custom_spread() -> None:
    f = UncertaintyFactors.draw(np.random.default_rng(1), (0.9, 0.95), which=("mass", "buoyancy"))
    assert 0.9 <= f.mass <= 0.95 and 0.9 <= f.buoyancy <= 0.95
    np.testing.assert_array_equal(f.M_A, np.ones((6, 6)))
    with pytest.raises(ValueError, match="unknown uncertain parameter"):
        UncertaintyFactors.draw(np.random.default_rng(1), which=("M_B",))


def test_round_trip_through_the_run_record() -> None:
    f = UncertaintyFactors.draw(np.random.default_rng(3), which=("M_A", "D_L", "D_NL", "mass"))
    assert UncertaintyFactors.from_dict(f.to_dict()).to_dict() == f.to_dict()


def test_plant_applies_the_factors_entry_by_entry() -> None:
    v = load_vessel("sf30k-berg")
    f = UncertaintyFactors.draw(
        np.random.default_rng(5), which=("M_A", "D_L", "D_NL", "mass", "buoyancy")
    )
    p = Plant(v, f)
    np.testing.assert_allclose(p.M_A, f.M_A * v.M_A_matrix())
    np.testing.assert_allclose(p.D_L, f.D_L * v.D_L_matrix())
    np.testing.assert_allclose(p.D_NL, f.D_NL * v.D_NL_coefficients())
    np.testing.assert_allclose(p.M_RB, f.mass * v.M_RB_matrix())
    np.testing.assert_allclose([p.W, p.B], [f.mass * v.W, f.buoyancy * v.B])
    np.testing.assert_allclose(p.M, p.M.T)  # symmetric factors keep eq. 3.4
