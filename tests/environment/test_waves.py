import math

import numpy as np
import pytest
from pydantic import ValidationError
from scipy.integrate import quad

from hilbench.environment.waves import (
    WaveConfig,
    jonswap,
    particle_kinematics,
    significant_wave_height,
    surface_elevation,
    wave_components,
)
from hilbench.frames import G

RNG = np.random.default_rng


def thesis_swell(direction: float = 0.0) -> WaveConfig:
    # thesis section 5.4: 1 m amplitude, 5 s period near the surface
    return WaveConfig(kind="regular", amplitude=1.0, period=5.0, direction=direction)


def test_regular_wave_dispersion_is_deep_water() -> None:
    c = wave_components(thesis_swell(), RNG(0))
    omega = 2 * math.pi / 5.0
    assert c.omega[0] == pytest.approx(omega)
    assert c.k[0] == pytest.approx(omega**2 / G)
    # wavelength 2 pi / k = g T^2 / (2 pi) = 39.0 m
    assert 2 * math.pi / c.k[0] == pytest.approx(G * 25.0 / (2 * math.pi))


def test_decay_with_depth_negligible_at_60_m_not_near_the_surface() -> None:
    c = wave_components(thesis_swell(), RNG(0))
    omega, k = c.omega[0], c.k[0]
    peak = {}
    for depth in (2.0, 60.0):
        speeds = [
            np.linalg.norm(particle_kinematics(c, 0.0, 0.0, depth, t)[0])
            for t in np.linspace(0, 5, 11)
        ]
        peak[depth] = max(speeds)
    # circular orbits: |v| = omega a e^{-k d} at every phase
    assert peak[2.0] == pytest.approx(omega * math.exp(-k * 2.0), rel=1e-9)
    assert peak[2.0] > 0.9  # m/s: it moves an ROV
    assert peak[60.0] == pytest.approx(omega * math.exp(-k * 60.0), rel=1e-9)
    assert peak[60.0] < 1e-4  # m/s: negligible


def test_kinematics_follow_the_binding_convention() -> None:
    c = wave_components(thesis_swell(direction=90.0), RNG(0))  # travelling east
    omega, k = c.omega[0], c.k[0]
    v, a = particle_kinematics(c, 0.0, 0.0, 0.0, 0.0)  # theta = 0: under the crest
    np.testing.assert_allclose(v, [0.0, omega, 0.0], atol=1e-12)  # forward at the crest
    np.testing.assert_allclose(a, [0.0, 0.0, omega**2], atol=1e-12)  # down-positive
    # a quarter wavelength east, theta = -pi/2: vertical velocity -omega (upward)
    v, _ = particle_kinematics(c, 0.0, math.pi / (2 * k), 0.0, 0.0)
    assert v[2] == pytest.approx(-omega)


def test_acceleration_is_the_time_derivative_of_velocity() -> None:
    c = wave_components(WaveConfig(kind="jonswap", Hs=2.0, Tp=8.0, direction=30), RNG(2))
    dt = 1e-5
    for t in (0.0, 3.3, 17.0):
        _, a = particle_kinematics(c, 5.0, -3.0, 4.0, t)
        v1, _ = particle_kinematics(c, 5.0, -3.0, 4.0, t + dt)
        v_1, _ = particle_kinematics(c, 5.0, -3.0, 4.0, t - dt)
        np.testing.assert_allclose((v1 - v_1) / (2 * dt), a, rtol=1e-5, atol=1e-8)
        # kinematic surface condition: vertical velocity down = -d zeta / dt
        dz = surface_elevation(c, 5.0, -3.0, t + dt) - surface_elevation(c, 5.0, -3.0, t - dt)
        w_surface = particle_kinematics(c, 5.0, -3.0, 0.0, t)[0][2]
        assert w_surface == pytest.approx(-dz / (2 * dt), rel=1e-5, abs=1e-9)


