"""Comparing two runs: status changes per item and the change of every criterion's value.

This is how a team sees that this week's control software holds position worse than last
week's. Items are matched by id, criteria by name within an item. A criterion's change is
measured in its limit's own scale (see hilbench.report.verdicts):

    worse % = 100 (e_B - e_A),   e = exceedance of the measured value over the limit

so +30 % means run B used 30 % more of the limit than run A (each run against its own
limit, should the limit have changed). A regression is any of:

- an item's status got worse (passed -> skipped -> failed/error/not_run) or it vanished;
- a criterion's verdict got worse (pass -> marginal -> fail/error) or the criterion vanished;
- a criterion got worse by more than the threshold (default 5 % of the limit).

`compare_main` is `hilbench compare`; with `--fail-on-regression` it exits 1 on any
regression, so a CI job can gate on it.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from hilbench.report.rundir import load_record
from hilbench.report.templating import render
from hilbench.report.verdicts import (
    STATUS_RANK,
    VERDICT_RANK,
    exceedance,
    fmt,
    sense_of,
)
from hilbench.runner.record import CriterionResult, ItemRecord, RunRecord
from hilbench.yamlload import InputError

DEFAULT_THRESHOLD_PCT = 5.0
CONSOLE_ROWS = 15

ItemKind = Literal["regression", "improvement", "changed", "unchanged", "added", "removed"]
ITEM_KINDS: tuple[ItemKind, ...] = (
    "regression",
    "improvement",
    "changed",
    "unchanged",
    "added",
    "removed",
)


@dataclass(frozen=True)
class ItemChange:
    item_id: str
    title: str
    status_a: str | None  # None: not in run A
    status_b: str | None  # None: not in run B
    kind: ItemKind


@dataclass(frozen=True)
class CriterionChange:
    item_id: str
    name: str
    unit: str
    measured_a: float | None
    measured_b: float | None
    limit_a: float | None
    limit_b: float | None
    verdict_a: str | None  # None: not in run A
    verdict_b: str | None  # None: not in run B
    at_most: bool
    worse_pct: float | None  # + worse, in % of the limit; None when not computable
    regression: bool

    @property
    def change_pct_of_a(self) -> float | None:
        """The plain relative change of the measured value, for the reader's intuition."""
        a, b = self.measured_a, self.measured_b
        if a is None or b is None or a == 0:
            return None
        return 100.0 * (b - a) / abs(a)


@dataclass
class Comparison:
    run_a: RunRecord
    run_b: RunRecord
    threshold_pct: float
    items: list[ItemChange] = field(default_factory=list)
    criteria: list[CriterionChange] = field(default_factory=list)  # worst first

    def reseeded(self) -> list[str]:
        """Items run with another seed in B: their changes are partly the noise's."""
        seeds_a = {it.id: it.seed for it in self.run_a.items}
        return [it.id for it in self.run_b.items if seeds_a.get(it.id, it.seed) != it.seed]

    @property
    def regressions(self) -> int:
        items = sum(c.kind in ("regression", "removed") for c in self.items)
        return items + sum(c.regression for c in self.criteria)

    def summary_lines(self, rows: int = CONSOLE_ROWS) -> list[str]:
        """The console summary: counts, item status changes, then the worst criteria."""
        kinds = {k: sum(c.kind == k for c in self.items) for k in ITEM_KINDS}
        lines = [
            f"compare {self.run_a.run_id} -> {self.run_b.run_id}: {len(self.items)} items; "
            f"{self.regressions} regression(s); items: {kinds['regression']} worse, "
            f"{kinds['improvement']} better, {kinds['added']} added, {kinds['removed']} removed"
        ]
        reseeded = self.reseeded()
        if reseeded:
            named = ", ".join(reseeded[:5]) + (", ..." if len(reseeded) > 5 else "")
            lines.append(
                f"  NOTE: {len(reseeded)} item(s) ran with another seed than in "
                f"{self.run_a.run_id} ({named}): their changes include another draw of the noise"
            )
        for i in self.items:
            if i.kind != "unchanged":
                was, now = i.status_a or "—", i.status_b or "—"
                lines.append(f"  {i.kind.upper():<11} {i.item_id}: {was} -> {now}")
        worse = [c for c in self.criteria if c.regression or (c.worse_pct or 0) > 0]
        lines += ["  " + criterion_line(c) for c in worse[:rows]]
        if len(worse) > rows:
            lines.append(f"  ... {len(worse) - rows} more criteria got worse (see the HTML page)")
        return lines


def criterion_line(c: CriterionChange) -> str:
    pct = "    n/a" if c.worse_pct is None else f"{c.worse_pct:+6.1f}%"
    flag = "REGRESSION" if c.regression else "worse"
    op = "≤" if c.at_most else "≥"
    unit = f" {c.unit}" if c.unit else ""
    return (
        f"{flag:<10} {pct} {c.item_id} / {c.name}: {fmt(c.measured_a)} -> {fmt(c.measured_b)}"
        f"{unit} (limit {op} {fmt(c.limit_b if c.limit_b is not None else c.limit_a)}{unit}; "
        f"{c.verdict_a or '—'} -> {c.verdict_b or '—'})"
    )


