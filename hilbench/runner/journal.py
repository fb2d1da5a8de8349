"""The run's journal: `journal.jsonl`, append-only, one JSON object a line.

Written as the run goes, by every process of the run (the controller and each worker), so
that a run killed at any moment still says what it was going to run and how far it got:

    {"event": "collected", "items": [{"nodeid", "id", "title", "category", ...}, ...]}
    {"event": "start", "id": ..., "nodeid": ..., "pid": ..., "t": <unix s>}
    {"event": "finish", "id": ..., "status": ...}
    {"event": "interrupt", "how": "...", "t": ...}
    {"event": "end", "exitstatus": ..., "t": ...}

Every line is one `write` on a file opened with O_APPEND, so lines of concurrent writers do
not interleave. A kill may cut the last line short: the reader skips what does not parse.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, Field, ValidationError

JOURNAL_FILE = "journal.jsonl"
MAX_JOURNAL_BYTES = 50_000_000


class CollectedItem(BaseModel):
    """What a not-run item's record can say about it: its identity from the test case."""

    nodeid: str = ""
    id: str
    title: str = ""
    category: str = "functional"
    tags: list[str] = Field(default_factory=list)
    fmea: list[str] = Field(default_factory=list)
    requirements: list[str] = Field(default_factory=list)
    purpose: str = ""
    preconditions: list[str] = Field(default_factory=list)
    source: str = ""
    seed: int = 0

    @classmethod
    def of(cls, case: Any, seed: int, nodeid: str = "") -> CollectedItem:
        """The identity fields of a test case, as every item record of it carries them."""
        return cls(
            nodeid=nodeid,
            id=case.id,
            title=case.title,
            category=case.category,
            tags=list(case.tags),
            fmea=list(case.fmea),
            requirements=list(case.requirements),
            purpose=case.purpose,
            preconditions=list(case.preconditions),
            source=str(getattr(case, "source", "")),
            seed=seed,
        )


def append(run_dir: Path, event: str, **fields: Any) -> None:
    """One line, in one write (O_APPEND keeps concurrent writers' lines whole)."""
    line = json.dumps({"event": event, **fields}, separators=(",", ":")) + "\n"
    run_dir.mkdir(parents=True, exist_ok=True)
    fd = os.open(run_dir / JOURNAL_FILE, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, line.encode("utf-8"))
    finally:
        os.close(fd)


def started(run_dir: Path, item_id: str, nodeid: str) -> None:
    append(run_dir, "start", id=item_id, nodeid=nodeid, pid=os.getpid(), t=time.time())


def finished(run_dir: Path, item_id: str, status: str) -> None:
    append(run_dir, "finish", id=item_id, status=status, t=time.time())


@dataclass
class Journal:
    """What the journal says, in the order it was written."""

    collected: dict[str, CollectedItem] = field(default_factory=dict)  # id -> identity
    started: dict[str, dict[str, Any]] = field(default_factory=dict)  # id -> last start event
    finished: set[str] = field(default_factory=set)
    interrupts: list[str] = field(default_factory=list)
    first_time: float | None = None
    ended: bool = False

    def by_nodeid(self, nodeid: str) -> CollectedItem | None:
        return next((c for c in self.collected.values() if c.nodeid == nodeid), None)


def read(run_dir: Path) -> Journal:
    """The run directory's journal (empty if there is none); bounded, damaged lines skipped."""
    path = Path(run_dir) / JOURNAL_FILE
    journal = Journal()
    try:
        with path.open("rb") as f:
            data = f.read(MAX_JOURNAL_BYTES)
    except OSError:
        return journal
    for raw in data.splitlines():
        try:
            entry = json.loads(raw)
        except ValueError:
            continue
        if isinstance(entry, dict):
            _take(journal, entry)
    return journal


def _take(journal: Journal, entry: dict[str, Any]) -> None:
    event, item_id = entry.get("event"), entry.get("id")
    t = entry.get("t")
    if isinstance(t, int | float) and journal.first_time is None:
        journal.first_time = float(t)
    if event == "collected" and isinstance(entry.get("items"), list):
        for raw in entry["items"]:
            try:
                item = CollectedItem.model_validate(raw)
            except ValidationError:
                continue
            journal.collected.setdefault(item.id, item)
    elif event == "start" and isinstance(item_id, str):
        journal.started[item_id] = entry
    elif event == "finish" and isinstance(item_id, str):
        journal.finished.add(item_id)
    elif event == "interrupt":
        journal.interrupts.append(str(entry.get("how", "")))
    elif event == "end":
        journal.ended = True
