"""The recorder: one row per log period, columns named by what they are.

A run logs a few hundred columns ten times a simulated second, nearly always with the same
keys in the same order, so a row is kept as the plain list of its values while the key
order holds, and every `block` rows (or when the keys change) the pending rows become one
2-D array in a single conversion. The cost per row is one list and one tuple comparison,
and a run's logging cost is linear in its length (repeated concatenation would make it
quadratic). A column that first appears mid-run (an alarm the control system raises late)
is back-filled with NaN, as is a column missing from some rows.

With a `LogStream` the rows go to disk every `flush_rows` rows (a few simulated seconds) and
leave memory: what the recorder holds is bounded by the flush size, whatever the duration,
and a killed item keeps its log up to the last flush (hilbench.sim.logfile). `frame()` then
writes the log's file and returns the columns asked for (`keep`), read back from it.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping

import numpy as np
import pandas as pd

from hilbench.sim.logfile import LogStream, column_order, read_columns

_INITIAL_ROWS = 1024


class Recorder:
    def __init__(
        self,
        capacity: int = _INITIAL_ROWS,
        stream: LogStream | None = None,
        flush_rows: int = 50,
        keep: Collection[str] = (),
    ) -> None:
        self._block = max(min(capacity, 256), 16)  # rows held as lists before conversion
        self._stream, self._flush_rows, self._keep = stream, max(1, flush_rows), keep
        self._rows = 0
        self._start = 0  # the first row still in memory (those before are on disk)
        self._index: dict[str, int] = {}  # column name -> position, in order first seen
        self._blocks: list[tuple[np.ndarray, np.ndarray]] = []  # (column positions, values)
        self._keys: tuple[str, ...] = ()  # the key order of the pending rows
        self._positions = np.zeros(0, dtype=np.intp)
        self._pending: list[list[float]] = []
        self._text: dict[str, list[str]] = {}  # from row _start on
        self._written_last: dict[str, float] = {}  # the last row written, for last()

    @property
    def rows(self) -> int:
        return self._rows

    @property
    def buffered_rows(self) -> int:
        """Rows held in memory (not yet on disk): at most flush_rows with a stream."""
        return self._rows - self._start

    def _flush(self) -> None:
        if self._pending:
            values = np.array(self._pending, dtype=float).reshape(len(self._pending), -1)
            self._blocks.append((self._positions, values))
            self._pending = []

    def _start_keys(self, keys: tuple[str, ...]) -> None:
        self._flush()
        for name in keys:
            self._index.setdefault(name, len(self._index))
        self._keys = keys
        self._positions = np.array([self._index[k] for k in keys], dtype=np.intp)

    def record(self, values: Mapping[str, float], text: Mapping[str, str] | None = None) -> None:
        """Append one row. Numeric values go to float columns, `text` to string columns."""
        keys = tuple(values)
        if keys != self._keys:
            self._start_keys(keys)
        self._pending.append(list(values.values()))
        if len(self._pending) >= self._block:
            self._flush()
        if text:
            i = self._rows - self._start
            for name, s in text.items():
                col = self._text.setdefault(name, [""] * i)
                col.extend([""] * (i - len(col)))
                col.append(s)
        self._rows += 1
        if self._stream is not None and self.buffered_rows >= self._flush_rows:
            self._write()

    def last(self) -> dict[str, float]:
        """The latest row as a dict (the values `when:` triggers see)."""
        if self._rows == 0:
            return {}
        if self.buffered_rows == 0:
            return dict(self._written_last)
        row = dict.fromkeys(self._index, np.nan)
        if self._pending:
            latest: list[float] = self._pending[-1]
            row.update(zip(self._keys, latest, strict=True))
        else:
            positions, values = self._blocks[-1]
            names = list(self._index)
            row.update((names[j], v) for j, v in zip(positions, values[-1], strict=True))
        return {name: float(v) for name, v in row.items()}

    def _matrix(self) -> np.ndarray:
        """The rows in memory as one (rows x columns) array, NaN where a row had no value."""
        self._flush()
        out = np.full((self.buffered_rows, len(self._index)), np.nan)
        start = 0
        for positions, values in self._blocks:
            out[start : start + len(values), positions] = values
            start += len(values)
        return out

    def _text_columns(self) -> dict[str, list[str]]:
        n = self.buffered_rows
        return {name: col + [""] * (n - len(col)) for name, col in self._text.items()}

    def _write(self) -> None:
        """The rows in memory to the stream, and out of memory."""
        assert self._stream is not None
        matrix = self._matrix()
        self._stream.write(list(self._index), matrix, self._text_columns())
        self._written_last = dict(zip(self._index, matrix[-1].tolist(), strict=True))
        self._blocks = []
        self._text = {name: [] for name in self._text}
        self._start = self._rows

    def finish(self) -> None:
        """With a stream: every row to disk, and the log's Parquet file written."""
        if self._stream is not None:
            if self.buffered_rows:
                self._write()
            self._stream.finish()

    def close(self) -> None:
        """With a stream: every row to disk as a partial log, without the Parquet file (the
        process is going down: what is on disk must be complete and readable)."""
        if self._stream is not None and not self._stream.finished:
            if self.buffered_rows:
                self._write()
            self._stream.close()

    def frame(self) -> pd.DataFrame:
        """The log: every row and column; with a stream, its file is written and the frame
        holds `t` and the `keep` columns (all columns if one of them is not in the log)."""
        if self._stream is not None:
            self.finish()
            return read_columns(self._stream.final, self._keep)
        matrix = self._matrix()
        data: dict[str, object] = {name: matrix[:, j].copy() for name, j in self._index.items()}
        for name, text_col in self._text_columns().items():
            data[name] = text_col
        return pd.DataFrame({k: data[k] for k in column_order(data)})
