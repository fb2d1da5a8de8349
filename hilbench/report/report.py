"""The FAT-style HTML report of a run, made from its run directory only.

`write_report(run_dir)` reads `record.json` and `logs/*.parquet` and writes one
self-contained `index.html`: inline CSS, figures as base64 PNG, no script and no external
URL, so the file reads offline and can be archived as it is. `report_main` is the
`hilbench report` command.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from hilbench import __version__
from hilbench.report import views
from hilbench.report.canvas import Figureish
from hilbench.report.itemplots import Drawn, draw_items, needs_full_set
from hilbench.report.rundir import load_record, needs_rebuild
from hilbench.report.seedviews import bench_section, on_system, seed_section, worst_candidates
from hilbench.report.templating import render
from hilbench.report.traceability import (
    Coverage,
    Worksheet,
    fmea_coverage,
    load_worksheets,
    requirement_coverage,
    worksheet_from_record,
)
from hilbench.report.verdicts import (
    Finding,
    counts_by_category,
    findings,
    fmt,
    op_of,
    worst_criterion,
)
from hilbench.runner.record import AlarmRecord, CriterionResult, ItemRecord, RunRecord
from hilbench.yamlload import InputError

FULL_PLOTS_UP_TO = 20  # runs with more items draw the full figure set only where needed


@dataclass
class ItemView:
    item: ItemRecord
    anchor: str
    worst: str
    setup: list[tuple[str, list[tuple[str, str]]]]
    timeline: list[views.TimelineRow]
    criteria: list[views.CriterionRow]
    alarms: list[views.AlarmRow]
    quiet_alarms: list[str]
    findings: list[Finding]
    figures: list[Figureish]
    log_note: str
    fmea_links: list[tuple[str, str]]
    requirement_links: list[tuple[str, str]]
    sim_time: str
    wall_time: str
    plots_limited: bool = False
    bench_checks: list[views.CriterionRow] = field(default_factory=list)  # kind: bench


def write_report(
    run_dir: Path,
    out: Path | None = None,
    *,
    fmea: Path | None = None,
    full_plots: bool | None = None,
    workers: int | None = None,
) -> Path:
    """Write the run's report (default `<run_dir>/index.html`) and return its path.

    fmea: an FMEA worksheet (file or folder of YAML) listing the known FMEA items; without
    it the worksheet embedded in the record is used, if any.
    full_plots: draw every figure for every item (default: yes up to FULL_PLOTS_UP_TO items;
    above that, only failed, errored and marginal items get the full set).
    workers: draw in at most this many processes (default: up to two, when the CPUs are
    there; 1: in this process). The report is the same bytes either way.
    Raises InputError for a missing or corrupt run directory or worksheet.
    """
    run_dir = Path(run_dir)
    record = load_record(run_dir)
    sheet = (
        load_worksheets(fmea)
        if fmea
        else worksheet_from_record(record, str(run_dir / "record.json"))
    )
    html = render("report.html", **report_context(run_dir, record, sheet, full_plots, workers))
    target = Path(out) if out else run_dir / "index.html"
    target.write_text(html, encoding="utf-8")
    return target


def report_context(
    run_dir: Path,
    record: RunRecord,
    sheet: Worksheet | None,
    full_plots: bool | None,
    workers: int | None = None,
) -> dict[str, Any]:
    anchors = views.Anchors()
    items = record.items
    severity = {e.id: e.severity for e in (sheet.items if sheet else []) if e.severity}
    log = findings(items, severity)
    fmea_rows = fmea_coverage(items, sheet)
    req_rows = requirement_coverage(items, sheet)
    all_full = len(items) <= FULL_PLOTS_UP_TO if full_plots is None else full_plots
    fulls = [all_full or needs_full_set(it) for it in items]
    drawn = draw_items(run_dir, items, fulls, workers)
    item_views = [
        item_view(it, anchors, [f for f in log if f.item_id == it.id], d)
        for it, d in zip(items, drawn, strict=True)
    ]
    counts = counts_by_category(items)
    _, all_status, all_marginal, all_total = counts[-1]
    return {
        "record": record,
        "front": front_matter(record, sheet),
        "counts": counts,
        "verdict": views.overall_verdict(all_status, all_marginal, all_total),
        "items": item_views,
        "fmea_rows": [_coverage_view(r, anchors, "fmea") for r in fmea_rows],
        "req_rows": [_coverage_view(r, anchors, "req") for r in req_rows],
        "fmea_gaps": [r.id for r in fmea_rows if r.result == "gap"],
        "req_gaps": [r.id for r in req_rows if r.result == "gap"],
        "have_worksheet": sheet is not None,
        "have_requirements": bool(sheet and sheet.requirements),
        "findings": [(f, anchors("item", f.item_id)) for f in log],
        "finding_anchor": lambda f: f"finding-{f.number}",
        "generated": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "hilbench_version": __version__,
        "seeds": seed_section(record),  # seedviews.py: Seed robustness, statistical criteria
        "bench": bench_section(items, {it.id: anchors("item", it.id) for it in items}),
    }


def _coverage_view(row: Coverage, anchors: views.Anchors, kind: str) -> dict[str, Any]:
    return {
        "id": row.id,
        "anchor": anchors(kind, row.id),
        "description": row.description,
        "severity": row.severity,
        "known": row.known,
        "result": row.result,
        "covered": [(it.id, anchors("item", it.id), it.status) for it in row.items],
    }


def item_view(
    it: ItemRecord,
    anchors: views.Anchors,
    its_findings: list[Finding],
    drawn: Drawn,
) -> ItemView:
    worst = worst_criterion(worst_candidates(it))  # not a bench check, nor a share over seeds
    return ItemView(
        item=it,
        anchor=anchors("item", it.id),
        worst=_worst_text(worst) if worst else "",
        setup=views.setup_sections(it.setup),
        timeline=views.timeline(it),
        criteria=[views.criterion_row(c) for c in on_system(it).criteria],
        alarms=[views.alarm_row(a, it.criteria) for a in it.alarms if _noteworthy(a, it)]
        + [views.alarm_row(a, it.criteria, from_log=True) for a in drawn.log_alarms],
        quiet_alarms=[a.name for a in it.alarms if not _noteworthy(a, it)],
        findings=its_findings,
        figures=drawn.figures,
        log_note=drawn.note,
        fmea_links=[(f, anchors("fmea", f)) for f in dict.fromkeys(it.fmea)],
        requirement_links=[(r, anchors("req", r)) for r in dict.fromkeys(it.requirements)],
        sim_time=views.duration(it.sim_time),
        wall_time=views.duration(it.wall_time),
        plots_limited=not drawn.full,
        bench_checks=[views.criterion_row(c) for c in it.criteria if c.kind == "bench"],
    )


def _noteworthy(a: AlarmRecord, it: ItemRecord) -> bool:
    """Raised, or asserted either way; the rest is listed by name only."""
    asserted = a.expected is not None or any(
        views.names_alarm(c.expression, a.name) for c in it.criteria
    )
    return a.raised is not None or asserted


def _worst_text(c: CriterionResult) -> str:
    op = op_of(c)
    unit = f" {c.unit}" if c.unit else ""
    return f"{c.name}: {fmt(c.measured)}{unit} vs {op} {fmt(c.limit)}{unit} ({c.verdict})"


def front_matter(record: RunRecord, sheet: Worksheet | None) -> dict[str, Any]:
    sut = dict(record.system_under_test)
    vessels, controls = views.Names(), views.Names()
    for it in record.items:
        vessels.add(it.setup.get("vessel"))
        controls.add(it.setup.get("control_system"))
    if "vessel" in sut:
        vessels.add(sut["vessel"])
    known = ("name", "version", "commit", "checksum", "configuration")
    rest = {
        k: v
        for k, v in sut.items()
        if k not in (*known, "fmea", "parties", "independence", "vessel", "dp_class")
    }
    return {
        "sut_name": views.short(sut.get("name", "")) or ", ".join(controls.values),
        "sut_version": views.short(sut.get("version", "")),
        "sut_id": views.short(sut.get("commit") or sut.get("checksum") or ""),
        "sut_configuration": views.flatten(sut.get("configuration", {}))
        if sut.get("configuration")
        else [],
        "sut_other": views.flatten(rest) if rest else [],
        "vessels": ", ".join(vessels.values),
        "dp_class": views.short(sut.get("dp_class", "")),
        "seeds": views.seed_text(it.seed for it in record.items),
        "machine": views.flatten(record.environment) if record.environment else [],
        "parties": views.parties(sut.get("parties")),
        "independence": views.short(sut.get("independence", "")),
        "worksheet": len(sheet.items) if sheet else None,
        **configuration_control(record),
    }


def _system_row(cs: dict[str, Any]) -> dict[str, str]:
    version = cs.get("distribution") or cs.get("version") or cs.get("module_version") or ""
    return {
        "name": views.short(str(cs.get("name", ""))),
        "kind": views.short(str(cs.get("kind", ""))),
        "link": views.short(str(cs.get("link", "inprocess"))),
        "version": views.short(str(version)),
    }


def configuration_control(record: RunRecord) -> dict[str, Any]:
    """What pins the run (runner/provenance.py): hilbench's commit, the substitution, the
    control systems and every file's digest, formatted for the front matter."""
    prov, sub = record.provenance, record.substitution
    bench = prov.get("hilbench", {})
    if bench.get("commit"):
        local = " with local changes" if bench.get("dirty") else ""
        commit = f"git {bench['commit']}{local}"
    else:
        commit = f"installed {bench['installed']}" if bench.get("installed") else ""
    files = [*prov.get("files", [])]
    files += [prov["program"]] if prov.get("program") else []
    files += prov.get("fmea_worksheet", [])
    substitution = ""
    if sub:
        skipped = sub.get("not_substitutable") or []
        system = sub.get("system") or "each case's own system"
        substitution = f"{sub.get('options', '')}: {system} ran every item; "
        substitution += f"{len(skipped)} not substitutable (skipped)"
    return {
        "bench_commit": commit,
        "substitution": views.short(substitution),
        "control_systems": [_system_row(cs) for cs in prov.get("control_systems", [])],
        "files": [(f.get("role", ""), f.get("path", ""), f.get("sha256", "")) for f in files],
    }


