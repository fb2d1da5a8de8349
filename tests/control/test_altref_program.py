"""The shipped program, run against AltDP: a representative subset in CI.

AltDP (hilbench.control.altref) is a second known-good DP system of a different design
(issue #16, point 4). Each item here is a shipped test case with its `control` replaced by
AltDP and its criteria unchanged, so a pass means the case's requirement holds for a system
the case was not written against. The whole functional and FMEA programs at 20 seeds run in
`benchmarks/altref_program.py` (minutes of CPU, not for every push).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.runner.execute import judge, simulate
from hilbench.scenario import TestCase, load_testcases
from hilbench.scenario.setup import ControlSetup

ROOT = Path(__file__).resolve().parents[2]
ALTDP = "hilbench.control.altref:AltDP"

SUBSET = [
    ("functional/setpoint-step-north.yaml", "setpoint-step-north"),  # guidance, PID, allocation
    ("fmea/hipap-lost.yaml", "fmea-hipap-lost"),  # alarm, dead reckoning on the DVL, recovery
    ("fmea/thruster-loss.yaml", "fmea-thruster-loss[thruster=1]"),  # detection, priority
    ("fmea/hipap-wild-points.yaml", "fmea-hipap-wild-points"),  # the median gate
]


def altref_case(path: str, item: str) -> TestCase:
    cases = [c for c in load_testcases(ROOT / "testcases" / path) if c.id == item]
    assert len(cases) == 1, f"{item} not found in {path}"
    return cases[0].model_copy(update={"control": ControlSetup(module=ALTDP)})


@pytest.mark.parametrize(("path", "item"), SUBSET, ids=[s[1] for s in SUBSET])
def test_shipped_case_passes_with_altdp(path: str, item: str, tmp_path: Path) -> None:
    case = altref_case(path, item)
    outcome = simulate(case, tmp_path, None, timeout=300.0)
    record = judge(case, outcome)
    assert record.setup["control_system"]["name"] == ALTDP  # it really ran AltDP
    failed = [
        f"{c.name}: {c.measured} {c.sense} {c.limit} ({c.detail})"
        for c in record.criteria
        if c.verdict != "pass"
    ]
    assert record.status == "passed", f"{record.reason}; {failed}"
