"""An item's log on disk while it runs, and the Parquet file it becomes at the end.

A Parquet file is readable only once its footer is written, at close, so a process killed
mid-run would leave nothing. While the item runs, the recorder therefore appends its rows a
few simulated seconds at a time to Arrow IPC *stream* files in `logs/<item>.partial/`,
flushed after every batch: a stream is readable batch by batch up to wherever it was cut.
A stream has one schema, so a new part starts when new columns appear (an alarm raised
late); the parts are read in order and missing cells filled as the recorder fills them
(NaN, or "" for text).

When the item ends, the parts become `logs/<item>.parquet`, row group by row group, through
the same pandas-to-Arrow conversion `DataFrame.to_parquet` makes: the frame read back is the
one the in-memory recorder gives, column by column and value by value. The file is written
under a temporary name and renamed into place, and only then are the parts removed, so at
every instant one of the two is a readable log.
"""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Collection, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

PARTIAL_SUFFIX = ".partial"  # logs/<item>.partial/: the streamed parts of an unfinished log
FLUSH_SECONDS = 5.0  # simulated s between flushes: what a killed item can lose at most
ROW_GROUP_ROWS = 16_384  # rows per Parquet row group: ~37 MB of 286 float columns in memory
_IPC_OPTIONS = pa.ipc.IpcWriteOptions(compression="zstd")
_VALUES = "values"  # a part's first field: the numeric columns, one fixed-size list per row
_NUMERIC_KEY = "hilbench.numeric"  # schema metadata: their names, as a JSON list
_READ_ERRORS = (pa.ArrowException, OSError, ValueError)  # a part cut short, or damaged


def partial_path(final: Path) -> Path:
    """Where the parts of the log that becomes `final` (logs/<item>.parquet) are streamed."""
    return final.with_suffix(PARTIAL_SUFFIX)


def flush_rows(log_period: float) -> int:
    """Rows per flush: FLUSH_SECONDS of log, at least one row, at most ~2.4 MB of them."""
    return min(max(1, round(FLUSH_SECONDS / log_period)), 1024)


def column_order(names: Collection[str]) -> list[str]:
    """The log's column order: `t` first, then the rest by name (as the recorder's frame)."""
    return ["t", *sorted(n for n in names if n != "t")] if "t" in names else sorted(names)


class LogStream:
    """Appends an item's rows to its parts; `finish` turns them into the Parquet file."""

    def __init__(self, final: Path) -> None:
        self.final = final
        self.partial = partial_path(final)
        shutil.rmtree(self.partial, ignore_errors=True)  # a previous run's, in a reused dir
        final.unlink(missing_ok=True)
        self.partial.mkdir(parents=True)
        self._parts = 0
        self._names: tuple[tuple[str, ...], tuple[str, ...]] | None = None
        self._file: pa.NativeFile | None = None
        self._writer: pa.ipc.RecordBatchStreamWriter | None = None
        self._schema = pa.schema([])
        self.finished = False

    def write(
        self, numeric: Sequence[str], values: np.ndarray, text: Mapping[str, list[str]]
    ) -> None:
        """One batch: `values` (rows x numeric columns, float64) and one string per row of
        each text column. Written through to the operating system before returning."""
        names = (tuple(numeric), tuple(text))
        if names != self._names:
            self._next_part(names)
        assert self._writer is not None and self._file is not None
        # the numeric columns travel as one fixed-size list per row: one buffer, one
        # compression per batch instead of one per column
        flat = pa.array(np.ascontiguousarray(values, dtype=np.float64).ravel())
        arrays = [pa.FixedSizeListArray.from_arrays(flat, len(numeric))]
        arrays += [pa.array(column, pa.string()) for column in text.values()]
        self._writer.write_batch(pa.record_batch(arrays, schema=self._schema))
        self._file.flush()

    def _next_part(self, names: tuple[tuple[str, ...], tuple[str, ...]]) -> None:
        self.close()
        self._parts += 1
        numeric, text = names
        self._schema = pa.schema(
            [pa.field(_VALUES, pa.list_(pa.float64(), len(numeric)))]
            + [pa.field(n, pa.string()) for n in text],
            metadata={_NUMERIC_KEY: json.dumps(numeric)},
        )
        self._file = pa.OSFile(str(self.partial / f"part-{self._parts:05d}.arrows"), "wb")
        self._writer = pa.ipc.new_stream(self._file, self._schema, options=_IPC_OPTIONS)
        self._file.flush()
        self._names = names

    def close(self) -> None:
        """End the current part (the rows so far stay readable as a partial log)."""
        if self._writer is not None and self._file is not None:
            self._writer.close()
            self._file.close()
        self._writer = self._file = None
        self._names = None  # a later write starts a new part

    def finish(self) -> None:
        """The parts as the item's Parquet file; the parts are removed. Idempotent."""
        if self.finished:
            return
        self.close()
        write_parquet(self.partial, self.final)
        shutil.rmtree(self.partial, ignore_errors=True)
        self.finished = True


@dataclass(frozen=True)
class _Batch:
    rows: int
    numeric: tuple[str, ...]
    values: np.ndarray  # rows x len(numeric)
    text: dict[str, list[str]]


def _parts(partial: Path) -> list[Path]:
    # a link could point anywhere on the machine: only plain files are the log's parts
    return [p for p in sorted(partial.glob("part-*.arrows")) if p.is_file() and not p.is_symlink()]


