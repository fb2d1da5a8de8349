"""The compiled kernel equals the readable oracle, term by term, for every vessel and option."""

import zlib
from types import SimpleNamespace

import numpy as np
import pytest

from hilbench.vessel.dynamics import derivatives, rk4_step
from hilbench.vessel.params import known_vessels, load_vessel
from hilbench.vessel.plant import BREAKDOWN_TERMS, Plant
from hilbench.vessel.uncertainty import UncertaintyFactors

WAVES = SimpleNamespace(
    amplitude=np.array([1.0, 0.4, 0.2]),
    omega=np.array([1.2566, 0.9, 1.6]),
    k=np.array([1.2566**2 / 9.81, 0.9**2 / 9.81, 1.6**2 / 9.81]),
    direction=np.array([0.5, -1.0, 2.5]),
    phase=np.array([0.0, 1.0, 4.0]),
)
PROFILE = (
    np.array([0.0, 5.0, 20.0, 60.0]),
    np.array([[0.5, 0.1, 0], [0.4, 0, 0], [0.2, -0.1, 0], [0.05, 0, 0]]),
)


def random_state(rng: np.random.Generator, depth: float) -> np.ndarray:
    eta = np.concatenate(
        [rng.uniform(-20, 20, 2), [depth], rng.uniform(-0.4, 0.4, 2), rng.uniform(-3, 3, 1)]
    )
    nu = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-0.3, 0.3, 3)])
    return np.concatenate([eta, nu])


CASES = [
    (name, overrides, waves, profile)
    for name in known_vessels()
    for overrides, waves, profile in [
        ({}, None, None),
        ({"damping": {"linear_model": "kirkeby_exponential"}}, WAVES, None),
        ({}, WAVES, PROFILE),
    ]
]


@pytest.mark.parametrize(("name", "overrides", "waves", "profile"), CASES)
def test_kernel_step_and_breakdown_equal_the_oracle(
    name: str, overrides: dict, waves: SimpleNamespace | None, profile: tuple | None
) -> None:
    rng = np.random.default_rng(
        zlib.crc32(repr((name, overrides, waves is None, profile is None)).encode())
    )
    plant = Plant(load_vessel(name, overrides), UncertaintyFactors.draw(rng))
    for depth in (0.2, 3.0, 35.0):  # 0.2 m: the hull pierces the surface
        x = random_state(rng, depth)
        # up to 200 N (N m), limited to 20 M_ii so a small vehicle (BlueROV2, 0.3 kg m^2 in
        # yaw) is not spun past the plant's divergence check within one 0.05 s step
        tau = rng.uniform(-1, 1, 6) * np.minimum(200.0, 20.0 * np.diag(plant.M))
        current = np.array([0.4, -0.3, 0.02])
        ship = (5.0, -7.0)
        x_fast = plant.step(x, 12.3, 0.05, tau, current, waves, ship, profile)
        x_slow, terms = rk4_step(plant.model, x, 12.3, 0.05, tau, current, waves, ship, profile)
        np.testing.assert_allclose(x_fast, x_slow, rtol=1e-12, atol=1e-12)
        for term in BREAKDOWN_TERMS:
            np.testing.assert_allclose(
                plant.breakdown[term], terms[term], rtol=1e-11, atol=1e-10, err_msg=term
            )
        nu_dot = np.linalg.solve(plant.M, terms["thrust"] + terms["environment_total"])
        np.testing.assert_allclose(plant.nu_dot, nu_dot, rtol=1e-10, atol=1e-12)


def test_cases_exercise_every_term() -> None:
    plant = Plant(load_vessel("minerva-kirkeby-master"))
    x = np.array([1.0, 2.0, 3.0, 0.1, -0.1, 0.5, 0.3, 0.2, -0.1, 0.05, 0.04, 0.2])
    plant.step(
        x, 0.0, 0.05, np.full(6, 10.0), np.array([0.3, 0.1, 0.0]), WAVES, (0.0, 0.0), PROFILE
    )
    for term in BREAKDOWN_TERMS:
        assert np.abs(plant.breakdown[term]).max() > 1e-3, term


def test_evaluate_gives_the_forces_and_acceleration_of_a_state_without_stepping() -> None:
    plant = Plant(load_vessel("sf30k-berg"))
    x = np.array([1.0, 2.0, 5.0, 0.1, -0.1, 0.5, 0.3, 0.2, -0.1, 0.05, 0.04, 0.2])
    tau, current = np.full(6, 30.0), np.array([0.3, 0.1, 0.0])
    plant.evaluate(x, 4.0, tau, current, WAVES, (1.0, 1.0), PROFILE)
    x_dot, terms = derivatives(plant.model, x, 4.0, tau, current, WAVES, (1.0, 1.0), PROFILE)
    np.testing.assert_allclose(plant.nu_dot, x_dot[6:], rtol=1e-10, atol=1e-12)
    for term in BREAKDOWN_TERMS:
        np.testing.assert_allclose(plant.breakdown[term], terms[term], rtol=1e-11, atol=1e-10)
