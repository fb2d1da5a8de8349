"""Manual actions: what an operator may do by hand during a live session (hilbench.live).

    manual:
      - name: freeze_hipap
        label: Freeze the HiPAP
        sensor_fault: {sensor: hipap, kind: freeze}
      - name: go_north
        command: {setpoint: {north: 5, east: 0, depth: 100, heading: 0}}
        editable: [setpoint.north, setpoint.east]      # the page's form may change these

A manual action is an event without a trigger: the same actions in the same vocabulary as
`events:` (hilbench.scenario.events). The operator's button gives it its time; it is then
an `at:` event like any scripted one (`event_at`), so a session replays as a scripted case.
The page is untrusted: it may name only a declared action and change only its `editable`
numbers or texts; the result is validated as an Event, so every bound of the schema holds.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, model_validator

from hilbench.scenario.actions import (
    ClearLinkFault,
    ClearSensorFault,
    Command,
    LinkFault,
    RestoreThruster,
    SensorFault,
    ThrusterFailure,
)
from hilbench.scenario.base import Identifier, PlainText, Strict
from hilbench.scenario.environment import EnvironmentChange
from hilbench.scenario.events import ACTIONS, Event

# the actions an operator may take by hand: those of events except `end` (the console's own
# End button, which every session has)
MANUAL_ACTIONS = tuple(a for a in ACTIONS if a != "end")
MAX_MANUAL = 100  # declared actions per case: one button each
MAX_EDITABLE = 16  # editable fields per action
MAX_TEXT = 200  # characters of a value typed into a form
EditableValue = float | int | bool | str


class ManualAction(Strict):
    """An action the live console offers as a button (with a form for `editable` fields)."""

    name: Identifier = Field(description="the button's id; events it fires are named after it")
    label: PlainText = Field("", max_length=80, description="the button's text; default: name")
    editable: list[str] = Field(
        default_factory=list,
        max_length=MAX_EDITABLE,
        description="dotted paths in the action the operator may change, e.g. setpoint.north",
    )
    command: Command | None = Field(None, description="operator commands")
    environment: EnvironmentChange | None = Field(None, description="new current and/or waves")
    sensor_fault: SensorFault | None = Field(None, description="inject a sensor fault")
    clear_sensor_fault: ClearSensorFault | None = Field(None, description="end sensor faults")
    thruster_failure: ThrusterFailure | None = Field(None, description="fail a thruster")
    restore_thruster: RestoreThruster | None = Field(None, description="end its failure")
    link_fault: LinkFault | None = Field(None, description="fault the link")
    clear_link_fault: ClearLinkFault | None = Field(None, description="clear link faults")
    power: Literal["trip", "restore"] | None = Field(None, description="the surface supply")

    @model_validator(mode="before")
    @classmethod
    def _one_action(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        given = [k for k in MANUAL_ACTIONS if data.get(k) is not None]
        if len(given) != 1:
            found = ", ".join(given) if given else "none"
            raise ValueError(
                f"give exactly one action ({', '.join(MANUAL_ACTIONS)}); found {found}"
            )
        for key in ("at", "when", "delay", "end"):
            if key in data:
                raise ValueError(
                    f"{key}: does not go with a manual action (the operator chooses its time;"
                    " End is the console's own button)"
                )
        return data

    @model_validator(mode="after")
    def _editable_exist(self) -> ManualAction:
        spec = self.spec()
        for path in self.editable:
            value = _lookup(spec, path)
            if value is _MISSING:
                raise ValueError(
                    f"editable {path!r} is not a field of this {self.action} (give it a value "
                    "in the action, then it may be edited)"
                )
            if not isinstance(value, EditableValue):
                raise ValueError(f"editable {path!r} is not a number or a text")
        if len(set(self.editable)) != len(self.editable):
            raise ValueError("editable lists a field twice")
        return self

    @property
    def action(self) -> str:
        return next(k for k in MANUAL_ACTIONS if getattr(self, k) is not None)

    def spec(self) -> Any:
        """The action's value as the YAML would write it (units as the schema stores them)."""
        value = getattr(self, self.action)
        return value if isinstance(value, str) else value.model_dump(mode="json", exclude_none=True)

    def defaults(self) -> dict[str, EditableValue]:
        """The editable fields and their declared values (the form's initial values)."""
        spec = self.spec()
        return {path: _lookup(spec, path) for path in self.editable}

    def event_at(self, t: float, name: str, values: dict[str, Any] | None = None) -> Event:
        """The scripted event this action becomes when used at t (s) with the form's
        `values` (editable paths only). ValueError names what the page got wrong."""
        values = values or {}
        stray = sorted(set(values) - set(self.editable))
        if stray:
            raise ValueError(f"{', '.join(stray)[:MAX_TEXT]}: not an editable field of {self.name}")
        spec = self.spec()
        for path, value in values.items():
            if not isinstance(value, EditableValue) or (
                isinstance(value, str) and len(value) > MAX_TEXT
            ):
                raise ValueError(f"{path}: a number or a text of at most {MAX_TEXT} characters")
            spec = _replaced(spec, path.split("."), value)
        return Event.model_validate({"name": name, "at": t, self.action: spec})


_MISSING = object()


def _lookup(spec: Any, path: str) -> Any:
    node = spec
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            return _MISSING
        node = node[key]
    return node


def _replaced(spec: Any, keys: list[str], value: Any) -> Any:
    """spec with spec[k0][k1]... set to value (a copy: the declared action is unchanged)."""
    if not keys:
        return value
    out = dict(spec)
    out[keys[0]] = _replaced(spec[keys[0]], keys[1:], value)
    return out