def test_jonswap_spectrum_moments() -> None:
    Hs, Tp = 2.5, 9.0
    m0, _ = quad(lambda w: float(jonswap(np.array([w]), Hs, Tp)[0]), 0.05, 20.0, limit=200)
    assert 4 * math.sqrt(m0) == pytest.approx(Hs, rel=0.02)  # A_gamma normalisation
    grid = np.linspace(0.2, 3.0, 20001)
    assert grid[np.argmax(jonswap(grid, Hs, Tp))] == pytest.approx(2 * math.pi / Tp, rel=1e-3)
    # gamma = 1 is Pierson-Moskowitz: m0 = Hs^2 / 16 exactly
    m0_pm, _ = quad(lambda w: float(jonswap(np.array([w]), Hs, Tp, 1.0)[0]), 0.05, 50.0)
    assert m0_pm == pytest.approx(Hs**2 / 16, rel=1e-4)


def test_discretised_sea_keeps_its_significant_wave_height() -> None:
    cfg = WaveConfig(kind="jonswap", Hs=3.0, Tp=10.0, components=200)
    c = wave_components(cfg, RNG(4))
    assert significant_wave_height(c) == pytest.approx(3.0, rel=0.03)
    # the elevation record has the same variance: std zeta = Hs / 4
    zeta = [surface_elevation(c, 0.0, 0.0, t) for t in np.arange(0.0, 3600.0, 0.5)]
    assert np.std(zeta) == pytest.approx(significant_wave_height(c) / 4, rel=0.05)
    assert np.all(c.omega >= cfg.omega_range()[0]) and np.all(c.omega <= cfg.omega_range()[1])


def test_same_seed_same_sea() -> None:
    cfg = WaveConfig(kind="jonswap", Hs=1.0, Tp=6.0)
    a, b = wave_components(cfg, RNG(11)), wave_components(cfg, RNG(11))
    assert np.array_equal(a.phase, b.phase) and np.array_equal(a.omega, b.omega)
    assert not np.array_equal(a.phase, wave_components(cfg, RNG(12)).phase)


def test_wave_config_refuses_mixed_fields() -> None:
    with pytest.raises(ValidationError, match="regular waves need period"):
        WaveConfig(kind="regular", amplitude=1.0)
    with pytest.raises(ValidationError, match="amplitude do not apply to jonswap"):
        WaveConfig(kind="jonswap", Hs=1.0, Tp=6.0, amplitude=1.0)
    with pytest.raises(ValidationError, match="omega_min"):
        WaveConfig(kind="jonswap", Hs=1.0, Tp=6.0, omega_min=3.0, omega_max=2.0)


def test_short_crested_sea_spreads_directions_as_cos_n() -> None:
    # D(theta) = (2 / pi) cos^2(theta): E[cos^2] = (2 / pi) int cos^4 = 3/4, E[sin] = 0
    cfg = WaveConfig(kind="jonswap", Hs=2.0, Tp=7.0, direction=45, components=2000, spreading=2)
    c = wave_components(cfg, RNG(8))
    rel = c.direction - math.radians(45)
    assert np.all(np.abs(rel) <= math.pi / 2)
    assert np.mean(np.cos(rel) ** 2) == pytest.approx(0.75, abs=0.015)  # std of mean 0.006
    assert abs(np.mean(np.sin(rel))) < 0.03
    assert significant_wave_height(c) == pytest.approx(2.0, rel=0.03)  # energy unchanged
    # long-crested with the same seed: same frequencies and phases, one direction
    long = wave_components(cfg.model_copy(update={"spreading": None}), RNG(8))
    assert np.array_equal(long.phase, c.phase) and np.all(long.direction == math.radians(45))


def test_spreading_is_for_irregular_seas_only() -> None:
    with pytest.raises(ValidationError, match="spreading do not apply to regular"):
        WaveConfig(kind="regular", amplitude=1.0, period=5.0, spreading=2)
