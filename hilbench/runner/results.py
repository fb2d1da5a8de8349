"""Writing a run directory (see record.py) and the console summary."""

from __future__ import annotations

import datetime as dt
import os
import platform
import re
import shutil
import sys
import tempfile
import textwrap
from importlib import metadata
from pathlib import Path

from pydantic import ValidationError

from hilbench import __version__
from hilbench.printable import visible
from hilbench.runner import journal
from hilbench.runner.console import item_sort_key, shorten_words
from hilbench.runner.record import CriterionResult, ItemRecord, RunRecord
from hilbench.runner.seeds import split_seeded_id

_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


def safe_name(item_id: str) -> str:
    """A file name for an item id such as `fmea-thruster-loss[thruster=1]`."""
    return _UNSAFE.sub("_", item_id).strip("_") or "item"


def now_utc() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def default_run_dir(root: Path = Path("reports")) -> Path:
    """reports/run-<UTC time>, with a suffix when a run of the same second holds it."""
    stamp = dt.datetime.now(dt.UTC).strftime("%Y%m%dT%H%M%SZ")
    path, n = root / f"run-{stamp}", 1
    while path.exists():
        n += 1
        path = root / f"run-{stamp}-{n}"
    return path


def write_atomically(path: Path, text: str) -> None:
    """A reader (or a kill) sees the old file or the new one, never half of one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(tmp, 0o644)  # mkstemp's 0600 would hide the evidence from its readers
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def item_path(run_dir: Path, item_id: str) -> Path:
    return run_dir / "items" / f"{safe_name(item_id)}.json"


def save_item(run_dir: Path, record: ItemRecord) -> Path:
    """Each item's record on its own, as soon as it is known: a killed run keeps it."""
    path = item_path(run_dir, record.id)
    write_atomically(path, record.model_dump_json(indent=2))
    return path


def load_item(path: Path) -> ItemRecord | None:
    """An item file, or None if it is missing, too big or not a valid record."""
    try:
        if path.stat().st_size > MAX_ITEM_BYTES:
            return None
        return ItemRecord.model_validate_json(path.read_bytes())
    except (OSError, ValidationError):
        return None


MAX_ITEM_BYTES = 20_000_000
RUN_FILES = ("record.json", journal.JOURNAL_FILE, "index.html")
RUN_FOLDERS = ("items", "logs")


class RunDirInUse(Exception):  # noqa: N818 (a state of the folder, named as users see it)
    pass


def holds_a_run(run_dir: Path) -> bool:
    return any((run_dir / n).exists() for n in (*RUN_FILES, *RUN_FOLDERS))


def claim_run_dir(run_dir: Path, overwrite: bool) -> None:
    """Refuse a folder that holds a run (its items would mix into this one), or clear the
    run's own files from it with `overwrite`; other files in the folder are left alone."""
    if not holds_a_run(run_dir):
        return
    if not overwrite:
        raise RunDirInUse(
            f"{run_dir}: already holds a run (record.json, journal or items); choose another "
            "--out, or give --overwrite to replace that run"
        )
    for name in RUN_FILES:
        (run_dir / name).unlink(missing_ok=True)
    for name in RUN_FOLDERS:
        shutil.rmtree(run_dir / name, ignore_errors=True)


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
    from hilbench.runner import provenance, seeds

    run_dir.mkdir(parents=True, exist_ok=True)
    systems = sorted({str(i.setup.get("control_system", {}).get("name", "")) for i in items})
    program = fields.pop("program", None)
    fmea = fields.pop("fmea", None)
    phase = fields.pop("phase", None)  # hilbench run --phase: over the program file's
    record = RunRecord(
        run_id=run_dir.name,
        started=str(fields.pop("started", "")) or now_utc(),
        finished=now_utc(),
        hilbench_version=__version__,
        environment=environment(),
        system_under_test={"name": ", ".join(s for s in systems if s)},
        provenance=provenance.run_provenance(
            items, str(program) if program else None, str(fmea) if fmea else None
        ),
        substitution=provenance.run_substitution(items),
        items=sorted(items, key=lambda r: item_sort_key(r.id)),  # matrix values: 2 before 10
        **seeds.record_fields(items),  # the seed table and the statistical verdicts
    )
    if program:  # checked by `hilbench run` before anything ran
        from hilbench.runner.program import load_program

        fields.update(load_program(str(program)).record_fields(record.system_under_test["name"]))
    if phase:
        fields["phase"] = phase
    record = record.model_copy(update=fields)
    path = run_dir / "record.json"
    write_atomically(path, record.model_dump_json(indent=2))
    return path


