"""The console's item lines: comparisons, order by matrix value, reasons cut at words."""

from __future__ import annotations

from hilbench.runner.console import (
    comparison,
    item_line,
    item_sort_key,
    shorten_words,
    time_left,
)
from hilbench.runner.record import CriterionResult, ItemRecord


def criterion(verdict: str, measured: float, sense: str = ">=") -> CriterionResult:
    return CriterionResult(
        name="distance",
        expression="final(x) >= 63.8 m",
        measured=measured,
        limit=63.8,
        sense=sense,
        unit="m",
        verdict=verdict,  # type: ignore[arg-type]
    )


def test_comparison_reads_as_the_relation_that_holds_or_fails() -> None:
    assert comparison(criterion("pass", 67.6)) == "distance: 67.6 m ≥ 63.8 m"
    assert comparison(criterion("fail", 60.1)) == "distance: 60.1 m, not ≥ 63.8 m"
    assert comparison(criterion("pass", 1.25, "<")) == "distance: 1.25 m < 63.8 m"


def test_item_line_has_status_id_worst_criterion_and_wall_time() -> None:
    rec = ItemRecord(id="fmea-a", status="passed", wall_time=12.34)
    line = item_line(rec, criterion("pass", 67.6))
    assert line == "PASSED  fmea-a  distance: 67.6 m ≥ 63.8 m  (12.3 s)"


def test_matrix_items_sort_by_value() -> None:
    ids = [
        "loss[thruster=10]",
        "loss[thruster=2]",
        "loss[thruster=1]",
        "drift[speed=0.3]",
        "drift[speed=0.25]",
        "drift[speed=-1]",
    ]
    assert sorted(ids, key=item_sort_key) == [
        "drift[speed=-1]",
        "drift[speed=0.25]",
        "drift[speed=0.3]",
        "loss[thruster=1]",
        "loss[thruster=2]",
        "loss[thruster=10]",
    ]
    # a hyphen between words is no minus sign
    assert sorted(["current-5-4", "current-10-4"], key=item_sort_key) == [
        "current-5-4",
        "current-10-4",
    ]


def test_reasons_are_cut_between_words() -> None:
    reason = "not substitutable: the case tests the tcp link (link.kind: tcp); --link serial"
    short = shorten_words(reason, 40)
    assert short.endswith(" …") and len(short) <= 40
    assert reason.startswith(short[: -len(" …")])
    assert reason[len(short) - 2] == " "  # the cut falls on a space
    assert shorten_words("one line\nsecond line", 80) == "one line …"


def test_time_left_is_the_mean_time_per_item_times_the_items_left() -> None:
    assert time_left(elapsed=300.0, done=5, total=25) == ", about 20 min left"  # 60 s x 20
    assert time_left(elapsed=30.0, done=5, total=10) == ""  # under a minute: not worth a word
    assert time_left(elapsed=300.0, done=25, total=25) == ""
