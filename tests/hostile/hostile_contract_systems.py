"""Deliberately wrong control systems, each breaking the contract in one way from t = 0.3 s
(three control periods in): run in-process, over TCP and over serial by the
test_contract_* tests. Until then each holds every thruster at zero with a valid status."""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
    NominalModel,
    ThrusterInfo,
)

FAIL_AT = 0.3  # s; the log must keep the rows before it (t = 0, 0.1, 0.2)


class Quiet:
    """Zero on every thruster, a valid status; `wrong(inp)` takes over from FAIL_AT."""

    def reset(self, config: ControlConfig) -> None:
        self.ids = [t.id for t in config.thrusters]

    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= FAIL_AT - 1e-9:
            return self.wrong(inp)
        return ControlOutput(dict.fromkeys(self.ids, 0.0), ControlStatus(mode="dp"))

    def wrong(self, inp: ControlInput) -> Any:
        return ControlOutput(dict.fromkeys(self.ids, 0.0), ControlStatus(mode="dp"))


class UnknownIds(Quiet):
    def wrong(self, inp: ControlInput) -> Any:
        return ControlOutput({f"x{i}": 0.1 for i in self.ids}, ControlStatus(mode="dp"))


class StringThrust(Quiet):
    def wrong(self, inp: ControlInput) -> Any:
        return ControlOutput({self.ids[0]: "0.5"}, ControlStatus(mode="dp"))


class NoneThrust(Quiet):
    def wrong(self, inp: ControlInput) -> Any:
        return ControlOutput({self.ids[0]: None}, ControlStatus(mode="dp"))


class ListOfThrusts(Quiet):
    def wrong(self, inp: ControlInput) -> Any:
        return ControlOutput([0.1] * len(self.ids), ControlStatus(mode="dp"))


class NoneStatus(Quiet):
    def wrong(self, inp: ControlInput) -> Any:
        return ControlOutput(dict.fromkeys(self.ids, 0.0), None)


class InfiniteEstimate(Quiet):
    def wrong(self, inp: ControlInput) -> Any:
        eta = np.array([0.0, 0.0, math.inf, 0.0, 0.0, 0.0])
        return ControlOutput(dict.fromkeys(self.ids, 0.0), ControlStatus("dp", eta_hat=eta))


class ExitInStep(Quiet):
    def wrong(self, inp: ControlInput) -> Any:
        sys.exit("the controller gave up")


class RaiseInReset(Quiet):
    def reset(self, config: ControlConfig) -> None:
        raise RuntimeError("no tuning for vessel " + config.vessel.name)


class NotAvailableUntilFirstFix(Quiet):
    """Correct: before its first fix (FAIL_AT here) the estimate is not available (NaN),
    one signal never is (None); every link must pass it and log them as undefined."""

    def step(self, inp: ControlInput) -> ControlOutput:
        fixed = inp.t >= FAIL_AT - 1e-9
        eta = np.array([1.0, 2.0, 100.0, 0.0, 0.0, 0.5]) if fixed else np.full(6, math.nan)
        status = ControlStatus("dp", eta_hat=eta, signals={"quality": math.nan, "gone": None})  # type: ignore[dict-item]
        return ControlOutput(dict.fromkeys(self.ids, 0.0), status)


class ProcessDiesInStep(Quiet):
    """Over a wire link only: its process ends itself (os._exit) after a last word."""

    def wrong(self, inp: ControlInput) -> Any:
        import os

        sys.stderr.write("fatal: thruster driver lost\n")
        sys.stderr.flush()
        os._exit(7)


def two_thruster_config() -> ControlConfig:
    """A small configuration for a link tested without a simulation."""
    eye = np.eye(6)
    vessel = NominalModel("test", eye * 100, eye * 10, eye, np.ones(6), 1000.0, 990.0,
                          np.zeros(3), np.zeros(3))  # fmt: skip
    thrusters = tuple(
        ThrusterInfo(i, np.zeros(3), np.array([1.0, 0.0, 0.0]), 300.0, 250.0) for i in "12"
    )
    return ControlConfig(vessel, thrusters, (), 0.1)


class TwoPhaseBadAlarm(Quiet):
    """Its telegram first, then its status (TwoPhaseStep): the status breaks the contract,
    after the telegram of that step has left."""

    def step_commands(self, inp: ControlInput) -> dict[str, float]:
        self.t = inp.t
        return dict.fromkeys(self.ids, 0.0)

    def step_status(self) -> ControlStatus:
        alarms = {"lost": 1} if self.t >= FAIL_AT - 1e-9 else {"lost": False}
        return ControlStatus("dp", alarms=alarms)  # type: ignore[dict-item]

    def step(self, inp: ControlInput) -> ControlOutput:
        commands = self.step_commands(inp)
        return ControlOutput(commands, self.step_status())