def collected_items(run_dir: Path, interruption: str = "") -> list[ItemRecord]:
    """Every item the journal says was collected, each with a status: its item file when it
    finished, else `not_run` and why; item files the journal does not list are kept too."""
    j = journal.read(run_dir)
    records: dict[str, ItemRecord] = {}
    for path in sorted((run_dir / "items").glob("*.json")):
        rec = load_item(path)
        if rec is not None:
            records[rec.id] = rec
    for item_id, meta in j.collected.items():
        if item_id not in records:
            records[item_id] = not_run_record(meta, _not_run_reason(j, item_id, interruption))
    return sorted(records.values(), key=lambda r: r.id)


def _not_run_reason(j: journal.Journal, item_id: str, interruption: str) -> str:
    if item_id in j.started:
        return (
            "not finished: the run ended while this item was running "
            f"({interruption or 'the bench was killed or stopped'})"
        )
    return f"not run: {interruption or 'the run ended before this item started'}"


def not_run_record(meta: journal.CollectedItem, reason: str) -> ItemRecord:
    return ItemRecord(**meta.model_dump(exclude={"nodeid"}), status="not_run", reason=reason)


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
    if split_seeded_id(record.id)[1] is not None:  # a seed item: its shares are judged apart
        on_system = [c for c in on_system if c.over_seeds is None] or on_system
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
                r.status.upper().replace("_", " "),
                w.name if w else (shorten_words(r.reason, 60) if r.reason else "-"),
                f"{_fmt(w.measured)} {w.unit}".rstrip() if w else "-",
                f"{_fmt(w.limit)} {w.unit}".rstrip() if w else "-",
                f"{r.sim_time:.1f}",
                f"{r.wall_time:.2f}",
            )
        )
    shown = [[visible(cell) for cell in row] for row in rows]  # titles, reasons: escaped
    widths = [max(len(row[i]) for row in shown) for i in range(len(shown[0]))]
    lines = ["  ".join(cell.ljust(widths[i]) for i, cell in enumerate(row)) for row in shown]
    lines += reason_lines(records)
    counts: dict[str, int] = {}
    for r in records:
        counts[r.status] = counts.get(r.status, 0) + 1
    lines.append(
        ", ".join(f"{n} {status.replace('_', ' ')}" for status, n in sorted(counts.items()))
    )
    return lines


def reason_lines(records: list[ItemRecord], width: int = 100) -> list[str]:
    """The whole reason of every item that was skipped, errored or did not run, wrapped at
    words: the table above shows only its start, and the user must be able to act on it."""
    lines: list[str] = []
    for r in records:
        if r.reason and worst_criterion(r) is None:
            text = visible(" ".join(r.reason.split()))
            lines += textwrap.wrap(f"{r.id}: {text}", width, subsequent_indent="    ")
    return ["reasons:", *("  " + line for line in lines)] if lines else []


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
        values = [
            f"{k} {_fmt(v)} {c.unit}".rstrip()
            for k, v in (("measured", c.measured), ("limit", c.limit))
            if v is not None
        ]
        lines.append(f"  {c.verdict.upper()} {c.name}: {', '.join(values) or 'no value'}{at}")
        if c.detail:
            lines.append(f"    {c.detail}")
    return visible("\n".join(lines))
