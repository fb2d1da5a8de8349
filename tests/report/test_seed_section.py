"""The report's "Seed robustness" and "Bench self-checks" sections, from the record only."""

from __future__ import annotations

import json
import re
from pathlib import Path

from hilbench.report import report_main, write_report
from hilbench.runner.record import CriterionResult, ItemRecord, OverSeedsSpec
from hilbench.runner.results import write_run_record
from hilbench.runner.seeds import seeded_id


def _crit(name: str, measured: float, limit: float = 1.0, **kw: object) -> CriterionResult:
    verdict = "pass" if measured < limit else "fail"
    return CriterionResult(
        name=name,
        expression=f"max(x) < {limit} m",
        measured=measured,
        limit=limit,
        sense="<",
        unit="m",
        verdict=verdict,  # type: ignore[arg-type]
        **kw,  # type: ignore[arg-type]
    )


def _items() -> list[ItemRecord]:
    """Three seeds of a case: a roomy criterion, a tight one with a written reason, a tight
    one without, a statistical one passing at 2 of 3 seeds, and a bench self-check."""
    stat = OverSeedsSpec(at_least=0.6, min_seeds=3)
    out = []
    for k, seed in enumerate((7, 1007, 2007)):
        criteria = [
            _crit("roomy", 0.5 + 0.1 * k),  # worst 0.7: 30 % to spare
            _crit("tight", 0.85 + 0.02 * k, description="seed margin: drift bounded by physics"),
            _crit("bare", 0.9),  # 10 %, no reason: LOW
            _crit("detected", 0.5 if k < 2 else 1.5, over_seeds=stat),
            _crit("watchdog stops", 0.2, kind="bench"),
        ]
        out.append(ItemRecord(id=seeded_id("hold", seed), title="hold", status="passed", seed=seed))
        out[-1].criteria = criteria
    return out


def _text(html: str, section: str) -> str:
    start = html.index(f'<section id="{section}">')
    body = html[start : html.index("</section>", start)]
    return re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", body))


def test_a_run_at_several_seeds_has_the_seed_table_and_the_statistical_verdicts(
    tmp_path: Path,
) -> None:
    write_run_record(tmp_path, _items())
    record = json.loads((tmp_path / "record.json").read_text())
    rows = {r["criterion"]: r for r in record["seed_robustness"]}
    assert rows["roomy"]["worst"] == 0.7 and rows["roomy"]["status"] == "ok"
    assert rows["tight"]["status"] == "noted"
    assert rows["tight"]["reason"] == "drift bounded by physics"
    assert rows["bare"]["status"] == "LOW"
    assert rows["detected"]["status"] == "ok"  # 2 of 3 >= 60 %: the share, not the worst seed
    assert rows["watchdog stops"]["kind"] == "bench"
    html = write_report(tmp_path, workers=1).read_text(encoding="utf-8")
    seeds = _text(html, "seed-robustness")
    assert "Seed robustness" in seeds
    assert "hold roomy 0.7 m &lt; 1 m 30 % 3 ok" in seeds
    assert "hold tight 0.89 m &lt; 1 m 11 % 3 noted drift bounded by physics" in seeds
    assert "hold bare 0.9 m &lt; 1 m 10 % 3 LOW margin below 20 % and no written reason" in seeds
    assert "hold detected max(x) &lt; 1.0 m 2/3 66.7 % 60.0 %" in seeds
    # the bench self-check is in its own table, not among the verdicts on the system
    system_rows = seeds[: seeds.index("Bench self-checks over the seeds")]
    assert "watchdog stops" not in system_rows
    # `hilbench report DIR` rebuilds the same section from the record alone
    (tmp_path / "index.html").unlink()
    assert report_main([str(tmp_path), "--workers", "1"]) == 0
    again = (tmp_path / "index.html").read_text(encoding="utf-8")
    assert _text(again, "seed-robustness") == seeds


def test_a_record_without_the_table_gets_it_computed_from_its_items(tmp_path: Path) -> None:
    write_run_record(tmp_path, _items())
    record = json.loads((tmp_path / "record.json").read_text())
    record["seed_robustness"], record["over_seeds"] = [], []  # as written before the fields
    (tmp_path / "record.json").write_text(json.dumps(record), encoding="utf-8")
    html = write_report(tmp_path, workers=1).read_text(encoding="utf-8")
    assert "hold roomy 0.7 m &lt; 1 m 30 % 3 ok" in _text(html, "seed-robustness")


def test_bench_self_checks_are_reported_apart_and_counted(tmp_path: Path) -> None:
    items = _items()[:1]
    items[0] = items[0].model_copy(update={"id": "hold"})
    write_run_record(tmp_path, items)
    html = write_report(tmp_path, workers=1).read_text(encoding="utf-8")
    assert '<section id="seed-robustness">' in html  # only for the statistical verdict:
    assert "needs --seeds N &gt;= 3, ran 1" in _text(html, "seed-robustness")
    assert "hold roomy" not in _text(html, "seed-robustness")  # no table at one seed
    bench = _text(html, "bench-self-checks")
    assert "1 self-check(s): 1 passed" in bench and "hold watchdog stops" in bench
    summary = _text(html, "summary")
    assert (
        "Bench self-checks (the bench's own behaviour, not verdicts on the system): 1 passed"
        in (summary.replace("&#39;", "'"))
    )
    # in the item: the acceptance criteria on the system, then the bench's apart
    item = html[html.index('<article class="item"') :]
    bench_at = item.index("<h4>Bench self-checks")
    criteria = item[item.index("<h4>Acceptance criteria</h4>") : bench_at]
    assert "roomy" in criteria and "watchdog stops" not in criteria
    assert "watchdog stops" in item[bench_at : item.index("<h4>Alarms")]
