"""Plain view objects for the templates: everything a page shows, already formatted.

Templates only lay out what these functions prepare; numbers are formatted here, and every
string stays a plain string so that jinja2's autoescaping escapes it on output.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from hilbench.report.verdicts import fmt, op_of
from hilbench.runner.record import AlarmRecord, CriterionResult, ItemRecord

MAX_TEXT = 400  # characters of one value shown; the record keeps the rest
MAX_ROWS = 200  # rows of one flattened setup section
SETUP_ORDER = (
    "vessel",
    "overrides",
    "uncertainty",
    "sensors",
    "environment",
    "link",
    "control_system",
    "substitution",
)


class Anchors:
    """Unique, HTML-safe fragment ids for arbitrary strings (item ids, FMEA ids)."""

    def __init__(self) -> None:
        self._ids: dict[tuple[str, str], str] = {}
        self._used: set[str] = set()

    def __call__(self, kind: str, key: str) -> str:
        if (kind, key) not in self._ids:
            base = f"{kind}-" + (re.sub(r"[^A-Za-z0-9_.-]+", "-", key).strip("-") or "x")
            anchor, n = base, 1
            while anchor in self._used:
                n += 1
                anchor = f"{base}-{n}"
            self._used.add(anchor)
            self._ids[(kind, key)] = anchor
        return self._ids[(kind, key)]


def short(value: Any) -> str:
    """A value as text, cut at MAX_TEXT characters (the record keeps the rest)."""
    text = value if isinstance(value, str) else str(value)
    return text if len(text) <= MAX_TEXT else text[: MAX_TEXT - 1] + "…"


def flatten(value: Any, prefix: str = "", depth: int = 0) -> list[tuple[str, str]]:
    """Nested mappings and lists as (dotted key, value) rows, bounded in depth and count."""
    rows: list[tuple[str, str]] = []
    if isinstance(value, dict) and value and depth < 6:
        for k, v in value.items():
            rows += flatten(v, f"{prefix}.{k}" if prefix else str(k), depth + 1)
    elif (
        isinstance(value, list)
        and value
        and depth < 6
        and any(isinstance(v, dict | list) for v in value)
    ):
        for i, v in enumerate(value):
            rows += flatten(v, f"{prefix}[{i}]", depth + 1)
    else:
        rows.append((prefix or "value", short(_scalar_text(value))))
    return rows[:MAX_ROWS]


def _scalar_text(value: Any) -> str:
    if value is None or (isinstance(value, dict | list) and not value):
        return "—"
    if isinstance(value, float):
        return fmt(value, 6)
    if isinstance(value, list):
        return ", ".join(_scalar_text(v) for v in value)
    return str(value)


def setup_sections(setup: dict[str, Any]) -> list[tuple[str, list[tuple[str, str]]]]:
    """The item's setup, one section per top-level key, the usual ones first."""
    keys = [k for k in SETUP_ORDER if k in setup] + [k for k in setup if k not in SETUP_ORDER]
    sections = []
    for k in keys:
        value = setup[k]
        nested = isinstance(value, dict | list) and value
        rows = flatten(value) if nested else [(k.replace("_", " "), short(_scalar_text(value)))]
        sections.append((k.replace("_", " "), rows))
    return sections


@dataclass(frozen=True)
class CriterionRow:
    name: str
    expression: str
    measured: str
    limit: str
    marginal: str
    verdict: str
    first_violation: str
    detail: str
    description: str = ""  # the test case's free text for the report


def criterion_row(c: CriterionResult) -> CriterionRow:
    op = op_of(c)
    unit = f" {c.unit}" if c.unit else ""
    return CriterionRow(
        name=c.name,
        expression=c.expression,
        measured="—" if c.measured is None else fmt(c.measured) + unit,
        limit="—" if c.limit is None else f"{op} {fmt(c.limit)}{unit}",
        marginal="" if c.marginal is None else fmt(c.marginal) + unit,
        verdict=c.verdict,
        first_violation=seconds(c.first_violation),
        detail=c.detail,
        description=c.description,
    )


def seconds(t: float | None) -> str:
    if t is None:
        return "—"
    return f"{t:.3g} s" if abs(t) < 10 else f"{t:.1f} s"


@dataclass(frozen=True)
class TimelineRow:
    label: str  # E1, E2... (the markers on the plots); empty for alarm rows
    t: float
    kind: str
    name: str
    detail: str


def timeline(item: ItemRecord) -> list[TimelineRow]:
    """Events that actually happened, numbered, with alarm raises and clears between them."""
    events = sorted(item.events, key=lambda e: e.t)
    rows = [TimelineRow(f"E{i}", e.t, e.kind, e.name, e.detail) for i, e in enumerate(events, 1)]
    for a in item.alarms:
        times = f"{a.episodes} episodes; first raised, last cleared" if a.episodes > 1 else ""
        if a.raised is not None:
            rows.append(TimelineRow("", a.raised, "alarm raised", a.name, times))
        if a.cleared is not None:
            rows.append(TimelineRow("", a.cleared, "alarm cleared", a.name, times))
    return sorted(rows, key=lambda r: (r.t, r.label == ""))


