"""What the three documents of a HIL test package say, built from the runs, program.yaml, the
FMEA worksheet, the findings register and the simulator dossier (data only; render.py lays
it out).

The structure follows DNVGL-ST-0373 (2016), "documentation requirements":

- the test program: scope, the system under test and its versions, the simulator, the
  phases, the test cases with the FMEA items and requirements they cover, and the coverage
  of normal operation, single failures, degraded modes and performance;
- the test procedures: per test case its preconditions, setup, steps as scripted, the
  expected results and the acceptance criteria;
- the test report: results per phase, findings with their evidence, retests, open items,
  sign-off.

Coverage classes (a rule, so a reader can check it): `functional` and `integration` cases
are normal operation; `failure` cases are single failures, or degraded modes when they cite
more than one FMEA item or carry the tag `degraded` (a second failure on top of the first,
or operation on in a reduced configuration); `performance` cases are performance.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hilbench.findings.model import Finding, Register
from hilbench.package.inputs import InputFile, Run
from hilbench.package.program import Document, PackageProgram
from hilbench.report.traceability import Coverage, Worksheet, fmea_coverage, requirement_coverage
from hilbench.runner.record import CriterionResult, ItemRecord
from hilbench.runner.results import worst_criterion

COVERAGE_CLASSES = ("normal operation", "single failure", "degraded mode", "performance")


def coverage_class(item: ItemRecord) -> str:
    if item.category == "performance":
        return "performance"
    if item.category == "failure":
        degraded = len(set(item.fmea)) > 1 or "degraded" in item.tags
        return "degraded mode" if degraded else "single failure"
    return "normal operation"


@dataclass(frozen=True)
class Step:
    trigger: str  # "t = 5 s" or "when ... (+ 2 s)"
    name: str
    action: str


@dataclass(frozen=True)
class Acceptance:
    name: str
    expression: str
    window: str
    limit: str  # "<= 5 s"
    description: str


@dataclass
class Procedure:
    item: ItemRecord
    steps: list[Step]
    scripted: bool  # steps from the test case file as it is (its digest unchanged)
    acceptance: list[Acceptance]
    expected_alarms: list[str]
    setup: list[tuple[str, str]]
    coverage: str


@dataclass(frozen=True)
class ResultRow:
    item: ItemRecord
    run: Run
    worst: CriterionResult | None


@dataclass
class PhaseResult:
    name: str
    title: str
    location: str
    description: str
    runs: list[Run]
    rows: list[ResultRow]
    counts: dict[str, int]


@dataclass(frozen=True)
class Retest:
    item_id: str
    history: list[tuple[Run, str]]  # (run, status) in run order


@dataclass
class Package:
    program: PackageProgram
    runs: list[Run]
    items: list[ItemRecord]  # latest record of every item, in first-run order
    procedures: list[Procedure]
    phases: list[PhaseResult]
    retests: list[Retest]
    findings: list[Finding]
    findings_source: str
    fmea: list[Coverage]
    requirements: list[Coverage]
    coverage: dict[str, list[ItemRecord]]
    inputs: list[InputFile]
    dossier: Any  # hilbench.package.dossier.Dossier, or None when not made
    open_items: list[str] = field(default_factory=list)
    generated: str = ""

    def document(self, which: str) -> Document:
        doc: Document = getattr(self.program.documents, which)
        return doc

    def change_log(self, which: str) -> list[tuple[str, str, str, str]]:
        doc = self.document(which)
        rows = [(c.revision, c.date, c.by, c.text) for c in doc.changes]
        if doc.revision not in [r[0] for r in rows]:
            rows.append((doc.revision, doc.date or self.generated[:10], "", "this revision"))
        return rows

    def verdict(self) -> str:
        latest = {it.id: it.status for it in self.items}
        bad = sum(s in ("failed", "error", "not_run") for s in latest.values())
        live = sum(f.status != "closed" for f in self.findings)
        gaps = sum(c.result == "gap" for c in self.fmea)
        gaps_req = sum(c.result == "gap" for c in self.requirements)
        uncovered = (
            f"; not covered by any case: {gaps} FMEA item(s), {gaps_req} requirement(s) of "
            "the worksheet (open items)"
            if gaps or gaps_req
            else ""
        )
        if bad or live:
            return (
                f"NOT ACCEPTED: {bad} item(s) not passed in their latest run, "
                f"{live} finding(s) not closed{uncovered}"
            )
        return (
            f"ACCEPTED: all {len(latest)} item(s) passed in their latest run, all findings "
            f"closed{uncovered}"
        )


def _fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.4g}"


def _flatten(prefix: str, value: Any, out: list[tuple[str, str]]) -> None:
    if isinstance(value, dict):
        if not value:
            out.append((prefix, "{}"))
        for k, v in value.items():
            _flatten(f"{prefix}.{k}" if prefix else str(k), v, out)
    elif isinstance(value, list) and value and any(isinstance(v, dict | list) for v in value):
        for i, v in enumerate(value):
            _flatten(f"{prefix}[{i}]", v, out)
    elif isinstance(value, list):
        out.append((prefix, ", ".join(str(v) for v in value) or "[]"))
    else:
        out.append((prefix, "-" if value is None else str(value)))


def setup_rows(item: ItemRecord) -> list[tuple[str, str]]:
    """The item's setup as recorded, one row per value (fixture paths left to the inputs)."""
    rows: list[tuple[str, str]] = [("seed", str(item.seed))]
    setup = {k: v for k, v in item.setup.items() if k != "fixture_files"}
    _flatten("", setup, rows)
    return rows


