"""A control system that holds thrusters 4 and 5 (Minerva's surge pair) at 0.3: the
in-bench twin of the vessel FMU driven by fmpy with those inputs held."""

from __future__ import annotations

from hilbench.control.contract import ControlConfig, ControlInput, ControlOutput

COMMANDS = {"4": 0.3, "5": 0.3}


class ConstantThrust:
    def reset(self, config: ControlConfig) -> None:
        pass

    def step(self, inp: ControlInput) -> ControlOutput:
        return ControlOutput(dict(COMMANDS))
