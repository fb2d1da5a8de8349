"""The test case: one YAML file (after `extends:` and `matrix:`) as a pydantic model."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, PrivateAttr, ValidationInfo, field_validator, model_validator

from hilbench.scenario import bounds
from hilbench.scenario.base import PlainText, PositiveSeconds, Strict
from hilbench.scenario.criteria import Criterion
from hilbench.scenario.environment import Environment
from hilbench.scenario.events import Event
from hilbench.scenario.manual import MAX_MANUAL, ManualAction
from hilbench.scenario.requires import DrawnValues, Requires
from hilbench.scenario.setup import (
    ControlSetup,
    InitialState,
    LinkSetup,
    Sensors,
    SensorSetup,
    Uncertainty,
    Vessel,
)
from hilbench.scenario.sources import Doc
from hilbench.yamlload import Loc, Mark, Problem

# empty: not given (the loader sets the file name); [...]: the parameters of a matrix item
TEST_ID = r"^([A-Za-z0-9][A-Za-z0-9_.\-]*(\[[^\[\]]*\])?)?$"
TAG = r"^[A-Za-z_][A-Za-z0-9_]*$"
MatrixValue = str | int | float | bool


class TestCase(Strict):
    """One test item. Times in s, lengths in m, angles in degrees (the schema converts)."""

    __test__ = False  # not a pytest class

    id: str = Field(
        "", pattern=TEST_ID, description="unique id; default: the file name without .yaml"
    )
    title: str = Field("", description="one line for the report")
    category: Literal["functional", "failure", "performance", "integration"] = Field(
        "functional", description="kind of test"
    )
    tags: list[Annotated[str, Field(pattern=TAG)]] = Field(
        default_factory=list, description="pytest markers (select with -m)"
    )
    requirements: list[PlainText] = Field(
        default_factory=list, description="requirement ids covered"
    )
    fmea: list[PlainText] = Field(default_factory=list, description="FMEA item ids covered")
    purpose: str = Field("", description="what the test shows")
    preconditions: list[str] = Field(default_factory=list, description="stated before the run")
    extends: str | None = Field(
        None, description="path of a base test case, relative to this file; merged under it"
    )
    matrix: dict[str, list[MatrixValue] | DrawnValues] | None = Field(
        None,
        description="parameter -> values, or values drawn from the vehicle ({from: thrusters, "
        "where: {axis: horizontal}}); one item per combination, ${name} substituted",
    )
    requires: Requires = Field(
        default_factory=lambda: Requires.model_validate({}),
        description="what the vehicle must have (sensors, thrusters, ...); on one that lacks "
        "it the item is SKIPPED with the reason",
    )

    vessel: Vessel = Field(description="vessel fixture name, or {fixture, overrides}")
    sensors: Sensors = Field(
        default_factory=SensorSetup,
        description="sensor suite fixture name or {fixture, overrides}; default: the vessel's",
    )
    uncertainty: Uncertainty = Field(
        default_factory=Uncertainty, description="seeded errors on the plant model; off by default"
    )
    environment: Environment = Field(
        default_factory=Environment, description="current, waves, seabed, ship"
    )
    link: LinkSetup = Field(
        default_factory=LinkSetup, description="how the control system is reached and paced"
    )
    control: ControlSetup = Field(
        default_factory=lambda: ControlSetup(reference={}),
        description="the control system under test; default: the reference one",
    )
    initial: InitialState = Field(
        default_factory=InitialState, description="vehicle state at t = 0 (m, deg, m/s, deg/s)"
    )
    duration: PositiveSeconds = Field(description="s of simulated time")
    seed: int = Field(
        0, ge=0, le=bounds.MAX_SEED, description="seeds every random generator of the run"
    )
    step: PositiveSeconds | None = Field(None, description="s, plant step; default: the bench's")
    control_period: PositiveSeconds | None = Field(
        None, description="s between control-system calls; default: the bench's"
    )
    log_period: PositiveSeconds | None = Field(
        None, description="s between log rows; default: the bench's"
    )
    events: list[Event] = Field(default_factory=list, description="in any order")
    criteria: list[Criterion] = Field(default_factory=list, description="acceptance criteria")
    manual: list[ManualAction] = Field(
        default_factory=list,
        max_length=MAX_MANUAL,
        description="actions the live console offers as buttons (hilbench run --live)",
    )

    _source: str = PrivateAttr("")
    _doc: Doc = PrivateAttr(default_factory=lambda: Doc({}))
    _parameters: dict[str, Any] = PrivateAttr(default_factory=dict)
    _unmet: str = PrivateAttr("")
    _vehicle: dict[str, Any] = PrivateAttr(default_factory=dict)

    @field_validator("duration")
    @classmethod
    def _duration_bound(cls, v: float) -> float:
        message = bounds.duration_message(v)
        if message:
            raise ValueError(message)
        return v

    @field_validator("step", "control_period", "log_period")
    @classmethod
    def _period_bound(cls, v: float | None) -> float | None:
        message = None if v is None else bounds.period_message(v)
        if message:
            raise ValueError(message)
        return v

    @field_validator("events", "criteria", mode="before")
    @classmethod
    def _count_bound(cls, v: Any, info: ValidationInfo) -> Any:
        most = bounds.MAX_EVENTS if info.field_name == "events" else bounds.MAX_CRITERIA
        message = (
            bounds.count_message(str(info.field_name), len(v), most)
            if isinstance(v, list)
            else None
        )
        if message:
            raise ValueError(message)
        return v

    @model_validator(mode="after")
    def _name_events(self) -> TestCase:
        for i, ev in enumerate(self.events):
            if ev.name is None:
                ev.name = f"{ev.action}_{i}"
        return self

    @field_validator("manual")
    @classmethod
    def _manual_names(cls, v: list[ManualAction]) -> list[ManualAction]:
        names = [m.name for m in v]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"manual action names must be unique: {', '.join(twice)}")
        return v

    @property
    def source(self) -> str:
        """Path of the YAML file the test case was written in."""
        return self._source

    @property
    def parameters(self) -> dict[str, Any]:
        """This item's matrix values ({} for a test case without a matrix)."""
        return dict(self._parameters)

    @property
    def unmet(self) -> str:
        """Why the vehicle does not meet `requires:` ("" when it does): the skip reason."""
        return self._unmet

    @property
    def on_vessel(self) -> dict[str, Any]:
        """What `--vessel` replaced and dropped ({} when the case runs as written)."""
        return dict(self._vehicle)

    @property
    def event_names(self) -> list[str]:
        return [ev.name for ev in self.events if ev.name is not None]

    def where(self, loc: Loc) -> tuple[str, Mark | None]:
        """(file, mark) of the deepest node along loc (an `extends` base may be another file)."""
        return self._doc.place(loc)

    def problem(self, loc: Loc, message: str, offset: int | None = None) -> Problem:
        """A problem positioned at loc, `offset` characters into its text if given."""
        return self._doc.problem(loc, message, offset=offset)
