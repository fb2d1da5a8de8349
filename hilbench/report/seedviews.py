"""The report's "Seed robustness" and "Bench self-checks" sections, from the record only.

Seed robustness: with several seeds per case (`hilbench run --seeds N`, `hilbench seeds`)
the record holds the table `hilbench seeds` prints (RunRecord.seed_robustness: per
criterion the worst value over the seeds, the limit, the margin, the written reason where
the margin is below 20 %) and the verdicts of statistical criteria (RunRecord.over_seeds).
A record written before those fields existed gets them computed from its items
(hilbench.runner.seeds), so `hilbench report DIR` shows the same table either way.

Bench self-checks: criteria with `kind: bench` check the bench (its watchdog, its fault
injection, its counters), not the control system, so they are listed in a section of
their own, counted apart, and left out of each item's verdicts on the system.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from hilbench.report.verdicts import fmt, op_of
from hilbench.runner.record import CriterionResult, ItemRecord, OverSeedsVerdict, RunRecord, SeedRow
from hilbench.runner.seeds import MARGIN_WANTED, pct, record_fields, split_seeded_id


@dataclass(frozen=True)
class SeedRowView:
    case: str
    criterion: str
    worst: str
    limit: str
    margin: str
    seeds: str
    status: str
    reason: str
    css: str  # ok | low | fail: the status's colour


@dataclass(frozen=True)
class OverSeedsView:
    case: str
    criterion: str
    expression: str
    passed: str  # "19/20"
    share: str
    at_least: str
    bound: str
    verdict: str  # pass | fail | not judged
    reason: str


@dataclass
class SeedSection:
    seeds_per_case: int
    wanted: str
    rows: list[SeedRowView] = field(default_factory=list)
    bench_rows: list[SeedRowView] = field(default_factory=list)
    statistical: list[OverSeedsView] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=dict)  # status -> rows

    @property
    def shown(self) -> bool:
        return bool(self.rows or self.bench_rows or self.statistical)


def seed_section(record: RunRecord) -> SeedSection:
    """The section's content: empty (not shown) for a run at one seed per case without
    statistical criteria."""
    rows, verdicts, n = record.seed_robustness, record.over_seeds, record.seeds_per_case
    if not rows and not verdicts:  # a record from before these fields: the same, computed
        fields = record_fields(record.items)
        n = int(fields["seeds_per_case"])  # type: ignore[call-overload]
        rows = fields["seed_robustness"]  # type: ignore[assignment]
        verdicts = fields["over_seeds"]  # type: ignore[assignment]
    section = SeedSection(seeds_per_case=n, wanted=f"{100 * MARGIN_WANTED:.0f} %")
    for r in rows:
        view = _row_view(r)
        (section.bench_rows if r.kind == "bench" else section.rows).append(view)
        if r.kind != "bench":
            section.counts[r.status] = section.counts.get(r.status, 0) + 1
    section.statistical = [_over_seeds_view(v) for v in verdicts]
    return section


def _with_unit(value: float | None, unit: str) -> str:
    return "—" if value is None else f"{fmt(value)} {unit}".rstrip()


def _row_view(r: SeedRow) -> SeedRowView:
    op = {"<": "<", "<=": "≤", ">": ">", ">=": "≥"}.get(r.sense, "")
    reason = r.reason
    if r.status == "LOW":
        reason = f"margin below {100 * MARGIN_WANTED:.0f} % and no written reason (seed margin:)"
    if r.status == "FAIL" and not reason:
        reason = "failed or errored at seed(s) " + ", ".join(str(s) for s in r.failed_seeds[:10])
    css = {"ok": "ok", "noted": "ok", "not judged": "low", "LOW": "low"}.get(r.status, "fail")
    return SeedRowView(
        case=r.case,
        criterion=r.criterion,
        worst=_with_unit(r.worst, r.unit),
        limit=f"{op} {_with_unit(r.limit, r.unit)}".strip() if r.limit is not None else "—",
        margin="—" if r.margin is None else f"{100 * r.margin:.0f} %",
        seeds=str(r.seeds),
        status=r.status,
        reason=reason,
        css=css,
    )


def _over_seeds_view(v: OverSeedsVerdict) -> OverSeedsView:
    bound = f"{pct(v.lower_bound)} ({100 * v.bound_level:.0f} %, one-sided)"
    return OverSeedsView(
        case=v.case,
        criterion=v.criterion,
        expression=v.expression,
        passed=f"{v.passed}/{v.seeds}",
        share=pct(v.share),
        at_least=pct(v.at_least) + (" (on the bound)" if v.confidence else ""),
        bound="—" if v.lower_bound is None or not v.seeds else bound,
        verdict=v.verdict.replace("_", " "),
        reason=v.reason,
    )


@dataclass(frozen=True)
class BenchRow:
    item: str
    anchor: str
    criterion: str
    expression: str
    measured: str
    limit: str
    verdict: str
    detail: str


@dataclass
class BenchSection:
    rows: list[BenchRow] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=dict)  # verdict -> criteria

    def summary(self) -> str:
        """`4 passed, 1 failed` over the bench self-checks of the run."""
        order = ("pass", "marginal", "fail", "error")
        words = {"pass": "passed", "marginal": "marginal", "fail": "failed", "error": "error"}
        return ", ".join(f"{self.counts[v]} {words[v]}" for v in order if self.counts.get(v))


def bench_section(items: list[ItemRecord], anchor_of: dict[str, str]) -> BenchSection:
    """Every bench self-check of the run, in the items' order."""
    section = BenchSection()
    for it in items:
        for c in it.criteria:
            if c.kind != "bench":
                continue
            section.rows.append(_bench_row(it, c, anchor_of.get(it.id, "")))
            section.counts[c.verdict] = section.counts.get(c.verdict, 0) + 1
    return section


def _bench_row(it: ItemRecord, c: CriterionResult, anchor: str) -> BenchRow:
    unit = f" {c.unit}" if c.unit else ""
    return BenchRow(
        item=it.id,
        anchor=anchor,
        criterion=c.name,
        expression=c.expression,
        measured="—" if c.measured is None else fmt(c.measured) + unit,
        limit="—" if c.limit is None else f"{op_of(c)} {fmt(c.limit)}{unit}",
        verdict=c.verdict,
        detail=c.detail,
    )


def on_system(it: ItemRecord) -> ItemRecord:
    """The item with its verdicts on the system only (its bench self-checks set apart)."""
    if not any(c.kind == "bench" for c in it.criteria):
        return it
    return it.model_copy(update={"criteria": [c for c in it.criteria if c.kind != "bench"]})


def worst_candidates(it: ItemRecord) -> ItemRecord:
    """The criteria that may be an item's worst: its verdicts on the system, less (in a seed
    item of a --seeds run) its statistical checks, whose verdict is the share over seeds."""
    system = on_system(it)
    if split_seeded_id(it.id)[1] is None:
        return system
    kept = [c for c in system.criteria if c.over_seeds is None]
    return system.model_copy(update={"criteria": kept}) if kept else system
