"""Control systems that misbehave, for the runner's ERROR handling (imported by module path)."""

from __future__ import annotations

import time

from hilbench.control.contract import ControlConfig, ControlInput, ControlOutput


class Idle:
    """Commands nothing: the vehicle just floats (a valid, if useless, control system)."""

    def reset(self, config: ControlConfig) -> None:
        self.ids = [t.id for t in config.thrusters]

    def step(self, inp: ControlInput) -> ControlOutput:
        return ControlOutput(dict.fromkeys(self.ids, 0.0))


class Crash(Idle):
    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= 2.0:
            raise RuntimeError("observer matrix not positive definite")
        return super().step(inp)


class Hang(Idle):
    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= 1.0:
            while True:
                time.sleep(0.01)
        return super().step(inp)


class Garbage(Idle):
    def step(self, inp: ControlInput) -> ControlOutput:
        return "\x00\xffnot a telegram"  # type: ignore[return-value]
