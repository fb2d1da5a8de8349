"""What a run means for the register: new findings for new failures, retests marked.

`propose(record, register)` compares a finished run with the register and proposes:

- a new finding (status open) for every failed or errored item that has no finding still
  open or fixed on it; its severity is the worst of the item's FMEA items' severities
  (the worksheet), else `major`;
- `fixed -> retest-passed` (with the run as verified_in) for a finding whose item passed
  in this run: the retest after the software change passed;
- `fixed -> open` for a finding whose item failed again: the retest failed.

A finding on an item that passed while the finding was still `open` is only noted: the
register says the fix is not yet delivered, so the pass is not a retest of it.

`apply(register, proposals)` makes the proposed changes, each only if the register is
still in the state the proposal was made from; applying a run's proposals twice changes
nothing the second time.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pydantic import BaseModel, ConfigDict

from hilbench.findings.model import Finding, HistoryEntry, Register, Severity, Status, today
from hilbench.runner.record import ItemRecord, RunRecord
from hilbench.runner.results import failure_text, worst_criterion
from hilbench.runner.seeds import split_seeded_id, verdict_line

PROPOSALS_FILE = "findings-proposed.yaml"
_SEVERITY_ORDER: dict[str, int] = {"minor": 0, "major": 1, "critical": 2}


class StatusChange(BaseModel):
    model_config = ConfigDict(extra="forbid")
    id: str
    item: str
    before: Status
    after: Status
    run: str
    note: str


class Proposals(BaseModel):
    """What one run proposes (written to the run directory as findings-proposed.yaml)."""

    model_config = ConfigDict(extra="forbid")
    run: str
    phase: str
    new: list[Finding] = []
    changes: list[StatusChange] = []
    notes: list[str] = []


@dataclass
class Applied:
    added: list[str] = field(default_factory=list)
    changed: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)


def _severity(item: ItemRecord, severities: dict[str, str]) -> Severity:
    known = [severities[f] for f in item.fmea if severities.get(f) in _SEVERITY_ORDER]
    worst = max(known, key=lambda s: _SEVERITY_ORDER[s], default="major")
    return "minor" if worst == "minor" else "critical" if worst == "critical" else "major"


def _evidence(item: ItemRecord) -> tuple[str, str]:
    """(criterion name, evidence text) of a failed or errored item."""
    worst = worst_criterion(item)
    if item.status == "error" or worst is None:
        return "", f"ERROR: {item.reason}".strip()
    text = failure_text(item).splitlines()
    return worst.name, "; ".join(s.strip() for s in text[1:]) or item.reason


@dataclass
class _Outcome:
    """One case of a run: its seed items taken together (a run without --seeds: its item)."""

    case: str
    status: str  # passed | failed | error | "" (skipped, not run: no outcome)
    item: ItemRecord  # the item whose evidence is shown: the first failing seed
    criterion: str = ""
    evidence: str = ""

    def what(self) -> tuple[str, str]:
        return (self.criterion, self.evidence) if self.evidence else _evidence(self.item)


def _outcomes(record: RunRecord) -> list[_Outcome]:
    """Per case: failed or errored when a seed did or a statistical criterion failed over
    them, passed when every seed passed. A finding is raised on the case, not on one
    seed's item, so that a retest at another seed count (or at one) finds it."""
    groups: dict[str, list[ItemRecord]] = {}
    for item in record.items:
        groups.setdefault(split_seeded_id(item.id)[0], []).append(item)
    shares = [v for v in record.over_seeds if v.verdict == "fail"]
    out = []
    for case, items in groups.items():
        bad = [i for i in items if i.status in ("failed", "error")]
        failed_share = next((v for v in shares if v.case == case), None)
        if bad:
            first = bad[0]
            outcome = _Outcome(case, first.status, first)
            if len(items) > 1:
                criterion, evidence = _evidence(first)
                seeds = ", ".join(str(i.seed) for i in bad)
                outcome.criterion = criterion
                outcome.evidence = f"{evidence} (seed {first.seed}; failing seeds {seeds} of "
                outcome.evidence += f"{len(items)})"
            out.append(outcome)
        elif failed_share is not None:
            line = verdict_line(failed_share).removeprefix("FAILED").strip()
            out.append(_Outcome(case, "failed", items[0], failed_share.criterion, line))
        elif all(i.status == "passed" for i in items):
            out.append(_Outcome(case, "passed", items[0]))
    return out


