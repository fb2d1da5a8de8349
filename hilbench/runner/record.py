"""The record of a run: data from which every output (report, JUnit, compare) is made.

Layout of a run directory (`reports/<run-id>/` by default):

    record.json            RunRecord, below
    logs/<item-id>.parquet the full log of one test item: column `t` (s) and dotted signal
                           names (`truth.north`, `sensor.hipap.north`, `cs.alarm.hipap_lost`,
                           `cmd.thruster.1`, `thruster.1.thrust`, `force.damping_linear.x`...)
    index.html             the report (made from the two above only)
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, Field

Status = Literal["passed", "failed", "error", "skipped"]
Verdict = Literal["pass", "fail", "marginal", "error"]


class CriterionResult(BaseModel):
    name: str
    expression: str = Field(description="the criterion as written in the test case")
    measured: float | None = Field(None, description="the measured value (None if undefined)")
    limit: float | None = None
    marginal: float | None = Field(None, description="start of the marginal band, if any")
    sense: str = Field(
        "", description="<, <=, > or >=: a passing value satisfies measured <sense> limit"
    )
    unit: str = ""
    verdict: Verdict
    first_violation: float | None = Field(None, description="s, time of first violation")
    detail: str = ""
    kind: Literal["system", "bench"] = Field(
        "system", description="system: a verdict on the control system; bench: a self-check"
    )


class EventRecord(BaseModel):
    name: str = Field(description="event name from the test case, or a generated one")
    kind: str = Field(description="command | fault | clear | thruster | link | power | end | ...")
    t: float = Field(description="s, simulated time the event actually happened")
    detail: str = ""


class AlarmRecord(BaseModel):
    name: str
    raised: float | None = Field(None, description="s, first time the alarm became active")
    cleared: float | None = None
    expected: bool | None = Field(None, description="whether a criterion expected it")
    episodes: int = Field(0, ge=0, description="how many times it became active")


class ItemRecord(BaseModel):
    id: str
    title: str = ""
    category: str = "functional"
    tags: list[str] = Field(default_factory=list)
    fmea: list[str] = Field(default_factory=list, description="FMEA item ids covered")
    requirements: list[str] = Field(default_factory=list)
    purpose: str = ""
    preconditions: list[str] = Field(default_factory=list)
    source: str = Field("", description="path of the YAML test case")
    status: Status
    reason: str = Field("", description="why it failed, errored or was skipped")
    traceback: str = Field(
        "", description="an ERROR's Python traceback (the control system's, or the bench's)"
    )
    seed: int = 0
    setup: dict[str, Any] = Field(
        default_factory=dict,
        description="vessel, uncertainty factors, sensors, environment, link, control system",
    )
    events: list[EventRecord] = Field(default_factory=list)
    criteria: list[CriterionResult] = Field(default_factory=list)
    alarms: list[AlarmRecord] = Field(default_factory=list)
    sim_time: float = 0.0
    wall_time: float = 0.0
    log_file: str | None = Field(None, description="relative to the run directory")


class RunRecord(BaseModel):
    run_id: str
    started: str = Field(description="ISO 8601 UTC")
    finished: str = ""
    program_title: str = "hilbench test program"
    program_revision: str = ""
    phase: str = Field("regression", description="FAT | regression | sea-trial comparison")
    hilbench_version: str = ""
    environment: dict[str, Any] = Field(
        default_factory=dict, description="python, platform, machine, package versions"
    )
    system_under_test: dict[str, Any] = Field(
        default_factory=dict, description="name, version, commit or checksum, configuration"
    )
    items: list[ItemRecord] = Field(default_factory=list)