def _action_text(data: dict[str, Any]) -> str:
    parts = []
    for key, value in data.items():
        if isinstance(value, dict):
            inner = []
            flat: list[tuple[str, str]] = []
            _flatten("", value, flat)
            inner = [f"{k} {v}" if k else v for k, v in flat]
            parts.append(f"{key}: " + ", ".join(inner))
        else:
            parts.append(f"{key}: {value}")
    return "; ".join(parts)


_TRIGGER_KEYS = {"name", "at", "when", "delay", "edge", "once"}


def scripted_steps(item: ItemRecord) -> tuple[list[Step], list[Acceptance], bool]:
    """The item's events and criteria as its test case scripts them, when the file is still
    the one the run used (same SHA-256); else the events as the run recorded them."""
    from hilbench.package.inputs import sha256_of

    source = Path(item.source) if item.source else None
    recorded = next((f.sha256 for f in item.files if f.role == "test case"), "")
    case = None
    if source is not None and source.is_file() and recorded and sha256_of(source) == recorded:
        try:
            from hilbench.scenario import load_testcases

            case = next((c for c in load_testcases(source) if str(c.id) == item.id), None)
        except Exception:  # a file that no longer loads: the record's account below
            case = None
    if case is None:
        steps = [Step(f"t = {e.t:g} s", e.name, f"{e.kind}: {e.detail}") for e in item.events]
        acceptance = [
            Acceptance(c.name, c.expression, "", _limit(c), c.description) for c in item.criteria
        ]
        return steps, acceptance, False
    steps = []
    for ev in case.events:
        data = ev.model_dump(mode="json", exclude_none=True, exclude_defaults=True)
        if ev.at is not None:
            trigger = f"t = {ev.at:g} s"
        else:
            trigger = f"when {ev.when}" + (f" ({ev.edge} edge)" if ev.edge != "rising" else "")
        if ev.delay:
            trigger += f", + {ev.delay:g} s"
        action = _action_text({k: v for k, v in data.items() if k not in _TRIGGER_KEYS})
        steps.append(Step(trigger, ev.name or "", action))
    results = {c.name: c for c in item.criteria}
    acceptance = []
    for c in case.criteria:
        window = []
        if c.during is not None:
            window.append(f"during [{c.during[0]}, {c.during[1]}]")
        if c.after is not None:
            window.append(f"after {c.after}")
        if c.until is not None:
            window.append(f"until {c.until}")
        r = results.get(c.name)
        acceptance.append(
            Acceptance(
                c.name,
                c.expect,
                " ".join(window) or "whole run",
                _limit(r) if r else "",
                c.description,
            )
        )
    return steps, acceptance, True


