"""Acceptance criteria as a test case writes them.

    - name: position kept
      expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 0.3 m
      marginal: 0.25 m            # pass below 0.25, marginal in [0.25, 0.3), fail from 0.3
      after: thruster_loss + 10 s # the window: during: [t0, t1] | after: ... [until: | within:]

The expression must give one verdict over the window: a comparison of reduced values, a
temporal form (always, eventually, holds_for, settles, raised), or `and`/`or`/`not` of those.
`kind: bench` marks a self-check of the bench (its watchdog, its counters), which says
nothing about the control system and is reported apart from the verdicts on it.
`over_seeds: {at_least: 0.95}` makes a statistical criterion (overseeds.py).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from hilbench.scenario.base import PlainText, PositiveSeconds, Strict
from hilbench.scenario.expression import parse_expression
from hilbench.scenario.fields import CriterionText, TimeRef
from hilbench.scenario.functions import measures_time, written_unit
from hilbench.scenario.overseeds import OverSeeds
from hilbench.scenario.units import UNITS, parse_si, unit

MarginalValue = Annotated[
    float | str,
    Field(description="number in the report unit (see `unit`) or text with a unit: '0.25 m'"),
]


class Criterion(Strict):
    name: PlainText = Field(min_length=1, description="shown in reports; unique within the test")
    expect: CriterionText = Field(description="the criterion in the criteria language")
    marginal: MarginalValue | None = Field(
        None, description="start of the marginal band, on the passing side of the limit"
    )
    unit: str | None = Field(
        None,
        description="unit to report measured value and limit in (e.g. deg, cm); default: "
        "s for a time, else the unit written on the limit, else SI",
    )
    during: tuple[TimeRef, TimeRef] | None = Field(
        None, description="window [start, end]: seconds or 'event + 10 s', 'end - 60 s'"
    )
    after: TimeRef | None = Field(None, description="window start: 'event_name + 10 s'")
    until: TimeRef | None = Field(None, description="window end, with after:")
    within: PositiveSeconds | None = Field(
        None, description="s, window length from after:, e.g. '30 s'"
    )
    description: str = Field("", description="free text for the report")
    kind: Literal["system", "bench"] = Field(
        "system",
        description="system: a verdict on the control system under test; bench: a self-check "
        "of the bench itself (its vehicle-side watchdog stops the thrusters, its counters "
        "count), reported apart; a failed self-check makes the item an error, not a failure "
        "of the system",
    )
    over_seeds: OverSeeds | None = Field(
        None,
        description="a statistical criterion: the check must hold in at least this share of "
        "seeds (judged with hilbench run --seeds N; scenario/overseeds.py)",
    )

    @field_validator("unit")
    @classmethod
    def _known_unit(cls, v: str | None) -> str | None:
        if v is not None and v not in UNITS:
            unit(v)  # raises with the list of known units
        return v

    @field_validator("marginal")
    @classmethod
    def _marginal_quantity(cls, v: float | str | None) -> float | str | None:
        if isinstance(v, str):
            parse_si(v)  # raises on a malformed number or an unknown unit
        return v

    @model_validator(mode="after")
    def _one_window(self) -> Criterion:
        if self.during is not None and self.after is not None:
            raise ValueError("give during: or after:, not both")
        if (self.until is not None or self.within is not None) and self.after is None:
            raise ValueError("until: and within: go with after:")
        if self.until is not None and self.within is not None:
            raise ValueError("give until: or within:, not both")
        d = self.during
        if d is not None and isinstance(d[0], float) and isinstance(d[1], float) and d[1] < d[0]:
            raise ValueError("during: [start, end] ends before it starts")
        return self

    def report_unit(self) -> str | None:
        """The unit values are reported in: `unit:`; else s for a criterion measuring a time;
        else the unit written on the limit (`< 0.3 m`: m); else None (SI)."""
        if self.unit is not None:
            return self.unit
        node = parse_expression(self.expect).node
        return "s" if measures_time(node) else written_unit(node)

    def marginal_si(self) -> float | None:
        """The marginal band's start in SI (a bare number is in the report unit)."""
        if self.marginal is None:
            return None
        if isinstance(self.marginal, str):
            return parse_si(self.marginal)
        unit = self.report_unit()
        return self.marginal * (UNITS[unit].factor if unit else 1.0)
