"""The recorder: one row per log period, columns named by what they are.

A run logs a few hundred columns ten times a simulated second, nearly always with the same
keys in the same order, so a row is kept as the plain list of its values while the key
order holds, and every `block` rows (or when the keys change) the pending rows become one
2-D array in a single conversion. The cost per row is one list and one tuple comparison,
and a run's logging cost is linear in its length (repeated concatenation would make it
quadratic). A column that first appears mid-run (an alarm the control system raises late)
is back-filled with NaN, as is a column missing from some rows.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

_INITIAL_ROWS = 1024


class Recorder:
    def __init__(self, capacity: int = _INITIAL_ROWS) -> None:
        self._block = max(min(capacity, 256), 16)  # rows held as lists before conversion
        self._rows = 0
        self._index: dict[str, int] = {}  # column name -> position, in order first seen
        self._blocks: list[tuple[np.ndarray, np.ndarray]] = []  # (column positions, values)
        self._keys: tuple[str, ...] = ()  # the key order of the pending rows
        self._positions = np.zeros(0, dtype=np.intp)
        self._pending: list[list[float]] = []
        self._text: dict[str, list[str]] = {}

    @property
    def rows(self) -> int:
        return self._rows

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
            i = self._rows
            for name, s in text.items():
                col = self._text.setdefault(name, [""] * i)
                col.extend([""] * (i - len(col)))
                col.append(s)
        self._rows += 1

    def last(self) -> dict[str, float]:
        """The latest row as a dict (the values `when:` triggers see)."""
        if self._rows == 0:
            return {}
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
        """Every row so far as one (rows x columns) array, NaN where a row had no value."""
        self._flush()
        out = np.full((self._rows, len(self._index)), np.nan)
        start = 0
        for positions, values in self._blocks:
            out[start : start + len(values), positions] = values
            start += len(values)
        return out

    def frame(self) -> pd.DataFrame:
        n = self._rows
        matrix = self._matrix()
        data: dict[str, object] = {name: matrix[:, j].copy() for name, j in self._index.items()}
        for name, text_col in self._text.items():
            data[name] = text_col + [""] * (n - len(text_col))
        ordered = ["t", *sorted(k for k in data if k != "t")] if "t" in data else sorted(data)
        return pd.DataFrame({k: data[k] for k in ordered})
