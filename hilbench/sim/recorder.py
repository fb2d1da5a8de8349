"""The recorder: one row per log period, columns named by what they are.

Columns are grown by doubling preallocated arrays, so a run's logging cost is linear in its
length (repeated concatenation would make it quadratic). A column that first appears mid-run
(an alarm the control system raises late) is back-filled with NaN.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

_INITIAL_ROWS = 1024


class Recorder:
    def __init__(self, capacity: int = _INITIAL_ROWS) -> None:
        self._capacity = max(capacity, 16)
        self._rows = 0
        self._columns: dict[str, np.ndarray] = {}
        self._text: dict[str, list[str]] = {}

    @property
    def rows(self) -> int:
        return self._rows

    def _grow(self) -> None:
        self._capacity *= 2
        for name, col in self._columns.items():
            grown = np.full(self._capacity, np.nan)
            grown[: self._rows] = col[: self._rows]
            self._columns[name] = grown

    def _column(self, name: str) -> np.ndarray:
        col = self._columns.get(name)
        if col is None:
            col = np.full(self._capacity, np.nan)
            self._columns[name] = col
        return col

    def record(self, values: Mapping[str, float], text: Mapping[str, str] | None = None) -> None:
        """Append one row. Numeric values go to float columns, `text` to string columns."""
        if self._rows == self._capacity:
            self._grow()
        i = self._rows
        for name, value in values.items():
            self._column(name)[i] = value
        if text:
            for name, s in text.items():
                col = self._text.setdefault(name, [""] * i)
                col.extend([""] * (i - len(col)))
                col.append(s)
        self._rows += 1

    def last(self) -> dict[str, float]:
        """The latest row as a dict (the values `when:` triggers see)."""
        if self._rows == 0:
            return {}
        i = self._rows - 1
        return {name: float(col[i]) for name, col in self._columns.items()}

    def frame(self) -> pd.DataFrame:
        n = self._rows
        data: dict[str, object] = {name: col[:n].copy() for name, col in self._columns.items()}
        for name, text_col in self._text.items():
            data[name] = text_col + [""] * (n - len(text_col))
        ordered = ["t", *sorted(k for k in data if k != "t")] if "t" in data else sorted(data)
        return pd.DataFrame({k: data[k] for k in ordered})
