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

from typing import Any, Literal, get_args

from pydantic import BaseModel, Field

# not_run: collected, but the run stopped (Ctrl-C, -x, a kill) before the item finished
Status = Literal["passed", "failed", "error", "skipped", "not_run"]
Verdict = Literal["pass", "fail", "marginal", "error"]
# the phases of a HIL test package (DNVGL-ST-0373: testing at the manufacturer, onboard
# testing, retests after a software change); `regression` is a run outside a package
Phase = Literal["FAT", "SAT", "onboard", "retest", "regression", "sea-trial comparison"]
PHASES: tuple[str, ...] = get_args(Phase)


class OverSeedsSpec(BaseModel):
    """What a statistical criterion asks of its per-seed check (scenario/overseeds.py)."""

    at_least: float = Field(description="share of seeds, in (0, 1), that must pass the check")
    min_seeds: int = Field(description="fewer seeds than this: the share is not judged")
    confidence: float | None = Field(
        None, description="judge the one-sided lower confidence bound at this level, not the share"
    )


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
    over_seeds: OverSeedsSpec | None = Field(
        None,
        description="a statistical criterion: this result is the per-seed check; the verdict "
        "on the case is the share of seeds passing it (RunRecord.over_seeds)",
    )


class OverSeedsVerdict(BaseModel):
    """The verdict of a statistical criterion over the seeds of one case."""

    case: str = Field(description="the item id without its [seed=S]")
    criterion: str
    expression: str = ""
    kind: Literal["system", "bench"] = "system"
    at_least: float
    min_seeds: int
    confidence: float | None = None
    seeds: int = Field(0, description="seeds with a per-seed result (errors left out)")
    passed: int = Field(0, description="seeds whose per-seed check passed")
    share: float | None = Field(None, description="passed / seeds")
    lower_bound: float | None = Field(
        None, description="one-sided lower confidence bound on the share (Clopper-Pearson)"
    )
    bound_level: float = Field(0.95, description="confidence level of lower_bound")
    verdict: Literal["pass", "fail", "not_judged"]
    failed_seeds: list[int] = Field(default_factory=list)
    reason: str = ""


class SeedRow(BaseModel):
    """One row of the seed-robustness table (hilbench seeds): a criterion over its seeds."""

    case: str
    criterion: str
    kind: Literal["system", "bench"] = "system"
    seeds: int
    worst: float | None = None
    limit: float | None = None
    sense: str = ""
    unit: str = ""
    margin: float | None = Field(None, description="(limit - worst) / |limit|, signed")
    status: str = Field(description="ok | noted | LOW | FAIL | over seeds (statistical)")
    failed_seeds: list[int] = Field(default_factory=list)
    reason: str = Field("", description="the written reason for a small margin (seed margin:)")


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


class ArduSubRecord(BaseModel):
    """setup.control_system.ardusub of an ArduSub item: what ArduSub said and did on the
    ground-station link (hilbench.ardupilot.system.ArduSubInTheLoop.history), so that
    "why did it not arm?" is answered from the record. Times in s of simulated time."""

    statustexts: list[dict[str, Any]] = Field(
        default_factory=list, description="STATUSTEXT: t, severity (0 emergency..7 debug), text"
    )
    heartbeats: list[dict[str, Any]] = Field(
        default_factory=list, description="each change of HEARTBEAT: t, mode, armed, system_status"
    )
    ekf_flags: list[dict[str, Any]] = Field(
        default_factory=list, description="each change of EKF_STATUS_REPORT flags: t, flags"
    )
    ekf_last: dict[str, Any] = Field(default_factory=dict, description="the last EKF report")
    parameters_sent: list[dict[str, Any]] = Field(
        default_factory=list, description="PARAM_SET as sent: t, name, value, echo (ArduSub's)"
    )
    commands_sent: list[dict[str, Any]] = Field(
        default_factory=list, description="mode and arm commands: t, command"
    )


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
        description="vessel, uncertainty factors, sensors, environment, link, control system "
        "(for ArduSub with `ardusub`, an ArduSubRecord)",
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
    phase: str = Field(
        "regression",
        description="the test phase of the run (hilbench run --phase, or the program file): "
        "FAT | SAT | onboard | retest | regression | sea-trial comparison",
    )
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
    seeds_per_case: int = Field(1, description="most seeds any case ran at (hilbench run --seeds)")
    seed_robustness: list[SeedRow] = Field(
        default_factory=list,
        description="with several seeds per case: the table of hilbench seeds (margin 20 %)",
    )
    over_seeds: list[OverSeedsVerdict] = Field(
        default_factory=list, description="the verdicts of statistical criteria over the seeds"
    )
