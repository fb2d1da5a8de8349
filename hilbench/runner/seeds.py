"""Running every test item at several seeds: `hilbench run --seeds N`, and what is judged
over the seeds.

A verdict that flips with the seed says as much about the seed as about the control system.
With `--seeds N` every test item runs N times: at its own seed (the test case's `seed:`, or
`--seed`) and at N - 1 seeds derived from it, and each run is an item of its own whose id
ends in `[seed=S]`, so `hilbench run --seed S` reproduces it alone.

The k-th seed (k = 0 .. N - 1) is `base + SEED_STRIDE * k`: fixed, readable, and far apart
enough that a matrix over consecutive seeds (`seed: [11, 12, 13]`) never repeats one. Nearby
integers are no weaker than distant ones: the bench spreads every seed through numpy's
SeedSequence (sim/build.py), whose streams for different seeds are independent.
`hilbench qualify --seeds N` runs its k-th pass at the same k-th seed (`--hilbench-seed-index`).

Over the seeds of one case the run record gets (results.write_run_record):

- the seed-robustness table (`seed_table`): per criterion the worst value over the seeds,
  the limit and the margin, as `hilbench seeds` prints it;
- the verdicts of statistical criteria (`over_seeds:`, scenario/overseeds.py): k of n seeds
  passed the per-seed check, the share k / n against `at_least`, and the one-sided lower
  confidence bound on it (Clopper-Pearson). In such a run a seed item's own status leaves
  its statistical criteria out (`pooled`): one seed in twenty missing a 95 % criterion is
  what the criterion allows, not a failure of that seed.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass, field

from hilbench.runner.record import (
    CriterionResult,
    ItemRecord,
    OverSeedsVerdict,
    SeedRow,
)

SEED_STRIDE = 1000
MARGIN_WANTED = 0.2  # of the limit: the worst value over the seeds at least this far from it
NOTE = "seed margin:"  # a criterion's description gives the reason for a smaller margin
BOUND_LEVEL = 0.95  # the confidence of the lower bound reported beside every share
_SUFFIX = re.compile(r"\[seed=(\d+)\]$")


def derived_seeds(base: int, n: int) -> list[int]:
    """The n seeds an item runs at with `--seeds n`, its own first."""
    if n < 1:
        raise ValueError(f"--seeds needs a count of at least 1, got {n}")
    return [base + SEED_STRIDE * k for k in range(n)]


def derived_seed(base: int, k: int) -> int:
    """The k-th of derived_seeds(base, n) (k = 0: the item's own seed)."""
    if k < 0:
        raise ValueError(f"a seed index is 0 or more, got {k}")
    return derived_seeds(base, k + 1)[k]


def seeded_id(item_id: str, seed: int) -> str:
    """`thruster-loss[thruster=4]` at seed 1003 -> `thruster-loss[thruster=4][seed=1003]`."""
    return f"{item_id}[seed={seed}]"


def split_seeded_id(item_id: str) -> tuple[str, int | None]:
    """The item id without its `[seed=S]` suffix, and S (None when there is none)."""
    match = _SUFFIX.search(item_id)
    if match is None:
        return item_id, None
    return item_id[: match.start()], int(match.group(1))


def seeds_per_case(items: Iterable[ItemRecord]) -> int:
    """The most seeds any case ran at in a run (1 for a run without --seeds)."""
    counts: dict[str, int] = {}
    for item in items:
        base, _ = split_seeded_id(item.id)
        counts[base] = counts.get(base, 0) + 1
    return max(counts.values(), default=1)


# --- the seed items' own status ----------------------------------------------------------


def pooled(record: ItemRecord) -> ItemRecord:
    """A seed item of a `--seeds N` run: its statistical criteria are per-seed observations,
    judged over the seeds, so they leave the item's status out."""
    stat = [c for c in record.criteria if c.over_seeds is not None]
    if not stat or record.status not in ("passed", "failed", "error"):
        return record
    from hilbench.runner.execute import _status

    criteria = [
        c.model_copy(update={"detail": _joined(c.detail, "per-seed check; judged over the seeds")})
        if c.over_seeds is not None
        else c
        for c in record.criteria
    ]
    update: dict[str, object] = {"criteria": criteria}
    bench_error = record.reason.startswith("bench self-check failed")
    if record.status == "failed" or (record.status == "error" and bench_error):
        status, reason = _status([c for c in criteria if c.over_seeds is None])
        update.update(status=status, reason=reason)
    return record.model_copy(update=update)


def single_seed(record: ItemRecord) -> ItemRecord:
    """An item run at one seed: its statistical criteria are judged as per-seed checks, and
    say that their share over seeds was not judged."""
    if not any(c.over_seeds is not None for c in record.criteria):
        return record
    criteria = [
        c.model_copy(update={"detail": _joined(c.detail, not_judged_text(c.over_seeds.min_seeds))})
        if c.over_seeds is not None
        else c
        for c in record.criteria
    ]
    return record.model_copy(update={"criteria": criteria})


def not_judged_text(min_seeds: int) -> str:
    return (
        "per-seed check judged at this seed; the share over seeds: not judged, needs "
        f"--seeds N >= {min_seeds}"
    )


def _joined(detail: str, note: str) -> str:
    return f"{detail}; {note}" if detail else note


# --- statistical criteria over the seeds --------------------------------------------------


def lower_bound(passed: int, seeds: int, level: float = BOUND_LEVEL) -> float:
    """One-sided Clopper-Pearson lower confidence bound on a share from `passed` of `seeds`:
    the p at which P(X >= passed | n, p) = 1 - level, i.e. the (1 - level) quantile of
    Beta(passed, seeds - passed + 1) (Clopper and Pearson 1934). 0 when none passed."""
    if seeds <= 0 or passed <= 0:
        return 0.0
    from scipy.stats import beta

    return float(beta.ppf(1.0 - level, passed, seeds - passed + 1))


def over_seeds_verdicts(items: Iterable[ItemRecord]) -> list[OverSeedsVerdict]:
    """One verdict per statistical criterion of each case, over the seeds it ran at."""
    groups: dict[tuple[str, str], list[tuple[ItemRecord, CriterionResult]]] = {}
    for item in items:
        base, _ = split_seeded_id(item.id)
        for c in item.criteria:
            if c.over_seeds is not None:
                groups.setdefault((base, c.name), []).append((item, c))
    return [_verdict(case, name, pairs) for (case, name), pairs in groups.items()]


def _verdict(
    case: str, name: str, pairs: list[tuple[ItemRecord, CriterionResult]]
) -> OverSeedsVerdict:
    spec = pairs[0][1].over_seeds
    assert spec is not None
    judged = [(i, c) for i, c in pairs if c.verdict in ("pass", "marginal", "fail")]
    judged = [(i, c) for i, c in judged if i.status in ("passed", "failed")]
    n = len(judged)
    k = sum(1 for _, c in judged if c.verdict != "fail")
    level = spec.confidence or BOUND_LEVEL
    out = OverSeedsVerdict(
        case=case,
        criterion=name,
        expression=pairs[0][1].expression,
        kind=pairs[0][1].kind,
        at_least=spec.at_least,
        min_seeds=spec.min_seeds,
        confidence=spec.confidence,
        seeds=n,
        passed=k,
        share=k / n if n else None,
        lower_bound=lower_bound(k, n, level) if n else None,
        bound_level=level,
        verdict="not_judged",
        failed_seeds=sorted(i.seed for i, c in judged if c.verdict == "fail"),
    )
    left_out = len(pairs) - n
    gone = f"; {left_out} seed(s) without a per-seed result (error or not run)" if left_out else ""
    if n < spec.min_seeds:
        out.reason = f"not judged: needs --seeds N >= {spec.min_seeds}, ran {n}{gone}"
        return out
    assert out.share is not None and out.lower_bound is not None
    judged_value = out.lower_bound if spec.confidence else out.share
    what = f"lower {100 * level:.0f} % bound {pct(out.lower_bound)}" if spec.confidence else "share"
    passed = judged_value >= spec.at_least - 1e-12
    out.verdict = "pass" if passed else "fail"
    out.reason = (
        f"{k}/{n} seeds passed ({pct(out.share)}); {what} "
        f"{'>=' if passed else '<'} {pct(spec.at_least)}{gone}"
    )
    return out


def pct(share: float | None) -> str:
    return "-" if share is None else f"{100 * share:.1f} %"


def verdict_line(v: OverSeedsVerdict) -> str:
    """`PASSED  case / criterion: 19/20 seeds (95.0 %), at least 95.0 %; 95 % lower bound
    77.5 %`, or `NOT JUDGED  case / criterion: at least 95.0 %: needs --seeds N >= 20, ran 1`."""
    word = {"pass": "PASSED", "fail": "FAILED", "not_judged": "NOT JUDGED"}[v.verdict]
    head = f"{word:<10} {v.case} / {v.criterion}: "
    if v.verdict == "not_judged":
        return head + f"at least {pct(v.at_least)} of seeds: {v.reason}"
    bound = f"; {100 * v.bound_level:.0f} % lower bound {pct(v.lower_bound)}"
    judged = " (judged on the bound)" if v.confidence else ""
    return (
        head + f"{v.passed}/{v.seeds} seeds ({pct(v.share)}), at least {pct(v.at_least)}"
        f"{bound}{judged}"
    )


# --- the seed-robustness table ------------------------------------------------------------


@dataclass
class Row:
    """One criterion of one test item, over all the seeds it ran at."""

    item: str
    criterion: str
    kind: str = "system"
    sense: str = ""
    unit: str = ""
    limit: float | None = None
    values: list[float] = field(default_factory=list)
    seeds: int = 0
    failed: list[int] = field(default_factory=list)
    note: str = ""
    over_seeds: OverSeedsVerdict | None = None  # a statistical criterion: judged on the share

    def worst(self) -> float | None:
        """The measured value nearest the limit (or past it) over the seeds."""
        if not self.values:
            return None
        return max(self.values) if self.sense in ("<", "<=") else min(self.values)

    def margin(self) -> float | None:
        """(limit - worst) / |limit| for `<`, (worst - limit) / |limit| for `>`."""
        worst = self.worst()
        if worst is None or self.limit is None or self.limit == 0 or not self.sense:
            return None
        gap = self.limit - worst if self.sense in ("<", "<=") else worst - self.limit
        return gap / abs(self.limit)

    def status(self, wanted: float) -> str:
        if self.over_seeds is not None:  # the share is the verdict, not the worst seed
            return {"pass": "ok", "fail": "FAIL", "not_judged": "not judged"}[
                self.over_seeds.verdict
            ]
        if self.failed:
            return "FAIL"
        m = self.margin()
        if m is None or m >= wanted:
            return "ok"
        return "noted" if self.note else "LOW"


def rows_of(
    items: Iterable[ItemRecord], notes: dict[tuple[str, str], str] | None = None
) -> list[Row]:
    """Rows keyed by (item id without its [seed=S], criterion name), in the items' order.
    notes: (case, criterion) -> the reason for a small margin; by default the text after
    `seed margin:` in the criterion's description as the record holds it."""
    items = list(items)
    rows: dict[tuple[str, str], Row] = {}
    for item in items:
        base, _ = split_seeded_id(item.id)
        for c in item.criteria:
            key = (base, c.name)
            row = rows.get(key)
            if row is None:
                note = notes.get(key, "") if notes is not None else written_note(c.description)
                row = rows[key] = Row(base, c.name, note=note)
            _add(row, item, c)
    verdicts = {(v.case, v.criterion): v for v in over_seeds_verdicts(items)}
    for key, row in rows.items():
        row.over_seeds = verdicts.get(key)
    return list(rows.values())


def written_note(description: str) -> str:
    """The reason after `seed margin:` in a criterion's description, or ""."""
    at = description.lower().find(NOTE)
    return description[at + len(NOTE) :].strip() if at >= 0 else ""


def _add(row: Row, item: ItemRecord, c: CriterionResult) -> None:
    row.seeds += 1
    row.kind, row.sense, row.unit = c.kind, row.sense or c.sense, row.unit or c.unit
    if c.limit is not None:
        row.limit = c.limit
    if c.measured is not None and math.isfinite(c.measured):
        row.values.append(c.measured)
    if c.verdict in ("fail", "error") or item.status == "error":
        row.failed.append(item.seed)


def seed_table(rows: Iterable[Row], wanted: float = MARGIN_WANTED) -> list[SeedRow]:
    """The rows as the run record keeps them."""
    return [
        SeedRow(
            case=r.item,
            criterion=r.criterion,
            kind="bench" if r.kind == "bench" else "system",
            seeds=r.seeds,
            worst=r.worst(),
            limit=r.limit,
            sense=r.sense,
            unit=r.unit,
            margin=r.margin(),
            status=r.status(wanted),
            failed_seeds=list(r.failed),
            reason=r.note if r.status(wanted) == "noted" else _stat_reason(r),
        )
        for r in rows
    ]


def _stat_reason(r: Row) -> str:
    return "" if r.over_seeds is None else f"over seeds: {r.over_seeds.reason}"


def record_fields(items: list[ItemRecord]) -> dict[str, object]:
    """The run record's seed fields (empty where every case ran at one seed)."""
    n = seeds_per_case(items)
    return {
        "seeds_per_case": n,
        "seed_robustness": seed_table(rows_of(items)) if n > 1 else [],
        "over_seeds": over_seeds_verdicts(items),  # at one seed: each "not judged"
    }
