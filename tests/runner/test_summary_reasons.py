"""The console summary gives the whole reason of a skipped or errored item, wrapped at words
below the table, which shows only its start (issue 17: output a user can act on)."""

from __future__ import annotations

from hilbench.runner.record import ItemRecord
from hilbench.runner.results import reason_lines, summary_lines

LONG = (
    "not substitutable: the case tests ArduSub's SITL (control: ardupilot), which --control "
    "cannot replace; run it without --control, against ArduSub's own binary"
)


def test_a_long_reason_is_shown_whole_below_the_table() -> None:
    items = [
        ItemRecord(id="ardusub-depth-hold", status="skipped", reason=LONG),
        ItemRecord(id="hold", status="passed"),
    ]
    lines = summary_lines(items)
    table_row = next(line for line in lines if line.startswith("ardusub-depth-hold"))
    assert "…" in table_row  # the table keeps its width
    start = lines.index("reasons:")
    shown = " ".join(line.strip() for line in lines[start + 1 : -1])
    assert shown == f"ardusub-depth-hold: {LONG}"
    assert all(len(line) <= 102 for line in lines[start:])
    assert not any(line.strip().startswith("hold:") for line in lines)  # passed: no reason


def test_no_reasons_block_when_nothing_needs_one() -> None:
    assert reason_lines([ItemRecord(id="hold", status="passed")]) == []


def test_a_criterion_without_values_reads_without_dashes() -> None:
    from hilbench.runner.record import CriterionResult
    from hilbench.runner.results import failure_text

    broken = CriterionResult(name="c", expression="e", verdict="error", detail="no column x")
    failed = CriterionResult(
        name="d", expression="e", verdict="fail", measured=1.2, limit=1.0, unit="m"
    )
    text = failure_text(ItemRecord(id="i", status="error", criteria=[broken, failed]))
    assert "ERROR c: no value" in text and "- ," not in text
    assert "FAIL d: measured 1.2 m, limit 1 m" in text
