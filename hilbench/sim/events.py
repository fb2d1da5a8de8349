"""Scheduled events: a trigger (a time, or a condition on the latest logged values) and an
action on the running simulation. The scenario room builds these from a test case."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    from hilbench.sim.loop import Simulation

Condition = Callable[[Mapping[str, float], float], bool]
Action = Callable[["Simulation", float], str]  # returns a one-line detail for the record


@dataclass
class Trigger:
    at: float | None = None  # s
    when: Condition | None = None
    delay: float = 0.0  # s after the condition became true
    edge: Literal["rising", "falling"] = "rising"
    once: bool = True


@dataclass
class ScheduledEvent:
    name: str
    kind: str  # command | sensor_fault | clear_sensor_fault | thruster | link | power | end | ...
    trigger: Trigger
    action: Action
    _previous: bool = field(default=False, repr=False)
    _due: float | None = field(default=None, repr=False)
    _fired: int = field(default=0, repr=False)

    def due(self, values: Mapping[str, float], t: float, eps: float) -> bool:
        """Whether the event fires now. Time triggers fire at the first step at or after `at`."""
        if self._fired and self.trigger.once:
            return False
        trig = self.trigger
        if trig.at is not None:
            return t >= trig.at + trig.delay - eps
        assert trig.when is not None
        now = bool(trig.when(values, t))
        edge = (
            (now and not self._previous) if trig.edge == "rising" else (self._previous and not now)
        )
        self._previous = now
        if edge and self._due is None:
            self._due = t + trig.delay
        if self._due is not None and t >= self._due - eps:
            self._due = None
            return True
        return False

    def fire(self, sim: Simulation, t: float) -> str:
        self._fired += 1
        return self.action(sim, t)