def _default_worksheet() -> Path | None:
    """The worksheet of the project in the current folder, as `hilbench run` uses it
    (hilbench.toml's fmea, else fixtures/fmea/; hilbench.project.default_worksheet)."""
    from hilbench.project import default_worksheet

    return default_worksheet()


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be 1 or more, not {value}")
    return value


def report_main(argv: list[str] | None = None) -> int:
    """`hilbench report RUN_DIR [--out FILE] [--fmea PATH] [--full-plots] [--workers N]`:
    0 written, 2 bad input."""
    parser = argparse.ArgumentParser(
        prog="hilbench report",
        description="Regenerate a run's HTML report from its run "
        "directory (record.json and logs), without re-running anything.",
    )
    parser.add_argument("run_dir", type=Path, metavar="RUN_DIR")
    parser.add_argument("--out", type=Path, help="write here instead of RUN_DIR/index.html")
    parser.add_argument(
        "--fmea", type=Path, help="FMEA worksheet YAML file or folder (default fixtures/fmea/)"
    )
    parser.add_argument(
        "--full-plots", action="store_true", help="every figure for every item, however big the run"
    )
    parser.add_argument(
        "--workers",
        type=_positive_int,
        metavar="N",
        help="draw figures in at most N processes (default: up to 2 when CPUs are free)",
    )
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse has printed the usage
        return int(exc.code or 0)
    rebuilt = needs_rebuild(args.run_dir)
    try:
        path = write_report(
            args.run_dir,
            args.out,
            fmea=args.fmea or _default_worksheet(),
            full_plots=True if args.full_plots else None,
            workers=args.workers,
        )
    except InputError as exc:
        print(f"hilbench report: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"hilbench report: cannot write the report: {exc}", file=sys.stderr)
        return 2
    if rebuilt:
        print(
            f"hilbench report: the run did not finish; {args.run_dir / 'record.json'} was "
            "rebuilt from its journal and item files (items without one: not run)",
            file=sys.stderr,
        )
    print(path)
    return 0
