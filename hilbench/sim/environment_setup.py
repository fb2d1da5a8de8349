"""The test case's sea (hilbench.scenario.environment) as the environment room's models."""

from __future__ import annotations

import math

import numpy as np

from hilbench.environment.current import CurrentConfig, GaussMarkov
from hilbench.environment.seabed import SeabedConfig
from hilbench.environment.ship import ShipConfig, ShipPath
from hilbench.environment.waves import WaveComponents, WaveConfig, wave_components
from hilbench.scenario.environment import Environment


def current_config(env: Environment) -> CurrentConfig:
    c = env.current
    if c is None:
        return CurrentConfig(speed=0.0, direction=0.0)
    if c.model == "constant":
        return CurrentConfig(speed=c.speed, direction=c.direction)
    speed = GaussMarkov(
        mean=c.speed, mu=c.mu, sigma=c.sigma, initial=c.speed, min=c.min_speed, max=c.max_speed
    )
    if c.direction_sigma > 0:
        lo, hi = c.direction - 180.0, c.direction + 180.0
        direction: float | GaussMarkov = GaussMarkov(
            mean=c.direction, mu=0.0, sigma=c.direction_sigma, min=lo, max=hi
        )
    else:
        direction = c.direction
    return CurrentConfig(speed=speed, direction=direction)


def make_waves(env: Environment, rng: np.random.Generator) -> WaveComponents | None:
    w = env.waves
    if w is None:
        return None
    if w.model == "regular":
        if w.amplitude == 0:
            return None
        cfg = WaveConfig(
            kind="regular", amplitude=w.amplitude, period=w.period, direction=w.direction
        )
    else:
        cfg = WaveConfig(
            kind="jonswap",
            Hs=w.hs,
            Tp=w.tp,
            gamma=w.gamma,
            direction=w.direction,
            components=w.components,
        )
    return wave_components(cfg, rng)


def ship_config(env: Environment) -> ShipConfig:
    s = env.ship
    path = ShipPath(waypoints=list(s.path), speed=s.speed) if s.path and s.speed > 0 else None
    return ShipConfig(north=s.north, east=s.east, heading=s.heading, path=path)


def seabed_config(env: Environment) -> SeabedConfig:
    b = env.seabed
    grade = math.tan(math.radians(b.slope))
    direction = math.radians(b.slope_direction)
    return SeabedConfig(
        depth=b.depth, slope=(grade * math.cos(direction), grade * math.sin(direction))
    )
