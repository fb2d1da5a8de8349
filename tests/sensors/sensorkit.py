"""Small helpers for the sensor tests: truths and suites built from one sensor config."""

from __future__ import annotations

from typing import Any

import numpy as np

from hilbench.sensors.config import SensorSuiteConfig
from hilbench.sensors.suite import SensorSuite
from hilbench.sensors.truth import ShipState, VehicleTruth


def truth(
    t: float,
    eta: tuple[float, ...] = (0.0, 0.0, 50.0, 0.0, 0.0, 0.0),
    nu: tuple[float, ...] = (0.0,) * 6,
    current: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ship: ShipState | None = None,
    seabed_depth: float = 70.0,
    seabed_slope: tuple[float, float] = (0.0, 0.0),
) -> VehicleTruth:
    return VehicleTruth(
        t=t,
        eta=np.array(eta, dtype=float),
        nu=np.array(nu, dtype=float),
        nu_dot=np.zeros(6),
        current_ned=np.array(current, dtype=float),
        ship=ship or ShipState(0.0, 0.0, 0.0),
        seabed_depth=seabed_depth,
        seabed_slope=seabed_slope,
    )


def suite_of(*sensors: dict[str, Any], seed: int = 7) -> SensorSuite:
    config = SensorSuiteConfig.model_validate({"sensors": list(sensors)})
    return SensorSuite(config, np.random.default_rng(seed))


def run(suite: SensorSuite, seconds: float, h: float = 0.02, **kw: Any) -> list[Any]:
    """Step the suite with a constant truth; every message delivered, in order."""
    out: list[Any] = []
    for k in range(round(seconds / h) + 1):
        t = k * h
        suite.sample(truth(t, **kw))
        out.extend(suite.deliver(t))
    return out
