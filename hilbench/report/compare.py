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

Before the metrics, the page shows what changed between the runs (`setup_diff`): the
record's configuration control (hilbench's version and commit, the control systems, every
file's digest: runner/provenance.py), the system under test, and each common item's setup
(fixture values, overrides, control-system parameters, seed). A regression with no change
in that list is a change in the bench or the noise; one beside "gain 0.3 -> 0.45" explains
itself. For the items that changed, the criteria signals of both runs are overlaid.

Two runs of different programs, or that share too few items, are not a regression pair:
`compare` refuses them (exit 2) unless `--force`.

`compare_main` is `hilbench compare`; with `--fail-on-regression` it exits 1 on any
regression, so a CI job can gate on it. It writes only the page named by `--out`, never
into the run directories (they are archived evidence).
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from hilbench.report import criterionplots
from hilbench.report.canvas import Figureish, Figures
from hilbench.report.rundir import load_record, open_log
from hilbench.report.templating import render
from hilbench.report.verdicts import (
    STATUS_RANK,
    VERDICT_RANK,
    exceedance,
    fmt,
    sense_of,
)
from hilbench.report.views import flatten
from hilbench.runner.record import CriterionResult, ItemRecord, RunRecord
from hilbench.yamlload import InputError

DEFAULT_THRESHOLD_PCT = 5.0
CONSOLE_ROWS = 15
MIN_SHARED = 0.5  # of the smaller run's items: below, the runs are not a regression pair
MAX_DIFF_ROWS = 400
MAX_OVERLAY_ITEMS = 10
MAX_OVERLAYS_PER_ITEM = 4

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


@dataclass(frozen=True)
class SetupChange:
    """One value that differs between the runs: where, what, before and after."""

    scope: str  # "run" or an item id
    key: str  # dotted, e.g. provenance.files[control system] hilbench/...: sha256
    a: str  # "—" when absent in run A
    b: str


@dataclass
class Comparison:
    run_a: RunRecord
    run_b: RunRecord
    threshold_pct: float
    items: list[ItemChange] = field(default_factory=list)
    criteria: list[CriterionChange] = field(default_factory=list)  # worst first
    setup: list[SetupChange] = field(default_factory=list)
    setup_truncated: int = 0  # changes beyond MAX_DIFF_ROWS, not listed
    unrelated: list[str] = field(default_factory=list)  # why the runs are no pair (forced)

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
        changed = len(self.setup) + self.setup_truncated
        lines.append(f"  setup: {changed} value(s) changed" + (":" if changed else ""))
        for d in self.setup[:rows]:
            lines.append(f"    {d.scope} / {d.key}: {d.a} -> {d.b}")
        if changed > rows:
            lines.append(f"    ... {changed - rows} more (see the HTML page)")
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


def relatedness(a: RunRecord, b: RunRecord) -> list[str]:
    """Why two runs are not a regression pair (empty: they are): another program, or too
    few items in common (a retest of some items of a run is fine)."""
    reasons = []
    if a.program_title != b.program_title:
        reasons.append(f"different programs: {a.program_title!r} and {b.program_title!r}")
    prog_a = (a.provenance.get("program") or {}).get("path")
    prog_b = (b.provenance.get("program") or {}).get("path")
    if prog_a and prog_b and prog_a != prog_b:
        reasons.append(f"different program files: {prog_a} and {prog_b}")
    ids_a, ids_b = {it.id for it in a.items}, {it.id for it in b.items}
    shared = ids_a & ids_b
    smaller = min(len(ids_a), len(ids_b))
    if not shared:
        reasons.append("no test item in common")
    elif len(shared) < MIN_SHARED * smaller:
        reasons.append(
            f"only {len(shared)} of the smaller run's {smaller} items in common "
            f"(a regression pair shares at least {MIN_SHARED:.0%})"
        )
    return reasons


def _files_by_path(prov: dict[str, object]) -> dict[str, str]:
    files = prov.get("files") or []
    out: dict[str, str] = {}
    for f in files if isinstance(files, list) else []:
        if isinstance(f, dict):
            out[f"{f.get('role', '')}: {f.get('path', '')}"] = str(f.get("sha256") or "(gone)")
    return out


def _run_facts(r: RunRecord) -> dict[str, str]:
    """The run-level values a regression pair is compared on, flattened."""
    prov = dict(r.provenance)
    facts = dict(flatten({"hilbench": prov.get("hilbench", {})}))
    facts.update(flatten({"control_systems": prov.get("control_systems", [])}))
    facts.update(flatten({"system_under_test": r.system_under_test}))
    facts.update(flatten({"substitution": r.substitution}))
    facts["hilbench_version"] = r.hilbench_version or "—"
    facts.update({f"file {k}": v for k, v in _files_by_path(prov).items()})
    program = prov.get("program")
    if isinstance(program, dict):
        facts["program file"] = f"{program.get('path', '')} {program.get('sha256', '')}"
    facts.pop("hilbench.location", None)  # where it was installed, not what it was
    return facts


def _item_facts(it: ItemRecord) -> dict[str, str]:
    facts = dict(flatten({"setup": it.setup}))
    facts["seed"] = str(it.seed)
    for f in it.files:
        facts[f"file {f.role}: {f.path}"] = f.sha256 or "(gone)"
    return facts


def setup_diff(a: RunRecord, b: RunRecord) -> list[SetupChange]:
    """Every run-level and per-item value that differs, run-level first."""
    out = _diff("run", _run_facts(a), _run_facts(b))
    items_b = {it.id: it for it in b.items}
    for ia in a.items:
        ib = items_b.get(ia.id)
        if ib is not None:
            out += _diff(ia.id, _item_facts(ia), _item_facts(ib))
    return out


