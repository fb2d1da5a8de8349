import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hilbench.environment.current import CurrentConfig, CurrentModel
from hilbench.yamlload import InputError, load_model


def gm_speed(mu: float, sigma: float, mean: float = 0.5, **kw: float) -> CurrentConfig:
    return CurrentConfig.model_validate(
        {"speed": {"mean": mean, "mu": mu, "sigma": sigma, "min": 0.0, **kw}, "direction": 0.0}
    )


def sample(config: CurrentConfig, h: float, n: int, seed: int = 3) -> np.ndarray:
    model = CurrentModel(config, np.random.default_rng(seed))
    out = np.empty(n)
    for k in range(n):
        model.step(h)
        out[k] = model.speed
    return out


@pytest.mark.parametrize("h", [0.1, 1.0])
def test_gauss_markov_statistics_match_eq_3_20_at_any_step(h: float) -> None:
    mu, sigma, mean = 0.5, 0.1, 0.5
    n = round(20000 / h)  # 20 000 s: 10 000 correlation times
    x = sample(gm_speed(mu, sigma, mean), h, n)
    std = sigma / math.sqrt(2 * mu)  # stationary: var = sigma^2 / (2 mu)
    assert abs(x.mean() - mean) < 0.05 * std
    assert x.var() == pytest.approx(std**2, rel=0.05)
    d = x - x.mean()
    lag1 = float(np.dot(d[:-1], d[1:]) / np.dot(d, d))
    assert lag1 == pytest.approx(math.exp(-mu * h), rel=0.05)


def test_saturation_limits_hold() -> None:
    x = sample(gm_speed(0.01, 0.2, 0.5, max=0.7), 0.5, 20000)
    assert x.min() >= 0.0 and x.max() <= 0.7
    assert x.max() == 0.7  # the process does push on the limit: the clip is what holds it


def test_random_walk_stays_inside_limits() -> None:
    cfg = CurrentConfig.model_validate(
        {"speed": {"mean": 0.3, "mu": 0, "sigma": 0.05, "min": 0.1, "max": 0.5}}
    )
    x = sample(cfg, 0.2, 20000)
    assert x.min() >= 0.1 and x.max() <= 0.5
    # mu = 0: increments have variance sigma^2 h away from the limits
    inc = np.diff(x)
    free = inc[(x[:-1] > 0.2) & (x[:-1] < 0.4)]
    assert free.var() == pytest.approx(0.05**2 * 0.2, rel=0.05)


def test_constant_current_points_where_it_flows_toward() -> None:
    # thesis 5.4: 0.3 m/s northwards plus 0.2 m/s westwards
    speed = math.hypot(0.3, 0.2)
    direction = math.degrees(math.atan2(-0.2, 0.3))  # -33.7 deg: toward north-north-west
    model = CurrentModel(CurrentConfig(speed=speed, direction=direction), np.random.default_rng(0))
    model.step(1.0)
    np.testing.assert_allclose(model.velocity_ned(50.0), [0.3, -0.2, 0.0], atol=1e-12)
    assert model.direction == pytest.approx(math.radians(direction) + 2 * math.pi)


def test_direction_process_is_in_degrees_in_yaml() -> None:
    cfg = CurrentConfig.model_validate(
        {"speed": 1.0, "direction": {"mean": 90, "mu": 0.1, "sigma": 2.0, "min": 80, "max": 100}}
    )
    model = CurrentModel(cfg, np.random.default_rng(5))
    directions = []
    for _ in range(5000):
        model.step(0.5)
        directions.append(model.direction)
    assert min(directions) >= math.radians(80) and max(directions) <= math.radians(100)
    # stationary std sigma / sqrt(2 mu) = 2 / sqrt(0.2) = 4.47 deg
    assert math.degrees(float(np.std(directions))) == pytest.approx(4.47, rel=0.15)


def test_depth_profile_factor_and_speed() -> None:
    rng = np.random.default_rng(0)
    cfg = CurrentConfig.model_validate(
        {"speed": 0.4, "direction": 90, "profile": {"points": [[0, 1.0], [100, 0.5]]}}
    )
    m = CurrentModel(cfg, rng)
    assert m.velocity_ned(50.0)[1] == pytest.approx(0.4 * 0.75)
    assert m.velocity_ned(500.0)[1] == pytest.approx(0.4 * 0.5)  # constant beyond the end
    cfg = CurrentConfig.model_validate(
        {"speed": 0.4, "profile": {"kind": "speed", "points": [[0, 0.4], [100, 0.1]]}}
    )
    m = CurrentModel(cfg, rng)
    assert m.velocity_ned(100.0)[0] == pytest.approx(0.1)
    m.set(speed=0.8)  # the measured profile scales with the process speed
    assert m.velocity_ned(100.0)[0] == pytest.approx(0.2)


