"""Events of a test case: a trigger (a time, or a condition) and exactly one action.

    - name: hipap_freeze
      at: 120 s                      # or  when: truth.down > 50 m  [delay: 5 s] [edge: rising]
      sensor_fault: {sensor: hipap, kind: freeze, duration: 30 s}

The simulator (hilbench.sim.events) turns each into a ScheduledEvent; `when:` is evaluated
every control period on the latest values with Expression.evaluate_row.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Literal

from pydantic import Field, model_validator

from hilbench.scenario.actions import (
    LINK_FAULT_PARAMETERS,
    SENSOR_FAULT_PARAMETERS,
    THRUSTER_FAILURE_PARAMETERS,
    ClearLinkFault,
    ClearSensorFault,
    Command,
    LinkFault,
    LinkFaultKind,
    PathPattern,
    RestoreThruster,
    SensorFault,
    SensorFaultKind,
    ThrusterFailure,
    ThrusterFailureMode,
)
from hilbench.scenario.base import Identifier, NonNegativeSeconds, Strict
from hilbench.scenario.environment import EnvironmentChange
from hilbench.scenario.expression import parse_expression
from hilbench.scenario.fields import ConditionText

ACTIONS = (
    "command",
    "environment",
    "sensor_fault",
    "clear_sensor_fault",
    "thruster_failure",
    "restore_thruster",
    "link_fault",
    "clear_link_fault",
    "power",
    "end",
)


class Event(Strict):
    """A trigger and exactly one action."""

    name: Identifier | None = Field(
        None,
        description="referred to by criteria (after:, raised(after=...)); default: "
        "<action>_<index>",
    )
    at: NonNegativeSeconds | None = Field(None, description="s, simulated time to fire at")
    when: ConditionText | None = Field(
        None, description="condition on the latest values, checked every control period"
    )
    delay: NonNegativeSeconds = Field(0.0, description="s from the trigger to the action")
    edge: Literal["rising", "falling"] = Field(
        "rising", description="when: fire as the condition becomes true (or false)"
    )
    once: bool = Field(True, description="when: fire only the first time")
    command: Command | None = Field(None, description="operator commands")
    environment: EnvironmentChange | None = Field(None, description="new current and/or waves")
    sensor_fault: SensorFault | None = Field(None, description="inject a sensor fault")
    clear_sensor_fault: ClearSensorFault | None = Field(None, description="end sensor faults")
    thruster_failure: ThrusterFailure | None = Field(None, description="fail a thruster")
    restore_thruster: RestoreThruster | None = Field(None, description="end its failure")
    link_fault: LinkFault | None = Field(None, description="fault the link")
    clear_link_fault: ClearLinkFault | None = Field(
        None, description="{} (all) or {kind: ...}: clear link faults"
    )
    power: Literal["trip", "restore"] | None = Field(None, description="the surface supply")
    end: bool | str | None = Field(None, description="true, or the reason: end the test here")

    @model_validator(mode="before")
    @classmethod
    def _one_trigger_one_action(cls, data: Any) -> Any:
        # a key written as null counts as absent (so that a model_dump validates again)
        if not isinstance(data, dict):
            return data
        given = {k for k, v in data.items() if v is not None}
        triggers = [k for k in ("at", "when") if k in given]
        if len(triggers) != 1:
            raise ValueError(
                "give exactly one trigger, at: <seconds> or when: <condition>"
                + (" (found both)" if triggers else "")
            )
        if "at" in given:
            defaults = {"edge": "rising", "once": True}
            wrong = [k for k, d in defaults.items() if k in given and data[k] != d]
            if wrong:
                raise ValueError(f"{', '.join(wrong)} only go with when:")
        actions = [k for k in ACTIONS if k in given]
        if len(actions) != 1:
            found = ", ".join(actions) if actions else "none"
            raise ValueError(f"give exactly one action ({', '.join(ACTIONS)}); found {found}")
        if data.get("end") is False:
            raise ValueError("end: true ends the test (or give the reason as text)")
        return data

    @property
    def action(self) -> str:
        """Which action this event takes (one of ACTIONS)."""
        return next(k for k in ACTIONS if getattr(self, k) is not None)

    def condition(self) -> Callable[[Mapping[str, Any], float], bool] | None:
        """The `when:` condition as a callable (latest values, t) -> bool; None for `at:`."""
        if self.when is None:
            return None
        return parse_expression(self.when).holds_row

    @property
    def action_spec(self) -> Any:
        """The action's model (or 'trip'/'restore' for power, the reason for end)."""
        value = getattr(self, self.action)
        if self.action == "end":
            return "end of test" if value is True else str(value)
        return value


# the kinds and parameter tables, also importable from here (the rooms they mirror test them)
__all__ = [
    "ACTIONS",
    "LINK_FAULT_PARAMETERS",
    "SENSOR_FAULT_PARAMETERS",
    "THRUSTER_FAILURE_PARAMETERS",
    "Event",
    "LinkFaultKind",
    "PathPattern",
    "SensorFaultKind",
    "ThrusterFailureMode",
]
