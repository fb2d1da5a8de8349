"""The results store: a row cut short by a kill is dropped (its sample runs again), every
whole row is kept, and the logs kept are the failures' and the worst."""

from __future__ import annotations

import json
from pathlib import Path

from hilbench.campaign.store import Store


def row(key: str, status: str, margin: float) -> dict[str, object]:
    return {"key": key, "status": status, "c_f_margin": margin}


def test_a_row_cut_short_is_dropped_and_the_next_starts_clean(tmp_path: Path) -> None:
    whole = json.dumps(row("a", "passed", 1.0)) + "\n"
    for cut in ('{"key": "b", "sta', json.dumps(row("b", "passed", 1.0))):  # no newline
        (tmp_path / "rows.jsonl").write_text(whole + cut)
        store = Store(tmp_path, {"f": "f"}, keep_failures=True, worst=1)
        assert set(store.rows) == {"a"}
        store.add(row("c", "passed", 2.0), b"")
        store.close()
        again = Store(tmp_path, {"f": "f"}, keep_failures=True, worst=1)
        assert set(again.rows) == {"a", "c"}
        again.close()


def test_logs_kept_for_failures_and_the_worst_only(tmp_path: Path) -> None:
    store = Store(tmp_path, {"f": "f"}, keep_failures=True, worst=1)
    store.add(row("ok1", "passed", 3.0), b"log")
    store.add(row("ok2", "passed", 1.0), b"log")  # now the worst: ok1's log goes
    store.add(row("ok3", "passed", 5.0), b"log")  # neither worst nor failed: not kept
    store.add(row("bad", "failed", -1.0), b"log")  # failed (and now the worst): kept
    store.close()
    kept = {p.stem for p in (tmp_path / "logs").glob("*.parquet")}
    assert kept == {"bad"}