def _limit(c: CriterionResult) -> str:
    if c.limit is None:
        return c.sense or "-"
    return f"{c.sense} {_fmt(c.limit)} {c.unit}".strip()


def procedure(item: ItemRecord) -> Procedure:
    steps, acceptance, scripted = scripted_steps(item)
    alarms = sorted(a.name for a in item.alarms if a.expected)
    return Procedure(
        item, steps, scripted, acceptance, alarms, setup_rows(item), coverage_class(item)
    )


def build_package(
    program: PackageProgram,
    runs: list[Run],
    register: Register,
    findings_source: str,
    sheet: Worksheet | None,
    inputs: list[InputFile],
    dossier: Any,
    generated: str,
) -> Package:
    from hilbench.yamlload import InputError, Problem

    known = {p.name for p in program.phases}
    for run in runs:
        if run.record.phase not in known:
            raise InputError(
                [
                    Problem(
                        str(run.directory / "record.json"),
                        None,
                        "phase",
                        f"run {run.record.run_id} is phase {run.record.phase!r}, which the "
                        f"program's phases ({', '.join(sorted(known))}) do not list "
                        "(hilbench run --phase)",
                    )
                ]
            )
    latest: dict[str, ItemRecord] = {}
    for run in runs:
        for it in run.record.items:
            latest[it.id] = it
    order: list[str] = list(dict.fromkeys(it.id for r in runs for it in r.record.items))
    items = [latest[i] for i in order]

    phases = []
    for p in program.phases:
        in_phase = [r for r in runs if r.record.phase == p.name]
        rows = [ResultRow(it, r, worst_criterion(it)) for r in in_phase for it in r.record.items]
        counts: dict[str, int] = {}
        for row in rows:
            counts[row.item.status] = counts.get(row.item.status, 0) + 1
        phases.append(
            PhaseResult(p.name, p.title, p.location, p.description, in_phase, rows, counts)
        )

    retests = []
    for i in order:
        history: list[tuple[Run, str]] = [
            (r, it.status) for r in runs for it in r.record.items if it.id == i
        ]
        if len(history) > 1:
            retests.append(Retest(i, history))

    coverage: dict[str, list[ItemRecord]] = {c: [] for c in COVERAGE_CLASSES}
    for it in items:
        coverage[coverage_class(it)].append(it)

    fmea = fmea_coverage(items, sheet)
    reqs = requirement_coverage(items, sheet)
    open_items = [
        f"{f.id} ({f.severity}, {f.status}): {f.title}"
        for f in register.findings
        if f.status != "closed"
    ]
    open_items += [
        f"{it.id}: {it.status.replace('_', ' ')} in its latest run"
        for it in items
        if it.status not in ("passed", "skipped")
    ]
    open_items += [
        f"{c.id}: no test covers this FMEA item (gap)" for c in fmea if c.result == "gap"
    ]
    open_items += [
        f"{c.id}: no test covers this requirement (gap)" for c in reqs if c.result == "gap"
    ]
    if dossier is not None:
        open_items += [f"simulator check not passed: {c.name}" for c in dossier.failed]
    return Package(
        program=program,
        runs=runs,
        items=items,
        procedures=[procedure(it) for it in items],
        phases=phases,
        retests=retests,
        findings=list(register.findings),
        findings_source=findings_source,
        fmea=fmea,
        requirements=reqs,
        coverage=coverage,
        inputs=inputs,
        dossier=dossier,
        open_items=open_items,
        generated=generated,
    )
