"""The record of a run: data from which every output (report, JUnit, compare) is made.

Layout of a run directory (`reports/<run-id>/` by default):

    record.json            RunRecord, below; written at the end of the run, atomically
                           (a temporary file renamed), and rebuilt by `hilbench report` from
                           the two entries below when the run never finished
    journal.jsonl          append-only, one JSON object a line: the items collected, each
                           item's start and finish, interruptions (hilbench.runner.journal)
    items/<item-id>.json   ItemRecord of each finished item, written as soon as it finishes
    logs/<item-id>.parquet the full log of one test item: column `t` (s) and dotted signal
                           names (`truth.north`, `sensor.hipap.north`, `cs.alarm.hipap_lost`,
                           `cmd.thruster.1`, `thruster.1.thrust`, `force.damping_linear.x`...)
    index.html             the report (made from the two above only)
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, Field

# not_run: collected, but the run stopped (Ctrl-C, -x, a kill) before the item finished
Status = Literal["passed", "failed", "error", "skipped", "not_run"]
Verdict = Literal["pass", "fail", "marginal", "error"]


class CriterionResult(BaseModel):
    name: str
    expression: str = Field(description="the criterion as written in the test case")
    description: str = Field("", description="the criterion's free text for the report")
    measured: float | None = Field(None, description="the measured value (None if undefined)")
    limit: float | None = None
    marginal: float | None = Field(None, description="start of the marginal band, if any")
    sense: str = Field(
        "", description="<, <=, > or >=: a passing value satisfies measured <sense> limit"
    )
    unit: str = ""
    verdict: Verdict
    first_violation: float | None = Field(None, description="s, time of first violation")
    window: tuple[float, float] | None = Field(
        None, description="s, the window [t0, t1] the criterion was judged over"
    )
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


class FileDigest(BaseModel):
    """One file a run used, pinned by its content (configuration control)."""

    role: str = Field(
        description="test case | base | vessel | propulsion | sensors | control system | "
        "control command | program | fmea worksheet"
    )
    path: str = Field(description="relative to the run's working folder when under it")
    sha256: str = Field(description="hex SHA-256 of the file's bytes; empty: the file is gone")
    size: int = Field(0, ge=0, description="bytes")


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
    reason: str = Field("", description="why it failed, errored, was skipped or did not run")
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
    files: list[FileDigest] = Field(
        default_factory=list,
        description="every file the item used: test case and its bases, fixtures, the control "
        "system's module or command (runner/provenance.py)",
    )
    output_discarded: int = Field(
        0,
        ge=0,
        description="bytes of the item's stdout and stderr dropped beyond the per-item cap "
        "(the start and the end of the output are kept)",
    )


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
    provenance: dict[str, Any] = Field(
        default_factory=dict,
        description="configuration control: hilbench version and commit, the program file, "
        "the FMEA worksheet, the control systems and every file's digest",
    )
    substitution: dict[str, Any] = Field(
        default_factory=dict,
        description="hilbench run --control/--control-command/--link: what replaced every "
        "case's system, and how many items were not substitutable",
    )
    limits: dict[str, Any] = Field(
        default_factory=dict,
        description="what each item could use: timeout_s, memory_bytes, output_cap_bytes "
        "(0: none) and isolation (child process per item, or in-process)",
    )
    items: list[ItemRecord] = Field(default_factory=list)
