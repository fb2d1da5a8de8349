"""The campaign file: a test case as template, the parameters that vary, and how.

    id: minerva-envelope
    template: ../testcases/performance/capability-probe.yaml   # relative to this file
    parameters:
      direction: {set: [environment.current.direction], unit: deg}
      speed: {set: [environment.current.speed], unit: m/s}
    grid:
      direction: {from: 0, to: 350, step: 10}
    search: {parameter: speed, low: 0.05, high: 1.0, tolerance: 0.02}

A parameter sets one or more values of the test case, each addressed by a dotted path
(hilbench.campaign.paths); `scale` multiplies a number, `value` is a template in which
"${value}" stands for the parameter's value (a thruster failure event appended with
`events[+]`, none for the value null). The space is the product of the grid's axes with the
Latin hypercube's or the Monte Carlo's samples; a search bisects one more parameter at each
of its points. Problems are reported at file:line:column with the field's path.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

from pydantic import Field, PrivateAttr, ValidationError, field_validator, model_validator

from hilbench.campaign.paths import PathError, parse_path
from hilbench.scenario.base import IDENTIFIER, Strict
from hilbench.scenario.errors import problems_from_validation
from hilbench.scenario.sources import Doc
from hilbench.yamlload import InputError, Problem, read_yaml

MAX_SAMPLES = 100_000  # fixed samples of one campaign (a search adds its probes)
MAX_AXIS = 10_000
Name = Annotated[str, Field(pattern=IDENTIFIER)]
Value = str | int | float | bool | None | dict[str, Any] | list[Any]


class Target(Strict):
    path: str = Field(description="dotted path into the test case, e.g. environment.current.speed")
    scale: float | None = Field(None, description="multiplies a numeric value before it is set")
    value: Any = Field(
        None, description='what is set, with "${value}" standing for the parameter value'
    )
    templated: bool = Field(False, exclude=True)

    @model_validator(mode="before")
    @classmethod
    def _note_template(cls, data: Any) -> Any:
        if isinstance(data, dict) and "value" in data:
            data = {**data, "templated": True}
        return data

    @field_validator("path")
    @classmethod
    def _path(cls, v: str) -> str:
        try:
            parse_path(v)
        except PathError as exc:
            raise ValueError(str(exc)) from None
        return v


class Parameter(Strict):
    set: list[str | Target] = Field(min_length=1, description="where the value goes")
    unit: str = Field("", description="for the report's axes: m/s, deg, ...")
    description: str = ""

    def targets(self) -> list[Target]:
        return [Target(path=t) if isinstance(t, str) else t for t in self.set]

    @field_validator("set")
    @classmethod
    def _paths(cls, v: list[str | Target]) -> list[str | Target]:
        for t in v:
            if isinstance(t, str):
                try:
                    parse_path(t)
                except PathError as exc:
                    raise ValueError(str(exc)) from None
        return v


class Range(Strict):
    """An evenly spaced grid axis: `from`, `to` and either `step` or `count`."""

    start: float = Field(alias="from")
    stop: float = Field(alias="to")
    step: float | None = Field(None, gt=0)
    count: int | None = Field(None, ge=1, le=MAX_AXIS)

    @model_validator(mode="after")
    def _one_spacing(self) -> Range:
        if (self.step is None) == (self.count is None):
            raise ValueError("give exactly one of step and count")
        if self.stop < self.start:
            raise ValueError("to must not be below from")
        if self.step is not None and (self.stop - self.start) / self.step + 1 > MAX_AXIS:
            raise ValueError(f"more than {MAX_AXIS} values")
        return self

    def values(self) -> list[float]:
        if self.count is not None:
            if self.count == 1:
                return [self.start]
            d = (self.stop - self.start) / (self.count - 1)
            return [_tidy(self.start + i * d) for i in range(self.count)]
        assert self.step is not None
        n = math.floor((self.stop - self.start) / self.step + 1e-9) + 1
        return [_tidy(self.start + i * self.step) for i in range(n)]


def _tidy(x: float) -> float:
    """10 * 0.1 is 1.0, not 1.0000000000000002: grid values print as written."""
    return float(f"{x:.12g}")


GridAxis = list[Value] | Range


class Distribution(Strict):
    """Exactly one of: uniform [low, high], normal [mean, std], integers [low, high]
    (inclusive), choice [values...]."""

    uniform: tuple[float, float] | None = None
    normal: tuple[float, float] | None = None
    integers: tuple[int, int] | None = None
    choice: list[Value] | None = Field(None, min_length=1)

    @model_validator(mode="after")
    def _exactly_one(self) -> Distribution:
        given = [k for k in ("uniform", "normal", "integers", "choice") if getattr(self, k)]
        if len(given) != 1:
            raise ValueError("give exactly one of uniform, normal, integers, choice")
        if self.uniform and self.uniform[1] < self.uniform[0]:
            raise ValueError("uniform: high below low")
        if self.integers and self.integers[1] < self.integers[0]:
            raise ValueError("integers: high below low")
        if self.normal and self.normal[1] < 0:
            raise ValueError("normal: a standard deviation is not negative")
        return self


class LatinHypercube(Strict):
    """scipy.stats.qmc.LatinHypercube over the given ranges (each uniform in [low, high])."""

    samples: int = Field(ge=1, le=MAX_SAMPLES)
    ranges: dict[Name, tuple[float, float]] = Field(min_length=1)
    integer: list[Name] = Field(default_factory=list, description="rounded down to whole numbers")

    @field_validator("ranges")
    @classmethod
    def _ordered(cls, v: dict[str, tuple[float, float]]) -> dict[str, tuple[float, float]]:
        for name, (lo, hi) in v.items():
            if hi < lo:
                raise ValueError(f"{name}: high below low")
        return v


class MonteCarlo(Strict):
    samples: int = Field(ge=1, le=MAX_SAMPLES)
    draws: dict[Name, Distribution] = Field(min_length=1)


class Search(Strict):
    """Bisection: the largest value of `parameter` in [low, high] for which every criterion
    passes, to `tolerance` (the bracket's width when it stops)."""

    parameter: Name
    low: float
    high: float
    tolerance: float = Field(gt=0)

    @model_validator(mode="after")
    def _bracket(self) -> Search:
        if self.high <= self.low:
            raise ValueError("high must be above low")
        if (self.high - self.low) / self.tolerance > 2**20:
            raise ValueError("tolerance too fine for the bracket (over 20 halvings)")
        return self


class KeepLogs(Strict):
    failures: bool = Field(True, description="keep the log of every failed or errored sample")
    worst: int = Field(3, ge=0, le=1000, description="and of the N worst samples per criterion")
    max_failures: int = Field(
        200, ge=0, le=100_000, description="failed samples' logs kept at most (the first)"
    )


class ReportSetup(Strict):
    angle: Name | None = Field(None, description="parameter on the polar plot's angle (deg)")
    title: str = ""


class Campaign(Strict):
    id: Annotated[str, Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")]
    title: str = ""
    description: str = ""
    template: str = Field(description="test-case file, relative to the campaign file")
    seed: int = Field(0, ge=0, description="seeds the Latin hypercube and Monte Carlo draws")
    parameters: dict[Name, Parameter] = Field(min_length=1)
    grid: dict[Name, GridAxis] = Field(default_factory=dict)
    latin_hypercube: LatinHypercube | None = None
    monte_carlo: MonteCarlo | None = None
    search: Search | None = None
    keep_logs: KeepLogs = Field(default_factory=KeepLogs)
    report: ReportSetup = Field(default_factory=ReportSetup)
    timeout: float = Field(600, gt=0, description="wall-clock limit of one sample, s")
    attempts: int = Field(3, ge=1, le=10, description="runs of a sample whose worker was lost")

    _file: str = PrivateAttr("")
    _doc: Doc = PrivateAttr(default_factory=lambda: Doc({}))

    @property
    def file(self) -> Path:
        return Path(self._file)

    @property
    def template_path(self) -> Path:
        return (self.file.parent / self.template).resolve()

    def problem(self, loc: tuple[str | int, ...], message: str) -> Problem:
        return self._doc.problem(loc, message)


def _cross_problems(c: Campaign, doc: Doc) -> list[Problem]:
    """Every sampled parameter declared, every declared one sampled exactly once."""
    problems: list[Problem] = []
    declared = set(c.parameters)
    users: dict[str, list[tuple[str | int, ...]]] = {}
    for name in c.grid:
        users.setdefault(name, []).append(("grid", name))
    if c.latin_hypercube:
        for name in c.latin_hypercube.ranges:
            users.setdefault(name, []).append(("latin_hypercube", "ranges", name))
        for i, name in enumerate(c.latin_hypercube.integer):
            if name not in c.latin_hypercube.ranges:
                problems.append(
                    doc.problem(("latin_hypercube", "integer", i), f"{name!r} has no range")
                )
    if c.monte_carlo:
        for name in c.monte_carlo.draws:
            users.setdefault(name, []).append(("monte_carlo", "draws", name))
    if c.search:
        users.setdefault(c.search.parameter, []).append(("search", "parameter"))
    known = ", ".join(sorted(declared))
    for name, locs in users.items():
        if name not in declared:
            for loc in locs:
                message = f"unknown parameter {name!r}; declared parameters: {known}"
                problems.append(doc.problem(loc, message, key=loc[-1] == name))
        elif len(locs) > 1:
            message = f"{name!r} is sampled in more than one place; each parameter once"
            problems.append(doc.problem(locs[1], message, key=locs[1][-1] == name))
    for name in sorted(declared - set(users)):
        message = f"{name!r} is declared but neither on the grid, drawn nor searched"
        problems.append(doc.problem(("parameters", name), message, key=True))
    if c.report.angle is not None and c.report.angle not in c.grid:
        message = f"the polar plot's angle is a grid axis; grid axes: {', '.join(c.grid)}"
        problems.append(doc.problem(("report", "angle"), message))
    count = 1
    for axis in c.grid.values():
        count *= len(axis.values() if isinstance(axis, Range) else axis)
    count *= c.latin_hypercube.samples if c.latin_hypercube else 1
    count *= c.monte_carlo.samples if c.monte_carlo else 1
    if count > MAX_SAMPLES:
        problems.append(doc.problem((), f"{count} points; a campaign holds at most {MAX_SAMPLES}"))
    if not c.template_path.is_file():
        problems.append(doc.problem(("template",), f"no such test case: {c.template_path}"))
    return problems


def load_campaign(path: str | Path) -> Campaign:
    """The campaign at path, validated; InputError lists every problem at file:line:column."""
    doc = Doc.of(read_yaml(path))
    if not isinstance(doc.data, dict):
        raise InputError([doc.problem((), "a campaign is a mapping (id, template, ...)")])
    try:
        campaign = Campaign.model_validate(doc.data)
    except ValidationError as exc:
        raise InputError(problems_from_validation(exc, doc, Campaign)) from None
    campaign._file = str(Path(path))
    campaign._doc = doc
    problems = _cross_problems(campaign, doc)
    if problems:
        raise InputError(problems)
    return campaign
