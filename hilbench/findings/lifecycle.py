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
    for item in record.items:
        finding = live.get(item.id)
        if item.status in ("failed", "error"):
            if finding is None:
                criterion, evidence = _evidence(item)
                what = f"{criterion} failed" if criterion else "ended in ERROR"
                new = Finding(
                    id=numbered.next_id(),
                    title=f"{item.id}: {what}",
                    severity=_severity(item, severities),
                    status="open",
                    item=item.id,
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
                        item=item.id,
                        before="fixed",
                        after="open",
                        run=record.run_id,
                        note=f"retest failed: {_evidence(item)[1]}",
                    )
                )
            else:
                out.notes.append(f"{finding.id} ({item.id}): still failing in {record.run_id}")
        elif item.status == "passed" and finding is not None:
            if finding.status == "fixed":
                out.changes.append(
                    StatusChange(
                        id=finding.id,
                        item=item.id,
                        before="fixed",
                        after="retest-passed",
                        run=record.run_id,
                        note=f"retest passed in {record.run_id} ({record.phase})",
                    )
                )
            else:
                out.notes.append(
                    f"{finding.id} ({item.id}): passed in {record.run_id} while the finding is "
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
