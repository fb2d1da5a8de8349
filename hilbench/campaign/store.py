"""The results store of a campaign directory.

    manifest.json        the campaign: id, title, parameters and units, the search, the
                         criteria and their column names (what the report reads)
    rows.jsonl           append-only, one JSON row per finished sample, written the moment
                         it finishes: the durable record a resumed campaign starts from
                         (a line cut short by a kill is ignored, and that sample re-run)
    samples/part-0.parquet  the rows as a Parquet dataset (written at the end of a run and
                         every minute during it), queryable with DuckDB
    limits.parquet       one row per search point: the limit found, the first failing value
    logs/<key>.parquet   full logs of the failed samples and of the N worst per criterion,
                         zstd, float32 but `t` (hilbench.campaign.worker.LOG_PRECISION)
    report.html          the campaign report (hilbench.campaign.report)

Columns of a row: key (the sample's content address), case_id, point, group (the search,
or null), p_<parameter> for each parameter, status, reason, seed, sim_time, wall_time (s),
attempts (starts of the sample; > 1: its worker was lost and it was retried), lost (why),
c_<criterion>_measured / _limit / _verdict / _margin (margin: how far inside the limit, in
the criterion's unit, negative outside), a_<alarm>_first (s, first time raised), log_file.
"""

from __future__ import annotations

import bisect
import contextlib
import fcntl
import json
import os
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from hilbench.runner.results import write_atomically

ROWS = "rows.jsonl"
MANIFEST = "manifest.json"
SAMPLES = "samples"
LIMITS = "limits.parquet"
LOGS = "logs"
MAX_ROW_BYTES = 1_000_000


class InUse(Exception):  # noqa: N818 (a state of the folder, as users see it)
    pass


class Store:
    def __init__(
        self,
        out: Path,
        criteria: dict[str, str],
        keep_failures: bool,
        worst: int,
        max_failures: int = 200,
    ):
        self.out = out
        self.criteria = criteria  # name -> column slug
        self.keep_failures = keep_failures
        self.max_failures = max_failures  # failed samples' logs kept at most (the first ones)
        self.worst = worst
        (out / LOGS).mkdir(parents=True, exist_ok=True)
        self._lock = (out / ".lock").open("a")
        try:  # one coordinator per directory: two would both append the same samples
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            raise InUse(f"{out}: another `hilbench campaign` is writing here") from None
        self.rows: dict[str, dict[str, Any]] = {}
        self._worst: dict[str, list[tuple[float, str]]] = {s: [] for s in criteria.values()}
        self._load()
        self._file = (out / ROWS).open("a", encoding="utf-8")

    def _load(self) -> None:
        path = self.out / ROWS
        if not path.is_file():
            return
        with path.open("rb") as f:
            lines = f.read().split(b"\n")
        lines.pop()  # after the last newline: empty, or a row cut short (its sample runs again)
        good = 0
        for raw in lines:
            if not raw.strip():
                good += len(raw) + 1
                continue
            if len(raw) > MAX_ROW_BYTES:
                break
            try:
                row = json.loads(raw)
            except json.JSONDecodeError:
                break  # a line cut short by a kill: the sample runs again
            if isinstance(row, dict) and "key" in row:
                self.rows.setdefault(row["key"], row)
                self._rank(row)
            good += len(raw) + 1
        with path.open("r+b") as f:  # the cut line goes, so the next row starts clean
            f.truncate(good)

    def _rank(self, row: dict[str, Any]) -> set[str]:
        """Enter the row among each criterion's worst; the keys no longer wanted."""
        evicted: set[str] = set()
        for s, ranked in self._worst.items():
            m = row.get(f"c_{s}_margin")
            if m is None or self.worst == 0:
                continue
            bisect.insort(ranked, (float(m), row["key"]))
            if len(ranked) > self.worst:
                evicted.add(ranked.pop()[1])
        return {k for k in evicted if not self._wanted(k)}

    def _wanted(self, key: str) -> bool:
        row = self.rows.get(key)
        if row is not None and self.keep_failures and row.get("status") != "passed":
            if (self.out / LOGS / f"{key}.parquet").is_file():
                return True
            kept = sum(1 for _ in (self.out / LOGS).glob("*.parquet"))
            if kept < self.max_failures + self.worst * len(self._worst):
                return True
        return any(key == k for ranked in self._worst.values() for _, k in ranked)

    def has(self, key: str) -> bool:
        return key in self.rows

    def add(self, row: dict[str, Any], log: bytes) -> None:
        """A finished sample: its log kept if it failed or is among the worst, then its row
        (the log first: a row on disk always has its log if it should)."""
        key = row["key"]
        if key in self.rows:
            return
        self.rows[key] = row
        evicted = self._rank(row)
        if log and self._wanted(key):
            path = self.out / LOGS / f"{key}.parquet"
            tmp = path.with_suffix(".tmp")
            tmp.write_bytes(log)
            tmp.rename(path)
        for gone in evicted - {key}:
            with contextlib.suppress(FileNotFoundError):
                (self.out / LOGS / f"{gone}.parquet").unlink()
        self._file.write(json.dumps(row, sort_keys=True, default=str) + "\n")
        self._file.flush()

    def close(self) -> None:
        self._file.close()
        self._lock.close()

    def write_samples(self, keys: list[str], parameters: list[str]) -> Path:
        """The rows of these samples (in this order) as the Parquet dataset."""
        rows = [self.rows[k] for k in keys if k in self.rows]
        table = rows_table(rows, parameters, self.out)
        folder = self.out / SAMPLES
        folder.mkdir(exist_ok=True)
        path = folder / "part-0.parquet"
        tmp = folder / ".part-0.parquet.tmp"
        pq.write_table(table, tmp, compression="zstd")
        os.replace(tmp, path)
        return path

    def write_limits(self, results: list[dict[str, Any]]) -> Path | None:
        if not results:
            return None
        path = self.out / LIMITS
        tmp = self.out / ".limits.parquet.tmp"
        frame = pd.DataFrame(results)
        for c in frame.columns:
            values = [r.get(c) for r in results]
            if c.startswith("p_") and not all(
                isinstance(v, int | float) and not isinstance(v, bool) for v in values
            ):
                frame[c] = [_text(v) for v in values]
        pq.write_table(pa.Table.from_pandas(frame, preserve_index=False), tmp)
        os.replace(tmp, path)
        return path