def _diff(scope: str, fa: dict[str, str], fb: dict[str, str]) -> list[SetupChange]:
    keys = [*fa, *(k for k in fb if k not in fa)]
    return [
        SetupChange(scope, k, fa.get(k, "—"), fb.get(k, "—"))
        for k in keys
        if fa.get(k) != fb.get(k)
    ]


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


class UnrelatedRunsError(Exception):
    """The two runs are not a regression pair (see relatedness)."""

    def __init__(self, reasons: list[str]) -> None:
        super().__init__("; ".join(reasons))
        self.reasons = reasons


def compare_runs(
    run_a: Path,
    run_b: Path,
    threshold_pct: float = DEFAULT_THRESHOLD_PCT,
    force: bool = False,
) -> Comparison:
    """Compare run B (new) against run A (reference). InputError for a bad run directory;
    UnrelatedRunsError when they are no regression pair, unless force."""
    a, b = load_record(run_a), load_record(run_b)
    reasons = relatedness(a, b)
    if reasons and not force:
        raise UnrelatedRunsError(reasons)
    out = Comparison(a, b, threshold_pct, unrelated=reasons)
    changes = setup_diff(a, b)
    out.setup, out.setup_truncated = changes[:MAX_DIFF_ROWS], max(0, len(changes) - MAX_DIFF_ROWS)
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


def changed_items(c: Comparison) -> list[str]:
    """Items worth an overlay: status changed, or a criterion regressed or changed verdict,
    or moved by more than the threshold either way; worst first, at most MAX_OVERLAY_ITEMS."""
    ids: list[str] = []
    for k in c.criteria:  # worst first
        moved = k.worse_pct is not None and abs(k.worse_pct) > c.threshold_pct
        if (k.regression or moved or k.verdict_a != k.verdict_b) and k.item_id not in ids:
            ids.append(k.item_id)
    for i in c.items:
        if i.kind in ("regression", "improvement", "changed") and i.item_id not in ids:
            ids.append(i.item_id)
    return ids[:MAX_OVERLAY_ITEMS]


def overlay_figures(c: Comparison, run_a: Path, run_b: Path) -> list[tuple[str, list[Figureish]]]:
    """Per changed item, each criterion's judged signal from both runs on one axes."""
    items_a = {it.id: it for it in c.run_a.items}
    items_b = {it.id: it for it in c.run_b.items}
    figs = Figures()
    out: list[tuple[str, list[Figureish]]] = []
    for item_id in changed_items(c):
        ia, ib = items_a.get(item_id), items_b.get(item_id)
        if ia is None or ib is None:
            continue
        la, lb = open_log(run_a, ia), open_log(run_b, ib)
        if isinstance(la, str) or isinstance(lb, str):
            note = la if isinstance(la, str) else lb
            out.append((item_id, [criterionplots.Skipped("Overlay", str(note))]))
            continue
        by_name_b = {k.name: k for k in ib.criteria}
        drawn: list[Figureish] = []
        for ca in ia.criteria[:MAX_OVERLAYS_PER_ITEM]:
            cb = by_name_b.get(ca.name)
            if cb is None:
                continue
            fig = criterionplots.overlay_figure(
                figs,
                [(f"A {c.run_a.run_id}", la, ia, ca), (f"B {c.run_b.run_id}", lb, ib, cb)],
                f"{ca.name}: run A against run B",
            )
            if fig is not None:
                drawn.append(fig)
        out.append((item_id, drawn))
    return out


def write_comparison_html(
    comparison: Comparison,
    out: Path,
    run_dirs: tuple[Path, Path] | None = None,
) -> Path:
    overlays = overlay_figures(comparison, *run_dirs) if run_dirs else []
    html = render("compare.html", c=comparison, fmt=fmt, overlays=overlays)
    out.write_text(html, encoding="utf-8")
    return out


def _inside(path: Path, folder: Path) -> bool:
    try:
        path.resolve().relative_to(folder.resolve())
    except ValueError:
        return False
    return True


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
        "--out",
        type=Path,
        metavar="FILE",
        help="write the HTML page here (outside both run directories; default: no page)",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="compare runs of different programs or with few items in common anyway",
    )
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    if not math.isfinite(args.threshold) or args.threshold < 0:
        print("hilbench compare: --threshold must be a percentage >= 0", file=sys.stderr)
        return 2
    if args.out is not None and any(_inside(args.out, d) for d in (args.run_a, args.run_b)):
        print(
            f"hilbench compare: --out {args.out} is inside a run directory; run directories "
            "are archived evidence and are never written to: give a path outside them",
            file=sys.stderr,
        )
        return 2
    try:
        comparison = compare_runs(args.run_a, args.run_b, args.threshold, args.force)
        page = (
            write_comparison_html(comparison, args.out, (args.run_a, args.run_b))
            if args.out is not None
            else None
        )
    except UnrelatedRunsError as exc:
        print(
            f"hilbench compare: {args.run_a} and {args.run_b} are not a regression pair: "
            f"{exc}. Compare runs of the same program (a retest of some of its items is "
            "fine), or give --force to compare them anyway.",
            file=sys.stderr,
        )
        return 2
    except InputError as exc:
        print(f"hilbench compare: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"hilbench compare: cannot write the page: {exc}", file=sys.stderr)
        return 2
    if comparison.unrelated:
        print(
            "hilbench compare: WARNING (--force): not a regression pair: "
            + "; ".join(comparison.unrelated),
            file=sys.stderr,
        )
    print("\n".join(comparison.summary_lines()))
    print(f"  page: {page}" if page else "  no page written (give --out FILE for one)")
    return 1 if args.fail_on_regression and comparison.regressions else 0
