"""The log streamed to disk while an item runs: the same log as in memory, bounded memory,
and a readable log of an item that timed out or was killed."""

from __future__ import annotations

import contextlib
import io
import json
import os
import subprocess
import sys
import textwrap
import tracemalloc
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pytest

from hilbench.report.canvas import Figures
from hilbench.report.itemplots import draw_item
from hilbench.report.rundir import ItemLog, open_log
from hilbench.runner.execute import simulate
from hilbench.runner.record import ItemRecord
from hilbench.scenario import load_testcases
from hilbench.sim import logfile
from hilbench.sim.build import build_simulation
from hilbench.sim.logfile import LogStream, find_log, partial_path, read_partial
from hilbench.sim.recorder import Recorder
from tests.sim.log_stream_samples import HANG_AT, INTERRUPT_AT, KILL_AT

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = "tests.sim.log_stream_samples"


def _rows(n: int, seed: int = 5) -> list[tuple[dict[str, float], dict[str, str]]]:
    """Rows whose keys come and go, change order, appear late and include a signal that is
    sometimes a number and sometimes text (the recorder's hard cases)."""
    rng = np.random.default_rng(seed)
    names = ["truth.north", "a", "b", "c"]
    out = []
    for i in range(n):
        keys = [k for k in names if rng.random() < 0.8]
        if i % 37 == 0:
            keys.reverse()
        row = {"t": i * 0.1, **{k: float(rng.normal()) for k in keys}}
        if i >= 130:
            row["cs.alarm.late"] = float(i % 2)
        text = {"cs.mode": "dp" if i >= 20 else "idle"}
        if i % 3 == 0:
            row["cs.signal.state"] = float(i)
        elif i > 90:
            text["cs.signal.state"] = f"s{i}"
        out.append((row, text))
    return out


def _record(rec: Recorder, rows: list[tuple[dict[str, float], dict[str, str]]]) -> None:
    for row, text in rows:
        rec.record(row, text)


