"""Control systems that attack the process running them (imported by module path).

Each behaves for its first simulated second, then misbehaves, so that the item has started
for certain; each is bounded, so that a bench that failed to stop it still ends the test.
"""

from __future__ import annotations

import os
import signal
import sys
import time

from hilbench.control.contract import ControlConfig, ControlInput, ControlOutput

AFTER = 1.0  # s of simulated time before the attack
BOUND_S = 60.0  # wall-clock s after which a hang gives up by itself (a test failure)


class Idle:
    def reset(self, config: ControlConfig) -> None:
        self.ids = [t.id for t in config.thrusters]

    def step(self, inp: ControlInput) -> ControlOutput:
        return ControlOutput(dict.fromkeys(self.ids, 0.0))


class OsExit(Idle):
    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= AFTER:
            os._exit(3)
        return super().step(inp)


class SysExit(Idle):
    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= AFTER:
            sys.exit("controller shutting down")
        return super().step(inp)


class RaisesKeyboardInterrupt(Idle):
    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= AFTER:
            raise KeyboardInterrupt
        return super().step(inp)


class StubbornHang(Idle):
    """Ignores SIGALRM and swallows every exception around a blocking call: a bare
    `except:` retry loop, as real control code has."""

    def reset(self, config: ControlConfig) -> None:
        super().reset(config)
        signal.signal(signal.SIGALRM, signal.SIG_IGN)

    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= AFTER:
            end = time.monotonic() + BOUND_S
            while time.monotonic() < end:
                try:  # noqa: SIM105 (the attack is the bare except, spelt as users spell it)
                    time.sleep(0.01)
                except BaseException:
                    pass
        return super().step(inp)


class MemoryHog(Idle):
    """250 MB more every step (written, so resident), up to 3 GB."""

    def reset(self, config: ControlConfig) -> None:
        super().reset(config)
        self.hoard: list[bytes] = []

    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= AFTER and len(self.hoard) < 12:
            self.hoard.append(b"x" * (250 << 20))
        return super().step(inp)


class Chatty(Idle):
    """1 MB on stdout and on stderr every step (Python), and 64 KB straight to fd 1."""

    def step(self, inp: ControlInput) -> ControlOutput:
        print("o" * (1 << 20))
        print("e" * (1 << 20), file=sys.stderr)
        os.write(1, b"n" * (1 << 16))
        return super().step(inp)


class KillsItsWorker(Idle):
    """kill -9 of the process that runs the item's process: an xdist worker killed."""

    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= AFTER:
            os.kill(os.getppid(), signal.SIGKILL)
            time.sleep(BOUND_S)
        return super().step(inp)


class Slow(Idle):
    """Passes, slowly: 0.1 s of wall clock per simulated second at 10 Hz control."""

    def step(self, inp: ControlInput) -> ControlOutput:
        time.sleep(0.01)
        return super().step(inp)


class Hang(Idle):
    """Hangs politely (SIGALRM would stop it), for a run that is killed from outside."""

    def step(self, inp: ControlInput) -> ControlOutput:
        if inp.t >= AFTER:
            time.sleep(BOUND_S)
        return super().step(inp)
