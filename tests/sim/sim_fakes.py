"""Minimal stand-ins for the rooms, so the loop's scheduling can be tested on its own."""

from __future__ import annotations

from typing import Any

import numpy as np

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
    NominalModel,
)
from hilbench.sensors.messages import AnyMeasurement, DepthReading
from hilbench.sensors.truth import ShipState, VehicleTruth
from hilbench.sim.loop import Parts


class PointMass:
    """m x_ddot = tau: an oracle a reader can integrate by hand (exact under RK-anything)."""

    default_step = 0.05

    def __init__(self, m: float = 100.0) -> None:
        self.m = m
        self.nu_dot = np.zeros(6)
        self.breakdown: dict[str, np.ndarray] = {"thrust": np.zeros(6)}

    def step(self, x, t, h, tau, current_ned, waves=None, ship_ne=(0.0, 0.0), current_profile=None):  # type: ignore[no-untyped-def]
        self.nu_dot = np.asarray(tau, dtype=float) / self.m
        self.breakdown = {"thrust": np.asarray(tau, dtype=float)}
        x = x.copy()
        x[:6] += h * x[6:] + 0.5 * h * h * self.nu_dot
        x[6:] += h * self.nu_dot
        return x


class OneThruster:
    def __init__(self, max_thrust: float = 100.0) -> None:
        self.ids = ["1"]
        self.T = np.zeros((6, 1))
        self.T[0, 0] = 1.0
        self.max_thrust = max_thrust
        self.speed = np.zeros(1)
        self.thrust = np.zeros(1)
        self.electrical_power = np.zeros(1)
        self.failed: dict[str, str] = {}

    def step(self, h: float, commands: np.ndarray, nu_r: np.ndarray, powered: bool) -> np.ndarray:
        on = powered and "1" not in self.failed
        self.thrust = commands * self.max_thrust if on else np.zeros(1)
        self.speed = commands.copy()
        return self.thrust

    def inject(self, id: str, mode: str, params: dict[str, Any], t: float) -> None:
        self.failed[id] = mode

    def clear(self, id: str, t: float) -> None:
        self.failed.pop(id, None)

    def active_failures(self) -> dict[str, str]:
        return dict(self.failed)


class Supply:
    tripped = False
    total_power = 0.0

    def step(self, h: float, electrical_power_total: float) -> bool:
        return not self.tripped

    def trip(self, t: float) -> None:
        self.tripped = True

    def restore(self, t: float) -> None:
        self.tripped = False


class StillWater:
    def step(self, h: float) -> None:
        pass

    def velocity_ned(self, depth: float) -> np.ndarray:
        return np.zeros(3)


class Ship:
    def state(self, t: float) -> ShipState:
        return ShipState(0.0, 0.0, 0.0)


class FlatSeabed:
    slope = (0.0, 0.0)

    def depth_at(self, north: float, east: float) -> float:
        return 100.0


class DepthOnly:
    """A 1 Hz depth sensor with 0.5 s latency, no noise."""

    def __init__(self) -> None:
        self.queue: list[AnyMeasurement] = []
        self.next_t = 0.0
        self.last = float("nan")

    def sample(self, truth: VehicleTruth) -> None:
        if truth.t >= self.next_t - 1e-9:
            self.queue.append(
                DepthReading("pressure", truth.t, truth.t + 0.5, True, 0.0, truth.depth)
            )
            self.next_t += 1.0

    def deliver(self, t: float) -> list[AnyMeasurement]:
        out = [m for m in self.queue if m.t_arrival <= t + 1e-9]
        self.queue = [m for m in self.queue if m.t_arrival > t + 1e-9]
        for m in out:
            assert isinstance(m, DepthReading)
            self.last = m.depth
        return out

    def log_row(self) -> dict[str, float]:
        return {"sensor.pressure.depth": self.last}

    def inject(self, sensor: str, fault: Any, t: float) -> str:
        return "f1"

    def clear(self, sensor: str, handle_or_kind: str | None, t: float) -> None:
        pass


class ConstantSurge:
    """Commands a constant thrust; raises the alarm `late` after 2 s; crashes on request."""

    def __init__(self, command: float = 0.5, crash_at: float | None = None) -> None:
        self.command = command
        self.crash_at = crash_at
        self.seen: list[ControlInput] = []

    def reset(self, config: ControlConfig) -> None:
        self.seen = []

    def step(self, inp: ControlInput) -> ControlOutput:
        self.seen.append(inp)
        if self.crash_at is not None and inp.t >= self.crash_at:
            raise ZeroDivisionError("division by zero")
        status = ControlStatus(mode="dp", alarms={"late": inp.t >= 2.0})
        return ControlOutput({"1": self.command}, status)


def nominal() -> NominalModel:
    z = np.zeros((6, 6))
    return NominalModel(
        "fake", np.eye(6) * 100, z, z, np.zeros(6), 0.0, 0.0, np.zeros(3), np.zeros(3)
    )


def parts(control: Any = None) -> Parts:
    config = ControlConfig(vessel=nominal(), thrusters=(), sensors=(), control_period=0.1)
    return Parts(
        plant=PointMass(),
        thrusters=OneThruster(),
        supply=Supply(),
        current=StillWater(),
        ship=Ship(),
        seabed=FlatSeabed(),
        sensors=DepthOnly(),
        control=control or ConstantSurge(),
        control_config=config,
    )