def _numeric_names(schema: pa.Schema) -> tuple[str, ...]:
    """The names of a part's numeric columns; ValueError unless the part is laid out as
    LogStream writes it (a run directory is untrusted input like any other file)."""
    names = json.loads((schema.metadata or {}).get(_NUMERIC_KEY.encode(), b"null"))
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise ValueError("the part's numeric column names are damaged")
    values = pa.list_(pa.float64(), len(names))
    if len(schema) == 0 or schema.field(0).type != values:
        raise ValueError("the part's numeric values are not laid out as written")
    if not all(f.type == pa.string() for f in list(schema)[1:]):
        raise ValueError("the part's text columns are not text")
    return tuple(names)


def _batches(part: Path) -> Iterator[_Batch]:
    """The complete batches of one part, in order; a part cut short ends where it was cut."""
    try:
        with pa.OSFile(str(part)) as f, pa.ipc.open_stream(f) as reader:
            numeric = _numeric_names(reader.schema)
            while True:
                try:
                    batch = reader.read_next_batch()
                except StopIteration:
                    return
                flat = batch.column(0).flatten().to_numpy(zero_copy_only=False)
                values = flat.reshape(batch.num_rows, len(numeric))
                text = {
                    fld.name: batch.column(i).to_pylist()
                    for i, fld in enumerate(batch.schema)
                    if i > 0
                }
                yield _Batch(batch.num_rows, numeric, values, text)
    except _READ_ERRORS:
        return


def _kinds(partial: Path) -> tuple[list[str], set[str]]:
    """Every column of the parts (in log order), and which of them are text."""
    names: set[str] = set()
    text: set[str] = set()
    for part in _parts(partial):
        try:
            with pa.OSFile(str(part)) as f, pa.ipc.open_stream(f) as reader:
                names.update(_numeric_names(reader.schema))
                text.update(reader.schema.names[1:])
        except _READ_ERRORS:
            continue
    return column_order(names | text), text


def partial_columns(partial: Path) -> tuple[str, ...]:
    """The column names of a partial log, in log order."""
    return tuple(_kinds(partial)[0])


def _frame(batches: list[_Batch], columns: list[str], text: set[str]) -> pd.DataFrame:
    """Batches as one frame with the recorder's fill and dtypes: float64 columns (NaN where a
    batch lacks the column) and text columns built from lists of str ("" where lacking)."""
    numeric = {name: j for j, name in enumerate(c for c in columns if c not in text)}
    matrix = np.full((sum(b.rows for b in batches), len(numeric)), np.nan)
    row = 0
    for b in batches:
        pairs = [(i, numeric[n]) for i, n in enumerate(b.numeric) if n in numeric]
        if pairs:
            matrix[row : row + b.rows, [j for _, j in pairs]] = b.values[:, [i for i, _ in pairs]]
        row += b.rows
    data: dict[str, object] = {}
    for name in columns:
        if name in text:  # as in Recorder.frame, a text column wins over a numeric namesake
            data[name] = [s for b in batches for s in b.text.get(name, [""] * b.rows)]
        else:
            data[name] = matrix[:, numeric[name]]
    return pd.DataFrame(data)


def _groups(partial: Path, rows: int) -> Iterator[list[_Batch]]:
    group: list[_Batch] = []
    n = 0
    for part in _parts(partial):
        for batch in _batches(part):
            group.append(batch)
            n += batch.rows
            if n >= rows:
                yield group
                group, n = [], 0
    if group:
        yield group


def write_parquet(partial: Path, final: Path) -> None:
    """The parts in `partial` as one Parquet file at `final`, a row group at a time."""
    columns, text = _kinds(partial)
    temporary = final.with_name(final.name + ".tmp")
    writer: pq.ParquetWriter | None = None
    try:
        for group in _groups(partial, ROW_GROUP_ROWS):
            frame = _frame(group, columns, text)
            if writer is None:
                table = pa.Table.from_pandas(frame, preserve_index=False)
                writer = pq.ParquetWriter(str(temporary), table.schema, compression="snappy")
            else:
                table = pa.Table.from_pandas(frame, schema=writer.schema, preserve_index=False)
            writer.write_table(table)
            del frame, table
        if writer is None:  # no rows: the empty frame, as the recorder gives it
            pd.DataFrame().to_parquet(temporary, index=False)
    finally:
        if writer is not None:
            writer.close()
        pa.default_memory_pool().release_unused()  # the row groups' buffers, to the system
    os.replace(temporary, final)


def read_partial(partial: Path, columns: Collection[str] | None = None) -> pd.DataFrame:
    """A partial log (its complete batches): all columns in log order, or the wanted ones
    that exist in the order asked (as pandas.read_parquet gives them)."""
    names, text = _kinds(partial)
    if columns is not None:
        known = set(names)
        names = [n for n in dict.fromkeys(columns) if n in known]
    frames = [_frame(group, names, text) for group in _groups(partial, ROW_GROUP_ROWS)]
    return pd.concat(frames, ignore_index=True) if frames else _frame([], names, text)


def read_columns(final: Path, columns: Collection[str]) -> pd.DataFrame:
    """`t` and the wanted columns of a finished log; every column if one wanted is absent
    (the frame then names every column, so an unknown signal's 'did you mean' is right)."""
    names = pq.read_schema(final).names
    if any(c not in names for c in columns):
        return pd.read_parquet(final)
    wanted = [n for n in column_order(names) if n in columns or n == "t"]
    return pd.read_parquet(final, columns=wanted)


def find_log(run_dir: Path, rel: str) -> str | None:
    """The item's log relative to the run directory: `rel` (logs/<item>.parquet) once the
    item finished, else its partial log (an item that was killed), else None."""
    final = run_dir / rel
    if final.is_file():
        return rel
    partial = partial_path(final)
    if partial.is_dir() and _parts(partial):
        return str(Path(rel).with_suffix(PARTIAL_SUFFIX))
    return None
