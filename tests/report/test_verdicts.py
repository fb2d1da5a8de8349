"""Reading criterion results: the sense of a limit, exceedance, worst criterion, counts."""

from __future__ import annotations

import pytest
from report_synthetic import mixed_items

from hilbench.report.verdicts import (
    counts_by_category,
    exceedance,
    sense_of,
    worst_criterion,
)
from hilbench.runner.record import CriterionResult


def crit(
    measured: float | None, limit: float | None, verdict: str, **kw: object
) -> CriterionResult:
    return CriterionResult.model_validate(
        {
            "name": "c",
            "expression": kw.pop("expression", ""),
            "measured": measured,
            "limit": limit,
            "verdict": verdict,
            **kw,
        }
    )


@pytest.mark.parametrize(
    ("c", "sense"),
    [
        (crit(1.8, 2.0, "marginal", marginal=1.5), "at_most"),  # band below the limit
        (crit(12.0, 10.0, "marginal", marginal=15.0), "at_least"),  # band above it
        (crit(0.5, 2.0, "pass"), "at_most"),
        (crit(3.0, 2.0, "fail"), "at_most"),
        (crit(40.0, 10.0, "pass"), "at_least"),
        (crit(5.0, 10.0, "fail"), "at_least"),
        (crit(None, 2.0, "error", expression="max(e) >= 2"), "at_least"),  # the operator
        (crit(None, 2.0, "error"), "at_most"),  # nothing to go by
    ],
)
def test_the_sense_of_a_limit_is_inferred_in_the_documented_order(
    c: CriterionResult, sense: str
) -> None:
    assert sense_of(c) == sense


def test_exceedance_is_the_distance_past_the_limit_in_its_own_scale() -> None:
    assert exceedance(crit(3.0, 2.0, "fail")) == pytest.approx(0.5)  # (3 - 2) / 2
    assert exceedance(crit(0.5, 2.0, "pass")) == pytest.approx(-0.75)
    assert exceedance(crit(25.0, 10.0, "pass")) == pytest.approx(-1.5)  # at least: (10-25)/10
    assert exceedance(crit(0.2, 0.0, "fail")) == pytest.approx(0.2)  # zero limit: scale 1
    assert exceedance(crit(None, 2.0, "error")) is None


def test_worst_criterion_puts_the_worst_verdict_first_then_the_largest_exceedance() -> None:
    fail_item = mixed_items()[1]
    worst = worst_criterion(fail_item)
    assert worst is not None and worst.name == "position error"


def test_counts_by_category_and_status_with_marginal_passes() -> None:
    rows = {
        cat: (by, marginal, total) for cat, by, marginal, total in counts_by_category(mixed_items())
    }
    assert rows["failure"] == (
        {"passed": 1, "failed": 1, "error": 1, "skipped": 0, "not_run": 0},
        0,
        3,
    )
    none = {"not_run": 0}  # no item of these stopped short
    assert rows["performance"] == (
        {"passed": 1, "failed": 0, "error": 0, "skipped": 0, **none},
        1,
        1,
    )
    assert rows["all"] == ({"passed": 2, "failed": 1, "error": 1, "skipped": 1, **none}, 1, 5)
