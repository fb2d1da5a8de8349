"""Writing a run directory (see record.py) and the console summary."""

from __future__ import annotations

import datetime as dt
import platform
import re
import sys
from importlib import metadata
from pathlib import Path

from hilbench import __version__
from hilbench.runner.record import CriterionResult, ItemRecord, RunRecord

_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


def safe_name(item_id: str) -> str:
    """A file name for an item id such as `fmea-thruster-loss[thruster=1]`."""
    return _UNSAFE.sub("_", item_id).strip("_") or "item"


def now_utc() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def default_run_dir(root: Path = Path("reports")) -> Path:
    stamp = dt.datetime.now(dt.UTC).strftime("%Y%m%dT%H%M%SZ")
    return root / f"run-{stamp}"


def save_item(run_dir: Path, record: ItemRecord) -> Path:
    """Each item's record on its own, so a crashed run still leaves evidence."""
    path = run_dir / "items" / f"{safe_name(record.id)}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(record.model_dump_json(indent=2), encoding="utf-8")
    return path


def environment() -> dict[str, str]:
    env = {
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "machine": platform.machine(),
        "node": platform.node(),
    }
    for pkg in ("numpy", "scipy", "numba", "pandas", "pydantic", "pytest"):
        try:
            env[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            env[pkg] = "not installed"
    return env


def write_run_record(run_dir: Path, items: list[ItemRecord], **fields: object) -> Path:
    run_dir.mkdir(parents=True, exist_ok=True)
    systems = sorted({str(i.setup.get("control_system", {}).get("name", "")) for i in items})
    record = RunRecord(
        run_id=run_dir.name,
        started=str(fields.pop("started", "")) or now_utc(),
        finished=now_utc(),
        hilbench_version=__version__,
        environment=environment(),
        system_under_test={"name": ", ".join(s for s in systems if s)},
        items=sorted(items, key=lambda r: r.id),
    )
    program = fields.pop("program", None)
    if program:  # checked by `hilbench run` before anything ran
        from hilbench.runner.program import load_program

        fields.update(load_program(str(program)).record_fields(record.system_under_test["name"]))
    record = record.model_copy(update=fields)
    path = run_dir / "record.json"
    path.write_text(record.model_dump_json(indent=2), encoding="utf-8")
    return path


def write_report_quietly(run_dir: Path, fmea: str | None = None) -> Path | None:
    """Write index.html if the report room is available; a report problem never fails a run."""
    try:
        from hilbench.report import write_report  # type: ignore[attr-defined]
    except ImportError:
        return None
    try:
        path: Path = write_report(run_dir, fmea=Path(fmea) if fmea else None)
        return path
    except Exception as exc:  # the verdicts stand; tell the user why there is no report
        print(f"hilbench: report not written: {type(exc).__name__}: {exc}", file=sys.stderr)
        return None


def worst_criterion(record: ItemRecord) -> CriterionResult | None:
    order = {"error": 0, "fail": 1, "marginal": 2, "pass": 3}
    on_system = [c for c in record.criteria if c.kind == "system" or c.verdict != "pass"]
    if not on_system:
        return None
    return min(on_system, key=lambda c: (order[c.verdict], -_margin_used(c)))


def _margin_used(c: CriterionResult) -> float:
    if c.measured is None or c.limit is None or c.limit == 0:
        return 0.0
    return abs(c.measured / c.limit)


def _fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.4g}"


def summary_lines(records: list[ItemRecord]) -> list[str]:
    rows = [("id", "status", "worst criterion", "measured", "limit", "sim s", "wall s")]
    for r in records:
        w = worst_criterion(r)
        rows.append(
            (
                r.id,
                r.status.upper(),
                w.name if w else (r.reason[:40] if r.reason else "-"),
                f"{_fmt(w.measured)} {w.unit}".rstrip() if w else "-",
                f"{_fmt(w.limit)} {w.unit}".rstrip() if w else "-",
                f"{r.sim_time:.1f}",
                f"{r.wall_time:.2f}",
            )
        )
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(widths[i]) for i, cell in enumerate(row)) for row in rows]
    counts: dict[str, int] = {}
    for r in records:
        counts[r.status] = counts.get(r.status, 0) + 1
    lines.append(", ".join(f"{n} {status}" for status, n in sorted(counts.items())))
    return lines


def failure_text(record: ItemRecord) -> str:
    lines = [f"{record.id}: {record.title}".rstrip(": ")]
    for c in record.criteria:
        if c.verdict == "pass":
            continue
        at = (
            f" first violated at t={c.first_violation:.2f} s"
            if c.first_violation is not None
            else ""
        )
        lines.append(
            f"  {c.verdict.upper()} {c.name}: measured {_fmt(c.measured)} {c.unit}, "
            f"limit {_fmt(c.limit)} {c.unit}{at}"
        )
        if c.detail:
            lines.append(f"    {c.detail}")
    return "\n".join(lines)