def compare_runs(
    run_a: Path, run_b: Path, threshold_pct: float = DEFAULT_THRESHOLD_PCT
) -> Comparison:
    """Compare run B (new) against run A (reference). InputError for a bad run directory."""
    a, b = load_record(run_a), load_record(run_b)
    out = Comparison(a, b, threshold_pct)
    items_a = {it.id: it for it in a.items}
    items_b = {it.id: it for it in b.items}
    for item_id in [*items_a, *(i for i in items_b if i not in items_a)]:
        ia, ib = items_a.get(item_id), items_b.get(item_id)
        out.items.append(item_change(ia, ib))
        if ia is not None and ib is not None:
            out.criteria += criterion_changes(ia, ib, threshold_pct)
    out.criteria.sort(key=_worst_first)
    return out


def _worst_first(c: CriterionChange) -> tuple[int, float]:
    return (0 if c.regression else 1, -(c.worse_pct if c.worse_pct is not None else -math.inf))


def item_change(a: ItemRecord | None, b: ItemRecord | None) -> ItemChange:
    if a is None and b is not None:
        return ItemChange(b.id, b.title, None, b.status, "added")
    if b is None and a is not None:
        return ItemChange(a.id, a.title, a.status, None, "removed")
    assert a is not None and b is not None
    ra, rb = STATUS_RANK[a.status], STATUS_RANK[b.status]
    kind: ItemKind = (
        "regression"
        if rb > ra
        else "improvement"
        if rb < ra
        else "changed"
        if a.status != b.status
        else "unchanged"
    )
    return ItemChange(b.id, b.title or a.title, a.status, b.status, kind)


def criterion_changes(a: ItemRecord, b: ItemRecord, threshold_pct: float) -> list[CriterionChange]:
    """Criteria matched by name (and by order among equal names)."""
    by_a = _keyed(a.criteria)
    by_b = _keyed(b.criteria)
    out = []
    for key in [*by_a, *(k for k in by_b if k not in by_a)]:
        ca, cb = by_a.get(key), by_b.get(key)
        out.append(criterion_change(a.id, ca, cb, threshold_pct))
    return out


def _keyed(criteria: list[CriterionResult]) -> dict[tuple[str, int], CriterionResult]:
    seen: dict[str, int] = {}
    out = {}
    for c in criteria:
        n = seen.get(c.name, 0)
        seen[c.name] = n + 1
        out[(c.name, n)] = c
    return out


def criterion_change(
    item_id: str, a: CriterionResult | None, b: CriterionResult | None, threshold_pct: float
) -> CriterionChange:
    ref = b if b is not None else a
    assert ref is not None
    sense = sense_of(ref)
    worse: float | None = None
    if a is not None and b is not None:
        ea, eb = exceedance(a, sense), exceedance(b, sense)
        if ea is not None and eb is not None:
            worse = 100.0 * (eb - ea)
    if b is None:
        regression = True  # a criterion that vanished no longer guards anything
    elif a is None:
        regression = VERDICT_RANK[b.verdict] > 0
    else:
        regression = VERDICT_RANK[b.verdict] > VERDICT_RANK[a.verdict] or (
            worse is not None and worse > threshold_pct
        )
    return CriterionChange(
        item_id=item_id,
        name=ref.name,
        unit=ref.unit,
        measured_a=a.measured if a else None,
        measured_b=b.measured if b else None,
        limit_a=a.limit if a else None,
        limit_b=b.limit if b else None,
        verdict_a=a.verdict if a else None,
        verdict_b=b.verdict if b else None,
        at_most=sense == "at_most",
        worse_pct=worse,
        regression=regression,
    )


def write_comparison_html(comparison: Comparison, out: Path) -> Path:
    html = render("compare.html", c=comparison, fmt=fmt)
    out.write_text(html, encoding="utf-8")
    return out


def compare_main(argv: list[str] | None = None) -> int:
    """`hilbench compare RUN_A RUN_B [--fail-on-regression] [--threshold PCT] [--out FILE]`.

    Exit 0: compared (and no regression, when --fail-on-regression is given);
    1: regressions and --fail-on-regression; 2: usage error or a bad run directory.
    """
    parser = argparse.ArgumentParser(
        prog="hilbench compare",
        description="Compare run B against run A (the reference): status changes per item "
        "and the change of every criterion, worst first.",
    )
    parser.add_argument("run_a", type=Path, metavar="RUN_A", help="reference run directory")
    parser.add_argument("run_b", type=Path, metavar="RUN_B", help="new run directory")
    parser.add_argument(
        "--fail-on-regression",
        action="store_true",
        help="exit 1 when anything got worse (for CI gates)",
    )
    parser.add_argument(
        "--threshold",
        type=float,
        default=DEFAULT_THRESHOLD_PCT,
        metavar="PCT",
        help="a criterion worse by more than PCT %% of its limit is a "
        f"regression (default {DEFAULT_THRESHOLD_PCT:g})",
    )
    parser.add_argument(
        "--out", type=Path, metavar="FILE", help="the HTML page (default RUN_B/compare.html)"
    )
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    if not math.isfinite(args.threshold) or args.threshold < 0:
        print("hilbench compare: --threshold must be a percentage >= 0", file=sys.stderr)
        return 2
    try:
        comparison = compare_runs(args.run_a, args.run_b, args.threshold)
        page = write_comparison_html(comparison, args.out or args.run_b / "compare.html")
    except InputError as exc:
        print(f"hilbench compare: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"hilbench compare: cannot write the page: {exc}", file=sys.stderr)
        return 2
    print("\n".join(comparison.summary_lines()))
    print(f"  page: {page}")
    return 1 if args.fail_on_regression and comparison.regressions else 0
