"""The in-process link: a direct call, with the link's faults emulated at message level.

So a failure test of the link (a silent control system, lost or late telegrams) runs in CI
without sockets. Semantics match the wire links (hilbench.protocol): a telegram that is lost
or corrupted never reaches the thrusters; after `watchdog_timeout` without a valid telegram
the bench's watchdog commands every thruster to zero and sets `link.watchdog`.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hilbench.control.contract import ControlConfig, ControlInput, ControlOutput, ControlSystem

LINK_FAULTS = ("latency", "jitter", "packet_loss", "corrupt", "disconnect", "silent")


@dataclass
class InProcessLink:
    """Wraps the control system; itself meets the contract, so the loop does not change."""

    inner: ControlSystem
    rng: np.random.Generator
    watchdog_timeout: float = 1.0  # s without a valid telegram before thrusters stop
    faults: dict[str, dict[str, Any]] = field(default_factory=dict)
    _in_flight: deque[tuple[float, ControlOutput]] = field(default_factory=deque)
    _last_valid: float = 0.0
    _held: ControlOutput | None = None
    watchdog: bool = False
    dropped: int = 0

    def reset(self, config: ControlConfig) -> None:
        self.inner.reset(config)
        self._zero = {t.id: 0.0 for t in config.thrusters}

    def inject(self, kind: str, params: dict[str, Any]) -> None:
        if kind not in LINK_FAULTS:
            raise ValueError(f"unknown link fault {kind!r}; known: {', '.join(LINK_FAULTS)}")
        self.faults[kind] = dict(params)

    def clear(self, kind: str | None) -> None:
        if kind is None:
            self.faults.clear()
        else:
            self.faults.pop(kind, None)

    def step(self, inp: ControlInput) -> ControlOutput:
        t = inp.t
        if "disconnect" in self.faults:
            inp = ControlInput(t=t, measurements=(), commands=inp.commands)
        out = self.inner.step(inp)
        if not isinstance(out, ControlOutput):
            raise TypeError(f"step() returned {type(out).__name__}, not ControlOutput")
        if not self._lost():
            self._in_flight.append((t + self._delay(), out))
        while self._in_flight and self._in_flight[0][0] <= t + 1e-9:
            self._held = self._in_flight.popleft()[1]
            self._last_valid = t
        self.watchdog = t - self._last_valid > self.watchdog_timeout
        if self.watchdog or self._held is None:
            status = (self._held or out).status
            return ControlOutput(dict(self._zero), status)
        return ControlOutput(self._held.thruster_commands, out.status)

    def _lost(self) -> bool:
        if "silent" in self.faults or "disconnect" in self.faults:
            self.dropped += 1
            return True
        for kind in ("packet_loss", "corrupt"):
            if kind in self.faults:
                p = float(self.faults[kind].get("probability", self.faults[kind].get("rate", 1.0)))
                if self.rng.random() < p:
                    self.dropped += 1
                    return True
        return False

    def _delay(self) -> float:
        delay = float(self.faults.get("latency", {}).get("extra", 0.0))
        if "jitter" in self.faults:
            delay += abs(float(self.faults["jitter"].get("std", 0.05)) * self.rng.standard_normal())
        return delay

    def log_row(self) -> dict[str, float]:
        return {
            "link.watchdog": 1.0 if self.watchdog else 0.0,
            "link.dropped": float(self.dropped),
            "link.faults": float(len(self.faults)),
            "link.age": math.nan,
        }
