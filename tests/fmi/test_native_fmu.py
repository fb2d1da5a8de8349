"""A controller FMU compiled from C (tests/fmi/c/pd_keeper.c, FMI 2.0 headers from fmpy):
it passes the setpoint case in a process of its own, its installation data set from the
case's parameters; when it dereferences NULL the item is an ERROR and the bench lives on."""

from __future__ import annotations

import math
from pathlib import Path

from conftest import ROOT, fmu_case, keeper_config, needs_fmi
from native import native_parameters

from hilbench.scenario import evaluate_criteria
from hilbench.sim.build import build_simulation

needs_fmi()  # (a conftest may not skip: each module does)

CASE = ROOT / "testcases" / "functional" / "setpoint-step-north.yaml"


def test_the_native_fmu_passes_the_setpoint_case(native_fmu: Path) -> None:
    case = fmu_case(CASE, native_fmu, process="own", parameters=native_parameters(keeper_config()))
    result = build_simulation(case, case.seed).simulation.run()  # type: ignore[attr-defined]
    assert result.error is None
    verdicts = evaluate_criteria(case, result.log, result.events)
    assert [v.verdict for v in verdicts] == ["pass"] * 4, [(v.name, v.measured) for v in verdicts]
    assert result.log["cs.estimate.north"].iloc[-1] > 9.0  # its estimate, logged


def test_a_segfaulting_native_fmu_is_the_item_s_error(native_fmu: Path) -> None:
    params = {**native_parameters(keeper_config()), "crash_at": 2.0}
    case = fmu_case(CASE, native_fmu, process="own", parameters=params)
    result = build_simulation(case, case.seed).simulation.run()  # type: ignore[attr-defined]
    assert result.error is not None and result.error.kind == "control"
    assert math.isclose(result.error.t, 2.0)
    assert "killed by SIGSEGV" in str(result.error)
    assert len(result.log) == 20  # rows 0.0 ... 1.9 s
