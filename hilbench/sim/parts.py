"""What the closed loop needs of each room, as structural interfaces.

The loop is written against these so it can be read (and tested) on its own; the concrete
parts are hilbench.vessel.plant.Plant, hilbench.vessel.thrusters.ThrusterBank,
hilbench.vessel.power.PowerSupply, hilbench.environment.*, hilbench.sensors.SensorSuite.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from hilbench.sensors.messages import AnyMeasurement
from hilbench.sensors.truth import ShipState, VehicleTruth


class PlantPart(Protocol):
    @property
    def default_step(self) -> float: ...
    @property
    def nu_dot(self) -> np.ndarray: ...

    def step(
        self,
        x: np.ndarray,
        t: float,
        h: float,
        tau: np.ndarray,
        current_ned: np.ndarray,
        waves: Any = None,
        ship_ne: tuple[float, float] = (0.0, 0.0),
        current_profile: Any = None,
    ) -> np.ndarray: ...

    @property
    def breakdown(self) -> Any: ...


class ThrustersPart(Protocol):
    @property
    def ids(self) -> list[str]: ...
    @property
    def T(self) -> np.ndarray: ...
    @property
    def speed(self) -> np.ndarray: ...
    @property
    def thrust(self) -> np.ndarray: ...
    @property
    def electrical_power(self) -> np.ndarray: ...

    def step(
        self, h: float, commands: np.ndarray, nu_r: np.ndarray, powered: bool
    ) -> np.ndarray: ...

    def inject(self, id: str, mode: str, params: dict[str, Any], t: float) -> None: ...

    def clear(self, id: str, t: float) -> None: ...

    def active_failures(self) -> dict[str, str]: ...


class SupplyPart(Protocol):
    @property
    def tripped(self) -> bool: ...
    @property
    def total_power(self) -> float: ...

    def step(self, h: float, electrical_power_total: float) -> bool: ...

    def trip(self, t: float) -> None: ...

    def restore(self, t: float) -> None: ...


class CurrentPart(Protocol):
    def step(self, h: float) -> None: ...

    def velocity_ned(self, depth: float) -> np.ndarray: ...


class ShipPart(Protocol):
    def state(self, t: float) -> ShipState: ...


class SeabedPart(Protocol):
    @property
    def slope(self) -> tuple[float, float]: ...

    def depth_at(self, north: float, east: float) -> float: ...


class SensorsPart(Protocol):
    def sample(self, truth: VehicleTruth) -> None: ...

    def deliver(self, t: float) -> list[AnyMeasurement]: ...

    def log_row(self) -> dict[str, float]: ...

    def inject(self, sensor: str, fault: Any, t: float) -> str: ...

    def clear(self, sensor: str, handle_or_kind: str | None, t: float) -> None: ...
