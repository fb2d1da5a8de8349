"""A small ControlSystem for the protocol tests (not the reference controller).

Proportional control of the four measured degrees of freedom onto four thrusters, so every
measurement kind and every operator command changes the output in a way a test can compute:
  thruster "1" = clip(0.1 (north_d - north)), "2" = clip(0.1 (east_d - east)),
  thruster "3" = clip(0.05 (depth_d - depth)), "4" = clip(0.2 (psi_d - psi)) with psi from the
  IMU heading, plus 0.01 u_b from the DVL on thruster "1" and 0.01 (hdop) on "2" from the GPS.
"""

from __future__ import annotations

import math

import numpy as np

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
    NominalModel,
    SensorMounting,
    ThrusterInfo,
)
from hilbench.sensors.messages import DepthReading, DvlReading, GpsFix, HipapFix, ImuReading


def _clip(x: float) -> float:
    return max(-1.0, min(1.0, x))


class ProportionalController:
    def reset(self, config: ControlConfig) -> None:
        self.ids = [t.id for t in config.thrusters]
        self.north = self.east = self.depth = self.psi = self.u_b = self.hdop = 0.0
        self.setpoint = {"north": 0.0, "east": 0.0, "depth": 0.0, "heading": 0.0}
        self.mode = "idle"
        self.steps = 0
        self.seen: list[tuple[str, float, float]] = []  # (sensor, t, t_arrival)

    def step(self, inp: ControlInput) -> ControlOutput:
        self.steps += 1
        for m in inp.measurements:
            self.seen.append((m.sensor, m.t, m.t_arrival))
            if isinstance(m, HipapFix):
                self.north, self.east = m.north, m.east
            elif isinstance(m, DepthReading):
                self.depth = m.depth
            elif isinstance(m, ImuReading):
                self.psi = m.heading
            elif isinstance(m, DvlReading):
                self.u_b = m.u_b
            elif isinstance(m, GpsFix):
                self.hdop = m.hdop
        for c in inp.commands:
            if c.kind == "mode":
                self.mode = str(c.payload["mode"])
            elif c.kind == "setpoint":
                self.setpoint.update({k: float(v) for k, v in c.payload.items()})
        err_psi = math.remainder(self.setpoint["heading"] - self.psi, 2 * math.pi)
        commands = [
            _clip(0.1 * (self.setpoint["north"] - self.north) + 0.01 * self.u_b),
            _clip(0.1 * (self.setpoint["east"] - self.east) + 0.01 * self.hdop),
            _clip(0.05 * (self.setpoint["depth"] - self.depth)),
            _clip(0.2 * err_psi),
        ]
        status = ControlStatus(
            mode=self.mode,
            eta_hat=np.array([self.north, self.east, self.depth, 0.0, 0.0, self.psi]),
            alarms={"stale": not inp.measurements},
            signals={"steps": float(self.steps)},
        )
        return ControlOutput(dict(zip(self.ids, commands, strict=False)), status)


class CrashingController(ProportionalController):
    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= 0.3:
            raise RuntimeError("controller fell over")
        return super().step(inp)


def control_config(n_thrusters: int = 4) -> ControlConfig:
    eye = np.eye(6)
    vessel = NominalModel(
        "test",
        eye * 100,
        eye * 10,
        eye,
        np.ones(6),
        1000.0,
        990.0,
        np.zeros(3),
        np.array([0.0, 0.0, -0.1]),
    )
    thrusters = tuple(
        ThrusterInfo(str(i + 1), np.array([0.5, 0.2 * i, 0.0]), np.array([1.0, 0.0, 0.0]), 300, 250)
        for i in range(n_thrusters)
    )
    sensors = (SensorMounting("hipap", "hipap", np.zeros(3), np.zeros(3), 1.0),)
    return ControlConfig(vessel, thrusters, sensors, 0.1, math.radians(63.4), math.radians(10.4))


UTC0 = 1398297600.0  # 2014-04-24T00:00:00Z


def measurements_at(k: int, dt: float = 0.1) -> tuple:
    """A deterministic stream: every kind, at different rates, values changing with k."""
    t = k * dt
    out: list = [
        DepthReading("pressure", t, t + 0.01, True, 101325.0 + 1e4 * (1 + 0.01 * k), 1 + 0.01 * k),
        ImuReading(
            "imu",
            t,
            t + 0.005,
            True,
            (0.05 * k) % (2 * math.pi),
            0,
            (0.05 * k) % (2 * math.pi),
            0.01,
            -0.01,
            0.001,
            0.002,
            0.003,
        ),
    ]
    if k % 2 == 0:
        out.append(
            DvlReading(
                "dvl",
                t,
                t + 0.02,
                True,
                True,
                0.1 * math.sin(k),
                0.0,
                0.01,
                0.1,
                0.0,
                0.0,
                (20.0, 20.1, 20.2, 20.3),
                20.15,
            )
        )
    if k % 5 == 0:
        out.append(
            HipapFix(
                "hipap",
                t,
                t + 0.4,
                True,
                "B01",
                3.0,
                1.0,
                2.0 + 0.3 * k,
                -1.0 + 0.2 * k,
                1 + 0.01 * k,
                10.0 + 0.37 * k,
                -5.0 + 0.11 * k,
                0.3,
                UTC0 + 3600 + t,
            )
        )
        out.append(
            GpsFix(
                "gps",
                t,
                t + 0.05,
                True,
                math.radians(63.4),
                math.radians(10.4),
                8.0,
                -4.0,
                0.5,
                2,
                10,
                0.7 + 0.01 * k,
                UTC0 + 3600 + t,
            )
        )
    return tuple(out)


class TwoPhaseController(ProportionalController):
    """The same controller with its step split (TwoPhaseStep): commands, then the status.
    `events` records each phase, and the tick it belongs to; phase two can fail on request."""

    def __init__(self, fail_status_at: float | None = None) -> None:
        self.fail_status_at = fail_status_at
        self.events: list[str] = []

    def step_commands(self, inp: ControlInput) -> dict[str, float]:
        self._out = super().step(inp)
        self._t = inp.t
        self.events.append(f"commands {self.steps}")
        return self._out.thruster_commands

    def step_status(self) -> ControlStatus:
        self.events.append(f"status {self.steps}")
        if self.fail_status_at is not None and self._t >= self.fail_status_at:
            raise RuntimeError("monitoring fell over")
        return self._out.status

    def step(self, inp: ControlInput) -> ControlOutput:
        return ControlOutput(self.step_commands(inp), self.step_status())


class OverridesStep(TwoPhaseController):
    """A subclass that changes what step() does: it must run in one piece."""

    def step(self, inp: ControlInput) -> ControlOutput:
        out = super().step(inp)
        return ControlOutput({i: 0.0 for i in out.thruster_commands}, out.status)
