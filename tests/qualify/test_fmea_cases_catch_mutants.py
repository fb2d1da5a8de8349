"""A failure case that cannot fail is worthless: each of these FMEA cases must fail against a
variant of the reference system that lacks the behaviour the case checks (and pass against
the reference system itself, which the shipped program's own run shows)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.runner.execute import judge, simulate
from hilbench.scenario import load_testcases

FMEA = Path(__file__).resolve().parents[2] / "testcases" / "fmea"

CASES = [
    ("hipap-lost.yaml", "fmea-hipap-lost", "sensor-timeout-never"),
    ("hipap-wild-points.yaml", "fmea-hipap-wild-points", "wild-point-filter-off"),
    ("imu-frozen.yaml", "fmea-imu-frozen", "freeze-detection-off"),
    ("thruster-loss.yaml", "fmea-thruster-loss[thruster=4]", "thruster-failure-undetected"),
]


@pytest.mark.parametrize(("file", "item", "mutant"), CASES)
def test_the_case_fails_a_system_without_the_behaviour(
    file: str, item: str, mutant: str, tmp_path: Path
) -> None:
    (case,) = [c for c in load_testcases(FMEA / file) if c.id == item]
    outcome = simulate(case, tmp_path, seed=None, timeout=300.0, mutant=mutant)
    record = judge(case, outcome)
    assert record.status == "failed", record.reason
    assert any(c.verdict == "fail" for c in record.criteria)
