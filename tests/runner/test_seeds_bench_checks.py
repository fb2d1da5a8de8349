"""Bench self-checks (`kind: bench`) are reported apart from the verdicts on the system."""

from __future__ import annotations

import numpy as np
import pandas as pd

from hilbench.qualify.seeds import rows_of, table
from hilbench.runner.execute import _status
from hilbench.runner.record import CriterionResult, ItemRecord
from hilbench.runner.results import worst_criterion
from hilbench.scenario.criteria import Criterion
from hilbench.scenario.verdict import evaluate_criterion


def _result(name: str, verdict: str, kind: str) -> CriterionResult:
    return CriterionResult(name=name, expression="x", verdict=verdict, kind=kind)  # type: ignore[arg-type]


def test_the_kind_travels_from_the_case_to_the_record() -> None:
    log = pd.DataFrame({"t": np.arange(5.0), "link.watchdog": [0, 0, 1, 1, 1]})
    crit = Criterion(name="watchdog", expect="eventually(link.watchdog > 0)", kind="bench")
    assert evaluate_criterion(crit, log, {}).kind == "bench"
    assert Criterion(name="c", expect="max(t) < 9").kind == "system"


def test_a_failed_self_check_makes_the_item_an_error_not_a_failure_of_the_system() -> None:
    status, reason = _status([_result("held", "pass", "system"), _result("stops", "fail", "bench")])
    assert status == "error"
    assert reason.startswith("bench self-check failed: stops")
    assert _status([_result("held", "fail", "system"), _result("stops", "pass", "bench")])[0] == (
        "failed"
    )
    assert _status([_result("held", "pass", "system"), _result("stops", "pass", "bench")])[0] == (
        "passed"
    )


def test_a_passing_self_check_is_never_the_item_s_worst_criterion() -> None:
    item = ItemRecord(
        id="x",
        status="passed",
        criteria=[
            CriterionResult(name="sys", expression="x", measured=0.1, limit=1.0, verdict="pass"),
            CriterionResult(
                name="bench", expression="y", measured=0.99, limit=1.0, verdict="pass", kind="bench"
            ),
        ],
    )
    worst = worst_criterion(item)
    assert worst is not None and worst.name == "sys"
    # and the seed table lists it under its own heading, after the verdicts on the system
    lines = table(rows_of([item], {}), 0.2)
    heading = next(i for i, line in enumerate(lines) if "bench self-checks" in line)
    assert any("sys" in line for line in lines[1:heading])
    assert any("bench" in line.split()[1] for line in lines[heading + 1 :])