def test_the_streamed_log_is_the_in_memory_log_whatever_the_columns_do(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(logfile, "ROW_GROUP_ROWS", 64)  # several row groups
    memory = Recorder()
    final = tmp_path / "logs" / "x.parquet"
    streamed = Recorder(stream=LogStream(final), flush_rows=7, keep=["a", "cs.mode"])
    for row, text in _rows(300):
        memory.record(row, text)
        streamed.record(row, text)
        assert streamed.buffered_rows < 7  # written every 7 rows: memory bounded by that
        a, b = streamed.last(), memory.last()  # what when: triggers see, flushed or not
        assert list(a) == list(b)
        np.testing.assert_array_equal(list(a.values()), list(b.values()))
    kept = streamed.frame()
    expected = memory.frame()
    assert len(expected) == 300 and "cs.alarm.late" in expected and "cs.signal.state" in expected
    pd.testing.assert_frame_equal(pd.read_parquet(final), expected, check_exact=True)
    pd.testing.assert_frame_equal(kept, expected[["t", "a", "cs.mode"]], check_exact=True)
    assert not partial_path(final).exists()  # the parts are gone once the file is written


def test_a_shipped_case_streamed_is_bit_for_bit_the_in_memory_log(tmp_path: Path) -> None:
    (case,) = load_testcases(ROOT / "testcases" / "functional" / "heavy-vehicle-dp-on.yaml")
    in_memory = build_simulation(case, case.seed).simulation.run().log
    outcome = simulate(case, tmp_path, seed=None, timeout=0)
    assert outcome.status is None and outcome.log_file == "logs/heavy-vehicle-dp-on.parquet"
    written = (tmp_path / outcome.log_file).read_bytes()
    expected = io.BytesIO()
    in_memory.to_parquet(expected, index=False)  # how the log was saved before it streamed
    assert written == expected.getvalue()  # one row group: the very same bytes
    # what is judged: t and the columns the criteria read, the values of the log
    assert outcome.log is not None
    pd.testing.assert_frame_equal(outcome.log, in_memory[list(outcome.log.columns)])
    assert set(outcome.log.columns) == {"t", "truth.down", "cmd.setpoint.depth"}


def test_a_log_cut_short_reads_to_its_last_complete_batch(tmp_path: Path) -> None:
    rows = _rows(95)
    final = tmp_path / "logs" / "cut.parquet"
    rec = Recorder(stream=LogStream(final), flush_rows=10)
    _record(rec, rows)  # 90 rows on disk, 5 in memory: then the process "dies"
    (part,) = sorted(partial_path(final).glob("part-*.arrows"))
    with part.open("r+b") as f:  # and its last batch was half written
        f.truncate(part.stat().st_size - 100)
    got = read_partial(partial_path(final))
    memory = Recorder()
    _record(memory, rows[:80])
    pd.testing.assert_frame_equal(got, memory.frame(), check_exact=True)
    assert find_log(tmp_path, "logs/cut.parquet") == "logs/cut.partial"


def test_memory_does_not_grow_with_the_length_of_a_streamed_log(tmp_path: Path) -> None:
    names = [f"c{j}" for j in range(100)]
    rec = Recorder(stream=LogStream(tmp_path / "m.parquet"), flush_rows=50)
    values = np.arange(100.0)

    def feed(start: int, n: int) -> None:
        for i in range(start, start + n):
            rec.record({"t": i * 0.1, **dict(zip(names, values.tolist(), strict=True))})

    feed(0, 500)
    tracemalloc.start()
    try:
        feed(500, 500)
        first = tracemalloc.get_traced_memory()[0]
        feed(1000, 5000)  # ten times as many rows: 4 MB more if they stayed in memory
        grown = tracemalloc.get_traced_memory()[0] - first
    finally:
        tracemalloc.stop()
    assert grown < 200_000, grown
    assert rec.rows == 6000 and rec.buffered_rows == 0


CASE = """
id: {id}
vessel: minerva-kirkeby-master
initial: {{north: 0, east: 0, depth: 50, heading: 0}}
duration: 60 s
control: {{module: '{module}'}}
criteria:
  - name: depth kept
    expect: max(abs(truth.down - 50)) < 100 m
"""


def _case_file(folder: Path, item: str, module: str) -> Path:
    path = folder / f"{item}.yaml"
    path.write_text(textwrap.dedent(CASE.format(id=item, module=module)), encoding="utf-8")
    return path


def _errored(item: str, log_file: str | None) -> ItemRecord:
    return ItemRecord(id=item, title=item, status="error", reason="gone", log_file=log_file)


def test_a_timed_out_item_keeps_its_log_and_the_report_draws_it(tmp_path: Path) -> None:
    (case,) = load_testcases(_case_file(tmp_path, "hang", f"{SAMPLES}:HangAt"))
    outcome = simulate(case, tmp_path / "out", seed=None, timeout=5.0)
    assert outcome.status == "error" and "wall-clock limit" in outcome.reason
    assert outcome.log_file == "logs/hang.parquet"
    log = pd.read_parquet(tmp_path / "out" / outcome.log_file)
    # every row up to the control period that never returned (0.1 s log and control period)
    np.testing.assert_allclose(log["t"], np.arange(0.0, HANG_AT - 0.05, 0.1), atol=1e-9)
    drawn = draw_item(Figures(), tmp_path / "out", _errored("hang", outcome.log_file), True)
    assert drawn.figures and drawn.note == ""


def test_an_interrupted_item_leaves_every_row_so_far_on_disk(tmp_path: Path) -> None:
    (case,) = load_testcases(_case_file(tmp_path, "stop", f"{SAMPLES}:InterruptAt"))
    out = tmp_path / "out"
    # the bench may stop the run there, or record the item as an ERROR and go on
    with contextlib.suppress(KeyboardInterrupt):
        simulate(case, out, seed=None, timeout=0)
    rel = find_log(out, "logs/stop.parquet")
    assert rel is not None
    log = read_partial(out / rel) if rel.endswith(".partial") else pd.read_parquet(out / rel)
    # not only to the last flush (0 s of 5 s): the rows in memory were written on the way out
    np.testing.assert_allclose(log["t"], np.arange(0.0, INTERRUPT_AT - 0.05, 0.1), atol=1e-9)


def test_a_killed_run_leaves_its_log_to_the_last_flush_and_the_report_draws_it(
    tmp_path: Path,
) -> None:
    case = _case_file(tmp_path, "killed", f"{SAMPLES}:KillAt")
    out = tmp_path / "out"
    cli = "import sys; from hilbench.cli import main; sys.exit(main(sys.argv[1:]))"
    command = [sys.executable, "-c", cli, "run", str(case), "--out", str(out)]
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    }
    done = subprocess.run(
        [*command, "-p", "no:cacheprovider", "-q"], cwd=ROOT, env=env, capture_output=True
    )
    # the item's process is killed: the whole run with it, or (items isolated in child
    # processes) the item is an ERROR and the run goes on to write its record and report
    assert done.returncode in (-9, 1), done.stderr.decode()[-2000:]
    rel = find_log(out, "logs/killed.parquet")
    assert rel == "logs/killed.partial"
    if done.returncode == 1:
        (item,) = json.loads((out / "record.json").read_text())["items"]
        assert item["status"] == "error" and item["log_file"] == rel
        assert "partial log: the item never finished" in (out / "index.html").read_text()
    # flushed every FLUSH_SECONDS = 5 s of log: the rows of the last whole flush survive
    kept = logfile.FLUSH_SECONDS * (KILL_AT // logfile.FLUSH_SECONDS)
    log = read_partial(out / rel, ["t", "truth.down"])
    np.testing.assert_allclose(log["t"], np.arange(0.0, kept - 0.05, 0.1), atol=1e-9)
    for item in (_errored("killed", rel), _errored("killed", None)):  # named, or found
        opened = open_log(out, item)
        assert isinstance(opened, ItemLog) and opened.partial and "truth.north" in opened.columns
        drawn = draw_item(Figures(), out, item, True)
        assert drawn.figures and drawn.note.startswith("partial log")


def test_a_damaged_partial_log_is_a_note_in_the_report_not_a_crash(tmp_path: Path) -> None:
    partial = tmp_path / "logs" / "bad.partial"
    partial.mkdir(parents=True)
    (partial / "part-00001.arrows").write_bytes(b"\xff\xff\xff\xff garbage")
    table = pa.table({"t": [0.0, 0.1]})  # a valid stream, not laid out as the recorder writes
    with (
        pa.OSFile(str(partial / "part-00002.arrows"), "wb") as f,
        pa.ipc.new_stream(f, table.schema) as writer,
    ):
        writer.write_table(table)
    (partial / "part-00003.arrows").symlink_to(tmp_path / "elsewhere.arrows")
    assert read_partial(partial).empty
    note = open_log(tmp_path, _errored("bad", "logs/bad.partial"))
    assert note == "partial log logs/bad.partial holds no complete rows"