def propose(
    record: RunRecord, register: Register, severities: dict[str, str] | None = None
) -> Proposals:
    severities = severities or {}
    out = Proposals(run=record.run_id, phase=record.phase)
    live = {}  # item id -> the finding still open or fixed on it (the latest)
    for f in register.findings:
        if f.status in ("open", "fixed"):
            live[f.item] = f
    numbered = register.model_copy(deep=True)
    date = today()
    for outcome in _outcomes(record):
        case, item = outcome.case, outcome.item
        finding = live.get(case)
        if outcome.status in ("failed", "error"):
            if finding is None:
                criterion, evidence = outcome.what()
                what = f"{criterion} failed" if criterion else "ended in ERROR"
                new = Finding(
                    id=numbered.next_id(),
                    title=f"{case}: {what}",
                    severity=_severity(item, severities),
                    status="open",
                    item=case,
                    criterion=criterion,
                    raised_in=record.run_id,
                    phase=record.phase,
                    raised=date,
                    evidence=evidence,
                    history=[
                        HistoryEntry(date=date, status="open", run=record.run_id, note="raised")
                    ],
                )
                numbered.findings.append(new)
                out.new.append(new)
            elif finding.status == "fixed":
                out.changes.append(
                    StatusChange(
                        id=finding.id,
                        item=case,
                        before="fixed",
                        after="open",
                        run=record.run_id,
                        note=f"retest failed: {outcome.what()[1]}",
                    )
                )
            else:
                out.notes.append(f"{finding.id} ({case}): still failing in {record.run_id}")
        elif outcome.status == "passed" and finding is not None:
            if finding.status == "fixed":
                out.changes.append(
                    StatusChange(
                        id=finding.id,
                        item=case,
                        before="fixed",
                        after="retest-passed",
                        run=record.run_id,
                        note=f"retest passed in {record.run_id} ({record.phase})",
                    )
                )
            else:
                out.notes.append(
                    f"{finding.id} ({case}): passed in {record.run_id} while the finding is "
                    "open; mark it fixed (with the software change) and retest"
                )
    return out


def apply(register: Register, proposals: Proposals) -> tuple[Register, Applied]:
    new = register.model_copy(deep=True)
    done = Applied()
    for f in proposals.new:
        if any(g.item == f.item and g.raised_in == f.raised_in for g in new.findings):
            done.skipped.append(f"{f.item}: a finding from {f.raised_in} is already registered")
            continue
        f = f.model_copy(update={"id": new.next_id()}) if new.by_id(f.id) else f
        new.findings.append(f)
        done.added.append(f.id)
    for c in proposals.changes:
        g = new.by_id(c.id)
        if g is None or g.status != c.before:
            now = "missing" if g is None else g.status
            done.skipped.append(f"{c.id}: {c.before} -> {c.after} not made (it is {now})")
            continue
        update: dict[str, object] = {"verified_in": c.run} if c.after == "retest-passed" else {}
        g_new = transition(g, c.after, run=c.run, note=c.note, **update)
        new.findings[new.findings.index(g)] = g_new
        done.changed.append(f"{c.id}: {c.before} -> {c.after}")
    return new, done


def transition(
    f: Finding, status: Status, *, run: str = "", note: str = "", **fields: object
) -> Finding:
    """The finding with its new status (and fields), the change in its history."""
    entry = HistoryEntry(date=today(), status=status, run=run, note=note)
    data = f.model_dump()
    data.update(fields, status=status)
    data["history"] = [*data["history"], entry.model_dump()]
    return Finding.model_validate(data)