@dataclass(frozen=True)
class AlarmRow:
    name: str
    raised: str
    cleared: str
    expected: str
    assessment: str  # as expected | missing | unexpected | not asserted
    ok: bool


def alarm_row(
    a: AlarmRecord, criteria: Sequence[CriterionResult] = (), from_log: bool = False
) -> AlarmRow:
    """Assessment of one alarm against what the record expected of it.

    When the record leaves `expected` open, the criteria whose expression names the alarm's
    column (`cs.alarm.<name>`) are cited with their verdicts instead.
    from_log: the alarm was found in the log's cs.alarm.* columns only.
    """
    raised = a.raised is not None
    citing = [c for c in criteria if names_alarm(c.expression, a.name)]
    if a.expected is None and citing:
        cited = "; ".join(f"{c.name} ({c.verdict})" for c in citing)
        what = "raised" if raised else "not raised"
        assessment, ok = f"{what}; asserted by {cited}", all(c.verdict == "pass" for c in citing)
    elif from_log:
        assessment, ok = ("in the log, not asserted" if raised else "never active"), True
    elif a.expected is None:
        assessment, ok = ("raised, not asserted" if raised else "not raised, not asserted"), True
    elif a.expected and raised:
        assessment, ok = "raised as expected", True
    elif a.expected:
        assessment, ok = "expected but not raised", False
    elif raised:
        assessment, ok = "raised but not expected", False
    else:
        assessment, ok = "not raised, as expected", True
    expected = {None: "—", True: "yes", False: "no"}[a.expected]
    name = f"{a.name} ({a.episodes} episodes)" if a.episodes > 1 else a.name
    return AlarmRow(name, seconds(a.raised), seconds(a.cleared), expected, assessment, ok)


def names_alarm(expression: str, name: str) -> bool:
    return re.search(rf"\bcs\.alarm\.{re.escape(name)}\b", expression) is not None


@dataclass(frozen=True)
class Verdict:
    """The run's one-line verdict, for the top of the report."""

    word: str  # PASSED | FAILED | INCOMPLETE | NO ITEMS
    css: str  # the status class it is shown in
    counts: str  # "12 items: 10 passed (2 marginal), 1 failed, ..."


def overall_verdict(by_status: dict[str, int], marginal: int, total: int) -> Verdict:
    """FAILED when any item failed; else INCOMPLETE when any errored or did not run (the
    record cannot establish the program's verdict); else PASSED (skipped items are named
    in the counts)."""
    parts = [
        f"{by_status.get('passed', 0)} passed" + (f" ({marginal} marginal)" if marginal else "")
    ]
    for status, word in (
        ("failed", "failed"),
        ("error", "in error"),
        ("skipped", "skipped"),
        ("not_run", "not run"),
    ):
        if by_status.get(status, 0):
            parts.append(f"{by_status[status]} {word}")
    counts = f"{total} item{'s' if total != 1 else ''}: " + ", ".join(parts)
    if total == 0:
        return Verdict("NO ITEMS", "s-not_run", "the record holds no test item")
    if by_status.get("failed", 0):
        return Verdict("FAILED", "s-failed", counts)
    if by_status.get("error", 0) or by_status.get("not_run", 0):
        return Verdict("INCOMPLETE", "s-error", counts)
    return Verdict("PASSED", "s-passed", counts)


@dataclass(frozen=True)
class Party:
    role: str
    name: str = ""
    organisation: str = ""


DEFAULT_ROLES = (
    "Test leader",
    "System under test supplier",
    "Vessel owner / operator",
    "Witness (classification society / third party)",
)


def parties(data: Any) -> list[Party]:
    """Parties from the record, or the usual roles left blank to be filled in by hand."""
    if isinstance(data, list) and data:
        return [
            Party(
                short(p.get("role", "")),
                short(p.get("name", "")),
                short(p.get("organisation", p.get("organization", ""))),
            )
            if isinstance(p, dict)
            else Party(short(p))
            for p in data
        ]
    return [Party(r) for r in DEFAULT_ROLES]


def seed_text(seeds: Iterable[int]) -> str:
    """Distinct seeds, consecutive runs shown as ranges: '1-4, 7'."""
    values = sorted(set(seeds))
    parts: list[str] = []
    i = 0
    while i < len(values):
        j = i
        while j + 1 < len(values) and values[j + 1] == values[j] + 1:
            j += 1
        parts.append(str(values[i]) if i == j else f"{values[i]}-{values[j]}")
        i = j + 1
    return ", ".join(parts) or "—"


def duration(seconds_: float) -> str:
    if not math.isfinite(seconds_):
        return str(seconds_)
    return f"{seconds_:.1f} s" if seconds_ < 600 else f"{seconds_ / 60:.1f} min"


@dataclass
class Names:
    """Distinct values seen across items, in first-seen order (vessels, control systems)."""

    values: list[str] = field(default_factory=list)

    def add(self, v: Any) -> None:
        if isinstance(v, dict):
            v = v.get("name") or v.get("fixture") or v.get("id")
        if v and (text := short(str(v))) not in self.values:
            self.values.append(text)
