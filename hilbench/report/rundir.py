"""Reading a run directory (layout in hilbench.runner.record): the record and the logs.

A run directory is untrusted input like any other file: the record is size-bounded and
validated, a log path must stay inside the run directory, and a missing or unreadable log
is reported as a note rather than stopping the report.

A run that never finished (killed, or the machine went down) has a journal and the item
files of the items that finished, but no record.json: the record is rebuilt from them,
every item the journal lists as collected and has no item file being `not_run`.
"""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
from pydantic import ValidationError

from hilbench.runner import journal, results
from hilbench.runner.record import ItemRecord, RunRecord
from hilbench.sim.logfile import PARTIAL_SUFFIX, partial_columns, partial_path, read_partial
from hilbench.yamlload import InputError, Problem, format_loc

MAX_RECORD_BYTES = 50_000_000
RECORD_FILE = "record.json"


def load_record(run_dir: Path) -> RunRecord:
    """The run's record.json, validated; InputError naming the file and field otherwise."""
    run_dir = Path(run_dir)
    path = run_dir / RECORD_FILE
    if not run_dir.is_dir():
        raise InputError([Problem(str(run_dir), None, "", "not a directory (no such run)")])
    if not path.is_file() and needs_rebuild(run_dir):
        rebuild_record(run_dir)
    if not path.is_file():
        raise InputError(
            [Problem(str(path), None, "", "missing: this is not a hilbench run directory")]
        )
    try:
        if path.stat().st_size > MAX_RECORD_BYTES:
            raise InputError([Problem(str(path), None, "", f"larger than {MAX_RECORD_BYTES} B")])
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError([Problem(str(path), None, "", f"cannot read: {exc.strerror}")]) from None
    except UnicodeDecodeError:
        raise InputError([Problem(str(path), None, "", "not UTF-8 text")]) from None
    try:
        return RunRecord.model_validate_json(text)
    except ValidationError as exc:
        problems = [
            Problem(str(path), None, format_loc(e["loc"]), _message(e["type"], e["msg"]))
            for e in exc.errors(include_url=False)
        ]
        raise InputError(problems) from None


def needs_rebuild(run_dir: Path) -> bool:
    """A run that started (it has a journal) and never wrote its record."""
    run_dir = Path(run_dir)
    return not (run_dir / RECORD_FILE).is_file() and (run_dir / journal.JOURNAL_FILE).is_file()


def rebuild_record(run_dir: Path) -> Path:
    """record.json from the journal and the item files (written atomically, like the run's)."""
    run_dir = Path(run_dir)
    j = journal.read(run_dir)
    started = (
        dt.datetime.fromtimestamp(j.first_time, dt.UTC).isoformat(timespec="seconds")
        if j.first_time is not None
        else ""
    )
    items = results.collected_items(run_dir, "the run did not finish")
    return results.write_run_record(run_dir, items, started=started)


def _message(kind: str, msg: str) -> str:
    if kind == "json_invalid":
        return f"not valid JSON ({msg})"
    return "required field missing" if kind == "missing" else msg


@dataclass(frozen=True)
class ItemLog:
    """Lazy access to one item's log: the column names first, data on demand. `partial`:
    the streamed parts of an item that never finished (hilbench.sim.logfile)."""

    path: Path
    columns: tuple[str, ...]
    partial: bool = False

    def read(self, columns: list[str]) -> pd.DataFrame:
        """The `t` column and the wanted columns that exist, sorted by time."""
        wanted = ["t", *[c for c in dict.fromkeys(columns) if c in self.columns and c != "t"]]
        if self.partial:
            frame = read_partial(self.path, wanted)
        else:
            # mapped, not read into Arrow's allocator, which keeps what it frees: an
            # 8-hour log's figures peaked at 0.8 GB read, 0.6 GB mapped
            frame = pd.read_parquet(self.path, columns=wanted, memory_map=True)
        if not frame["t"].is_monotonic_increasing:
            frame = frame.sort_values("t", kind="stable")
        return frame.reset_index(drop=True)


def open_log(run_dir: Path, item: ItemRecord) -> ItemLog | str:
    """The item's log, or a sentence saying why there is none (shown in the report)."""
    rel = item.log_file or f"logs/{item.id}.parquet"
    root = Path(run_dir).resolve()
    path = (root / rel).resolve()
    if not path.is_relative_to(root):
        return f"log path {rel!r} points outside the run directory; not read"
    partial = path if path.suffix == PARTIAL_SUFFIX else partial_path(path)
    if not path.is_file() and partial.is_dir():  # the item never finished: what it streamed
        names = partial_columns(partial)
        if "t" not in names:
            return f"partial log {rel} holds no complete rows"
        return ItemLog(partial, names, partial=True)
    if not path.is_file():
        return "no log recorded" if item.log_file is None else f"log file {rel} is missing"
    try:
        names = tuple(pq.read_schema(path).names)
    except Exception as exc:  # pyarrow raises several types for a damaged file
        return f"log file {rel} is unreadable ({type(exc).__name__})"
    if "t" not in names:
        return f"log file {rel} has no time column 't'"
    return ItemLog(path, names)
