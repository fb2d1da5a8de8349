"""Reading criterion results: which way a limit points, how close a value came to it.

A CriterionResult gives the measured value and the limit but not the sense of the
comparison, so the sense is inferred, in this order:

1. a marginal band: `marginal < limit` means "at most" (the band lies below the limit),
   `marginal > limit` means "at least";
2. the verdict: a pass with measured < limit, or a fail with measured > limit, means
   "at most" (and the mirror cases "at least");
3. the operator in the expression: `<`, `<=` before the limit's number mean "at most",
   `>`, `>=` mean "at least";
4. otherwise "at most" (most DP criteria bound an error from above).

The exceedance of a measured value m over its limit L, in the limit's own scale, is

    e = (m - L) / |L|   for "at most",        e = (L - m) / |L|   for "at least",

so e = 0 at the limit, e > 0 violates it, and e = -0.3 means 30 % of the limit to spare.
With L = 0 the scale is 1 (the difference in the criterion's unit).
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass
from typing import Literal

from hilbench.runner.record import CriterionResult, ItemRecord

Sense = Literal["at_most", "at_least"]

_OP_BEFORE_NUMBER = re.compile(r"(<=|>=|<|>)\s*[-+]?\d")

STATUS_ORDER = ("passed", "failed", "error", "skipped", "not_run")
# Badness ranks: a rise is a regression (an item that did not run is evidence missing).
STATUS_RANK = {"passed": 0, "skipped": 1, "failed": 2, "error": 2, "not_run": 2}
VERDICT_RANK = {"pass": 0, "marginal": 1, "fail": 2, "error": 2}


SHOWN_OP = {"<": "<", "<=": "≤", ">": ">", ">=": "≥"}


def op_of(c: CriterionResult) -> str:
    """The limit's comparison as the report prints it: the criterion's own when recorded."""
    if c.sense in SHOWN_OP:
        return SHOWN_OP[c.sense]
    return "≤" if sense_of(c) == "at_most" else "≥"


def sense_of(c: CriterionResult) -> Sense:
    """Whether the criterion bounds its value from above or below: the recorded sense, or
    for a record without it (rules 1-4 above)."""
    if c.sense:
        return "at_most" if c.sense.startswith("<") else "at_least"
    m, lim = c.measured, c.limit
    if lim is not None and c.marginal is not None and c.marginal != lim:
        return "at_most" if c.marginal < lim else "at_least"
    if m is not None and lim is not None and m != lim and c.verdict in ("pass", "fail"):
        below = m < lim
        return "at_most" if below == (c.verdict == "pass") else "at_least"
    ops = _OP_BEFORE_NUMBER.findall(c.expression)
    if ops:
        return "at_most" if ops[-1].startswith("<") else "at_least"
    return "at_most"


def scale_of(limit: float) -> float:
    return abs(limit) if limit != 0 else 1.0


def exceedance(c: CriterionResult, sense: Sense | None = None) -> float | None:
    """e above: positive beyond the limit; None when measured or limit is undefined."""
    if c.measured is None or c.limit is None or not math.isfinite(c.measured):
        return None
    s = sense or sense_of(c)
    diff = c.measured - c.limit if s == "at_most" else c.limit - c.measured
    return diff / scale_of(c.limit)


def worst_criterion(item: ItemRecord) -> CriterionResult | None:
    """The criterion closest to (or furthest beyond) its limit; failing verdicts first."""
    if not item.criteria:
        return None

    def key(c: CriterionResult) -> tuple[int, float]:
        e = exceedance(c)
        return (VERDICT_RANK[c.verdict], -math.inf if e is None else e)

    return max(item.criteria, key=key)


def is_marginal(item: ItemRecord) -> bool:
    """Passed, but with a criterion in its marginal band."""
    return item.status == "passed" and any(c.verdict == "marginal" for c in item.criteria)


def counts_by_category(items: list[ItemRecord]) -> list[tuple[str, dict[str, int], int, int]]:
    """(category, status -> count, passed-but-marginal count, total) per category, then 'all'."""
    groups: dict[str, list[ItemRecord]] = {}
    for it in items:
        groups.setdefault(it.category, []).append(it)
    groups["all"] = list(items)
    rows = []
    for cat, its in groups.items():
        by_status: Counter[str] = Counter(str(it.status) for it in its)
        marginal = sum(is_marginal(it) for it in its)
        rows.append((cat, {s: by_status[s] for s in STATUS_ORDER}, marginal, len(its)))
    return rows


@dataclass(frozen=True)
class Finding:
    """A failed or marginal criterion, or an item that errored or did not run: an entry of
    the findings log."""

    number: int
    item_id: str
    item_title: str
    subject: str  # the criterion name, or "test item" for an error
    observed: str
    severity: str  # "major" (fail, error) or "minor" (marginal); the reviewer may revise it
    fmea_severity: str  # from the FMEA worksheet for the item's references, if any
    time: float | None


def findings(items: list[ItemRecord], fmea_severity: dict[str, str]) -> list[Finding]:
    """The findings log, in the order of the items and their criteria."""
    out: list[Finding] = []
    for it in items:
        sev = ", ".join(dict.fromkeys(fmea_severity[f] for f in it.fmea if f in fmea_severity))
        if it.status in ("error", "not_run"):
            out.append(
                Finding(
                    len(out) + 1,
                    it.id,
                    it.title,
                    "test item",
                    it.reason or it.status.replace("_", " "),
                    "major",
                    sev,
                    None,
                )
            )
        for c in it.criteria:
            if c.verdict not in ("fail", "marginal", "error"):
                continue
            severity = "minor" if c.verdict == "marginal" else "major"
            out.append(
                Finding(
                    len(out) + 1,
                    it.id,
                    it.title,
                    c.name,
                    observed(c),
                    severity,
                    sev,
                    c.first_violation,
                )
            )
    return out


def observed(c: CriterionResult) -> str:
    """One sentence: what was measured against what limit, and the verdict."""
    if c.measured is None:
        text = f"{c.verdict}: no measured value"
    else:
        op = op_of(c)
        lim = "undefined" if c.limit is None else f"{fmt(c.limit)} {c.unit}".strip()
        text = f"{c.verdict}: measured {fmt(c.measured)} {c.unit}".rstrip() + f", limit {op} {lim}"
    return f"{text}; {c.detail}" if c.detail else text


def fmt(x: float | None, digits: int = 4) -> str:
    """A number for a person: 4 significant digits, '—' when undefined."""
    if x is None:
        return "—"
    if not math.isfinite(x):
        return str(x)
    return f"{x:.{digits}g}"