def _text(v: Any) -> str:
    from hilbench.campaign.space import label

    return label(v)


def rows_table(rows: list[dict[str, Any]], parameters: list[str], out: Path) -> pa.Table:
    """Rows as an Arrow table with stable types: a parameter column is float64 when every
    value is a number, else text (null is 'none'); `lost` is text; log_file is the kept
    log's path relative to the campaign directory, or null."""
    frame = pd.DataFrame(rows)
    for name in parameters:
        col = f"p_{name}"
        if col not in frame:
            frame[col] = None
        values = [r.get(col) for r in rows]  # as set: pandas would make None a NaN
        numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
        frame[col] = [float(v or 0) if numeric else _text(v) for v in values]
    if "lost" in frame:
        frame["lost"] = ["; ".join(v) if isinstance(v, list) else str(v or "") for v in frame.lost]
    if "key" in frame:
        frame["log_file"] = [
            f"{LOGS}/{k}.parquet" if (out / LOGS / f"{k}.parquet").is_file() else None
            for k in frame.key
        ]
    for c in frame.columns:
        if c.endswith(("_measured", "_limit", "_margin", "_first")):
            frame[c] = pd.to_numeric(frame[c], errors="coerce").astype("float64")
    return pa.Table.from_pandas(frame, preserve_index=False)


def write_manifest(out: Path, manifest: dict[str, Any]) -> None:
    write_atomically(out / MANIFEST, json.dumps(manifest, indent=2, sort_keys=True) + "\n")


def read_manifest(out: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    return data


def query(out: Path, sql: str) -> pd.DataFrame:
    """Ad hoc SQL over the campaign's results: the views `samples` (one row per sample) and
    `limits` (one row per search point)."""
    import duckdb

    con = duckdb.connect(":memory:")
    try:
        part = (out / SAMPLES).as_posix()
        source = f"read_parquet('{_sql_text(part)}/*.parquet')"
        con.execute(f"CREATE VIEW samples AS SELECT * FROM {source}")
        if (out / LIMITS).is_file():
            limits = (out / LIMITS).as_posix()
            con.execute(f"CREATE VIEW limits AS SELECT * FROM read_parquet('{_sql_text(limits)}')")
        return con.execute(sql).df()
    finally:
        con.close()


def _sql_text(s: str) -> str:
    return s.replace("'", "''")