def test_scripted_change_moves_value_and_mean() -> None:
    m = CurrentModel(gm_speed(0.5, 0.1, 0.5, max=2.0), np.random.default_rng(1))
    m.set(speed=0.9, direction=math.pi)
    assert m.speed == 0.9
    np.testing.assert_allclose(m.velocity_ned(0.0), [-0.9, 0.0, 0.0], atol=1e-12)
    x = []
    for _ in range(20000):
        m.step(0.1)
        x.append(m.speed)
    assert np.mean(x) == pytest.approx(0.9, abs=0.02)  # std 0.1, far from the limits
    with pytest.raises(ValueError, match="outside the limits"):
        m.set(speed=2.5)


def test_same_seed_same_current_bit_for_bit() -> None:
    cfg = gm_speed(0.2, 0.05)
    assert np.array_equal(sample(cfg, 0.1, 500, seed=9), sample(cfg, 0.1, 500, seed=9))


def test_bad_current_config_is_positioned(tmp_path: Path) -> None:
    f = tmp_path / "c.yaml"
    f.write_text("speed:\n  mean: 0.5\n  mu: -1\n  sigma: 0.1\n  min: 0\n")
    with pytest.raises(InputError, match=r"c.yaml:3:7: speed.mu: Input should be greater"):
        load_model(CurrentConfig, f)
    line = "speed: {mean: 0.3, mu: 0.1, sigma: 0.1, min: 0, maxx: 1}"
    f.write_text(line + "\n")
    column = line.index("maxx") + 1
    with pytest.raises(InputError, match=rf"c.yaml:1:{column}: speed.maxx: unknown key"):
        load_model(CurrentConfig, f)
    f.write_text("speed: -0.2\n")
    with pytest.raises(InputError, match=r"c.yaml:1:8: speed: .*speed must be >= 0"):
        load_model(CurrentConfig, f)
    f.write_text("speed: fast\n")
    with pytest.raises(InputError, match=r"expected a number .* or a Gauss-Markov process"):
        load_model(CurrentConfig, f)
    f.write_text("speed: {mean: 0.5, mu: 0.1, sigma: 0.1}\n")
    with pytest.raises(InputError, match="min >= 0"):
        load_model(CurrentConfig, f)
    f.write_text("direction: {mean: 0, mu: 0, sigma: 1, min: -10}\n")
    with pytest.raises(InputError, match=r"random walk .* needs both min and max"):
        load_model(CurrentConfig, f)


def test_json_schema_documents_number_or_process() -> None:
    schema = CurrentConfig.model_json_schema()
    speed = schema["properties"]["speed"]
    assert speed["anyOf"][0] == {"type": "number"}
    assert "GaussMarkov" in speed["anyOf"][1]["$ref"]


def test_profile_for_the_umbilical_matches_velocity_at_every_depth() -> None:
    cfg = CurrentConfig.model_validate(
        {
            "speed": {"mean": 0.5, "mu": 0.1, "sigma": 0.05, "min": 0, "max": 1},
            "direction": 60,
            "profile": {"kind": "speed", "points": [[0, 0.5], [40, 0.4], [200, 0.1]]},
        }
    )
    m = CurrentModel(cfg, np.random.default_rng(2))
    for _ in range(50):
        m.step(1.0)
    profile = m.profile_ned()
    assert profile is not None
    depths, v = profile
    for depth in (0.0, 10.0, 40.0, 123.0, 200.0, 350.0):
        # the plant interpolates the points linearly and holds the ends
        expected = [np.interp(depth, depths, v[:, j]) for j in range(3)]
        np.testing.assert_allclose(m.velocity_ned(depth), expected, atol=1e-12)
    # at 40 m the measured 0.4 m/s scaled by U(t) / U_mean, toward 60 deg
    north = m.speed * (0.4 / 0.5) * math.cos(math.radians(60))
    assert m.velocity_ned(40.0)[0] == pytest.approx(north, rel=1e-12)
    assert CurrentModel(CurrentConfig(speed=0.3), np.random.default_rng(0)).profile_ned() is None


@settings(max_examples=50, deadline=None)
@given(
    mu=st.floats(0.0, 2.0),
    sigma=st.floats(0.0, 1.0),
    lo=st.floats(0.0, 0.5),
    width=st.floats(0.0, 1.0),
    h=st.floats(0.01, 5.0),
)
def test_saturation_holds_for_any_process(
    mu: float, sigma: float, lo: float, width: float, h: float
) -> None:
    hi = lo + width
    cfg = gm_speed(mu, sigma, mean=lo + 0.5 * width, min=lo, max=hi)
    x = sample(cfg, h, 200)
    assert np.all(x >= lo) and np.all(x <= hi)
