"""One sample, run where the worker is: the runner's own in-process execution of one item
(hilbench.runner.execute.simulate, then judge), in a scratch folder that is removed after.

What comes back is plain data: the result row and the sample's log, compacted (float32 and
zstd, below) so that the campaign can keep it if the sample fails or is among the worst.
"""

from __future__ import annotations

import io
import os
import re
import tempfile
import time
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from hilbench.runner.record import CriterionResult, ItemRecord

# The kept logs' precision, stated in each file's schema metadata: `t` stays float64 (a
# sum of many small steps); every other float column is float32, whose 24-bit mantissa
# keeps a relative 6e-8: 0.006 mm at 100 m, 6e-8 rad of heading, far below any sensor's
# noise or any criterion's tolerance. Integers, booleans and text are kept as they are.
LOG_PRECISION = (
    "t: float64 s; other floating-point columns float32 (relative precision 6e-8, "
    "0.006 mm at 100 m); integer, boolean and text columns unchanged"
)
PRECISION_KEY = b"hilbench.precision"


def slug(name: str) -> str:
    """A criterion's or alarm's name as part of a column name: lower case, words joined by _."""
    return re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")[:48] or "criterion"


def margin(c: CriterionResult) -> float | None:
    """How far inside its limit a criterion's measured value is, in the criterion's unit:
    negative outside. The smallest margin is the worst sample for that criterion."""
    if c.measured is None or c.limit is None:
        return None
    if c.sense in ("<", "<="):
        return float(c.limit - c.measured)
    if c.sense in (">", ">="):
        return float(c.measured - c.limit)
    return None


def compact_log(path: Path) -> bytes:
    """The log as Parquet bytes: float32 but `t`, zstd, the precision in the metadata."""
    table = pq.read_table(path)
    fields = []
    for f in table.schema:
        if f.name != "t" and pa.types.is_floating(f.type):
            fields.append(pa.field(f.name, pa.float32()))
        else:
            fields.append(f)
    schema = pa.schema(fields, metadata={PRECISION_KEY: LOG_PRECISION.encode()})
    table = table.cast(schema)
    sink = io.BytesIO()
    pq.write_table(table, sink, compression="zstd", compression_level=9)
    return sink.getvalue()


def row_of(record: ItemRecord, criteria: dict[str, str]) -> dict[str, Any]:
    """The result row of a judged sample: status, each criterion's measured value, limit,
    verdict and margin, each alarm's first time (columns c_<slug>_*, a_<slug>_first)."""
    row: dict[str, Any] = {
        "status": record.status,
        "reason": record.reason[:2000],
        "seed": record.seed,
        "sim_time": record.sim_time,
        "wall_time": record.wall_time,
    }
    by_name = {c.name: c for c in record.criteria}
    for name, s in criteria.items():
        c = by_name.get(name)
        row[f"c_{s}_measured"] = None if c is None else c.measured
        row[f"c_{s}_limit"] = None if c is None else c.limit
        row[f"c_{s}_verdict"] = None if c is None else c.verdict
        row[f"c_{s}_margin"] = None if c is None else margin(c)
    for a in record.alarms:
        row[f"a_{slug(a.name)}_first"] = a.raised
    return row


def run_sample(payload: dict[str, Any], scratch: str | None = None) -> dict[str, Any]:
    """Simulate and judge one sample; the result row and the compacted log's bytes."""
    from hilbench.campaign.space import case_of
    from hilbench.runner import execute

    _note_start(payload["key"])
    wall0 = time.perf_counter()
    case = case_of(payload)
    criteria = {c.name: slug(c.name) for c in case.criteria}
    with tempfile.TemporaryDirectory(prefix="hilbench-sample-", dir=scratch) as tmp:
        run_dir = Path(tmp)
        outcome = execute.simulate(case, run_dir=run_dir, seed=None, timeout=payload["timeout"])
        record = execute.judge(case, outcome)
        log = b""
        if record.log_file and (run_dir / record.log_file).is_file():
            log = compact_log(run_dir / record.log_file)
    row = row_of(record, criteria)
    row["wall_time"] = time.perf_counter() - wall0
    return {"key": payload["key"], "row": row, "log": log, "pid": os.getpid()}


def _note_start(key: str) -> None:
    """On a Dask worker, tell the scheduler this sample started here: a sample started
    twice was retried after its worker was lost (hilbench.campaign.executors)."""
    try:
        from distributed import get_worker

        worker = get_worker()
    except (ImportError, ValueError):
        return
    worker.log_event(f"hilbench-start-{key}", {"key": key, "worker": worker.address})
