"""A failure case that cannot fail is worthless: each of these cases must fail against a
variant of the reference system that lacks the behaviour the case checks (and pass against
the reference system itself, which the shipped program's own run shows)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.runner.execute import judge, simulate
from hilbench.scenario import load_testcases

TESTCASES = Path(__file__).resolve().parents[2] / "testcases"

CASES = [
    ("fmea/hipap-lost.yaml", "fmea-hipap-lost", "sensor-timeout-never"),
    ("fmea/hipap-wild-points.yaml", "fmea-hipap-wild-points", "wild-point-filter-off"),
    ("fmea/imu-frozen.yaml", "fmea-imu-frozen", "freeze-detection-off"),
    ("fmea/thruster-loss.yaml", "fmea-thruster-loss[thruster=4]", "thruster-failure-undetected"),
    ("fmea/control-overrun.yaml", "fmea-control-overrun", "control-period-assumed"),
    ("functional/dp-after-slack-water.yaml", "dp-after-slack-water", "integrator-not-reset"),
    ("functional/heading-change.yaml", "heading-change", "heading-error-not-wrapped"),
    ("functional/tms-line-speed.yaml", "tms-line-speed", "no-damping-feedforward"),
    ("functional/depth-change.yaml", "depth-change", "reference-model-too-fast"),
    ("fmea/hipap-latency.yaml", "fmea-hipap-latency", "hipap-latency-ignored"),
    ("fmea/thruster-alarm-held.yaml", "fmea-thruster-alarm-held", "alarm-self-clearing"),
    ("fmea/sensor-alarms-clear.yaml", "fmea-sensor-alarms-clear", "alarm-never-clears"),
    ("fmea/hipap-and-dvl-lost.yaml", "fmea-hipap-and-dvl-lost", "mode-never-degrades"),
    ("functional/buoyancy-feedforward.yaml", "buoyancy-feedforward", "no-buoyancy-feedforward"),
]


@pytest.mark.parametrize(("file", "item", "mutant"), CASES)
def test_the_case_fails_a_system_without_the_behaviour(
    file: str, item: str, mutant: str, tmp_path: Path
) -> None:
    (case,) = [c for c in load_testcases(TESTCASES / file) if c.id == item]
    outcome = simulate(case, tmp_path, seed=None, timeout=300.0, mutant=mutant)
    record = judge(case, outcome)
    assert record.status == "failed", record.reason
    assert any(c.verdict == "fail" for c in record.criteria)
