"""An FMU that answers fmi2Fatal: the item's ERROR says what the FMU logged (its reason),
in its own process and in the bench's."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import HERE, ROOT, build_fmu, fmu_case, needs_fmi

from hilbench.sim.build import build_simulation

needs_fmi()  # (a conftest may not skip: each module does)


@pytest.fixture(scope="module")
def raising_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("fmu") / "Raising.fmu"
    return build_fmu(HERE / "raising.py", out, [])


@pytest.mark.parametrize("process", ["own", "bench"])
def test_the_error_of_a_fatal_do_step_carries_the_fmu_s_log(
    raising_fmu: Path, process: str
) -> None:
    variables = {"x_meas": "sensor.hipap.north", "thrust": "cmd.thruster.4"}
    case = fmu_case(
        ROOT / "testcases" / "functional" / "setpoint-step-north.yaml",
        raising_fmu, variables=variables, process=process,
    )  # fmt: skip
    built = build_simulation(case, case.seed)  # type: ignore[attr-defined]
    error = built.simulation.run().error
    assert error is not None and error.kind == "control"
    text = str(error)
    assert "doStep failed" in text and "status 4 (fatal)" in text
    assert "(fatal); the FMU logged:" in text and "thruster allocation matrix is singular" in text
