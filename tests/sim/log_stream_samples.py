"""Control systems that stop a run part way, for the streamed log (imported by module path)."""

from __future__ import annotations

import os
import signal
import time

from hilbench.control.contract import ControlConfig, ControlInput, ControlOutput

HANG_AT = 2.0  # s, simulated
KILL_AT = 12.0  # s, simulated
INTERRUPT_AT = 3.0  # s, simulated


class Idle:
    def reset(self, config: ControlConfig) -> None:
        self.ids = [t.id for t in config.thrusters]

    def step(self, inp: ControlInput) -> ControlOutput:
        return ControlOutput(dict.fromkeys(self.ids, 0.0))


class HangAt(Idle):
    """Never answers from HANG_AT on: the wall-clock limit stops it."""

    def step(self, inp: ControlInput) -> ControlOutput:
        while inp.t >= HANG_AT:
            time.sleep(0.01)
        return super().step(inp)


class KillAt(Idle):
    """Takes the whole process down (SIGKILL) at KILL_AT: nothing can clean up after it."""

    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= KILL_AT:
            os.kill(os.getpid(), signal.SIGKILL)
        return super().step(inp)


class InterruptAt(Idle):
    """Ctrl-C arrives while it steps at INTERRUPT_AT: the process is going down."""

    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= INTERRUPT_AT:
            raise KeyboardInterrupt
        return super().step(inp)
