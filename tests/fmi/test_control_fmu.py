"""A control system delivered as an FMU (hilbench.fmi.control): the station keeper FMU
(tests/fmi/station_keeper.py) passes the functional station-keeping and setpoint cases,
gives the log its own Python object gives in-process, and the bench survives an FMU that
crashes; `hilbench validate` reports unknown and unconnected variables at their lines."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT, fmu_case, needs_fmi, slave

from hilbench.fmi.control import SlaveStepper
from hilbench.scenario import evaluate_criteria
from hilbench.sim.build import build_simulation
from hilbench.yamlload import InputError

needs_fmi()  # (a conftest may not skip: each module does)

FUNCTIONAL = ROOT / "testcases" / "functional"


def run(case: object, stepper: object = None) -> object:
    built = build_simulation(case, case.seed)  # type: ignore[attr-defined]
    if stepper is not None:  # the same controller without FMI: its Python object
        built.simulation.parts.control.peer.cs._new_stepper = stepper
    return built.simulation.run()


@pytest.mark.parametrize(
    ("case_file", "process"),
    [("station-keeping-calm.yaml", "own"), ("setpoint-step-north.yaml", "bench")],
)
def test_the_station_keeper_fmu_passes_the_functional_case(
    keeper_fmu: Path, case_file: str, process: str
) -> None:
    case = fmu_case(FUNCTIONAL / case_file, keeper_fmu, process=process)
    result = run(case)
    assert result.error is None  # type: ignore[attr-defined]
    verdicts = evaluate_criteria(case, result.log, result.events)  # type: ignore[attr-defined]
    assert verdicts and all(v.verdict == "pass" for v in verdicts), [
        (v.name, v.verdict, v.measured) for v in verdicts
    ]
    # the FMU's estimate is logged as any system's: within a metre of the truth
    log = result.log  # type: ignore[attr-defined]
    late = log[log["t"] > 60]
    assert np.max(np.abs(late["cs.estimate.north"] - late["truth.north"])) < 1.0
    assert "cs.alarm.position_lost" in log and "cs.signal.innovation" in log


def test_the_station_keeper_fmu_passes_an_fmea_case_with_its_alarm_mapped(keeper_fmu: Path) -> None:
    # docs/fmi.md's walk-through: the FMU's own alarm name mapped onto the one the case
    # asserts (raised within 5 s of the HiPAP's dropout, not before; dead reckoning on)
    mapping = {"cs.alarm.position_lost": "cs.alarm.hipap_lost"}
    case = fmu_case(ROOT / "testcases" / "fmea" / "hipap-lost.yaml", keeper_fmu,
                    process="bench", variables=mapping)  # fmt: skip
    result = run(case)
    verdicts = evaluate_criteria(case, result.log, result.events)  # type: ignore[attr-defined]
    assert [v.verdict for v in verdicts] == ["pass"] * 3, [(v.name, v.measured) for v in verdicts]
    assert "cs.alarm.hipap_lost" in result.log and "cs.alarm.position_lost" not in result.log  # type: ignore[attr-defined]


def test_the_fmu_driven_log_is_the_in_process_log(keeper_fmu: Path, keeper_resources: Path) -> None:
    # the same controller code, once behind fmpy and a worker process (doubles through the
    # FMI's fmi2Real and JSON's shortest round-trip repr: no rounding) and once as a Python
    # object: the logs agree bit for bit, so the stated round-off is 0
    case = fmu_case(FUNCTIONAL / "setpoint-step-north.yaml", keeper_fmu, process="own")
    case = case.model_copy(update={"duration": 30.0})  # type: ignore[attr-defined]
    fmu = run(case).log  # type: ignore[attr-defined]
    own = run(case, lambda: SlaveStepper(lambda: slave(keeper_resources))).log  # type: ignore[attr-defined]
    assert list(fmu.columns) == list(own.columns)
    assert len(fmu) == 301
    pd.testing.assert_frame_equal(fmu, own, check_exact=True)
    assert fmu["cmd.thruster.4"].abs().max() > 0.05  # the controller did act


def test_fmu_parameters_are_set_from_the_case(keeper_fmu: Path) -> None:
    # without position gains (kp, ki, kd = 0) the FMU commands no surge or sway: a 10 m step
    # is not followed, which the case's settle criterion catches
    gains = {"kp_xy": 0.0, "kd_xy": 0.0, "ki_xy": 0.0}
    case = fmu_case(FUNCTIONAL / "setpoint-step-north.yaml", keeper_fmu, process="bench",
                    parameters=gains)  # fmt: skip
    case = case.model_copy(update={"duration": 40.0})  # type: ignore[attr-defined]
    log = run(case).log  # type: ignore[attr-defined]
    assert log["truth.north"].abs().max() < 0.5


def test_a_crashing_fmu_is_the_item_s_error_and_the_bench_lives_on(crashing_fmu: Path) -> None:
    variables = {"x_meas": "sensor.hipap.north", "thrust": "cmd.thruster.4"}
    case = fmu_case(FUNCTIONAL / "setpoint-step-north.yaml", crashing_fmu, variables=variables)
    result = run(case)
    error = result.error  # type: ignore[attr-defined]
    assert error is not None and error.kind == "control"
    assert math.isclose(error.t, 1.0)
    assert "FMU process (python" in str(error) and "SIGABRT" in str(error)
    assert "Crashing: giving up at t = 1.0" in str(error)  # what it printed, from its stderr
    assert len(result.log) == 10  # type: ignore[attr-defined]  # rows up to the crash kept


def _case_yaml(tmp_path: Path, fmu: Path, extra: str) -> Path:
    path = tmp_path / "fmu-case.yaml"
    path.write_text(
        "id: fmu-case\nvessel: minerva-kirkeby-master\nenvironment: {seabed: {depth: 150}}\n"
        "initial: {depth: 100}\nduration: 10 s\ncontrol:\n"
        f"  fmu: {fmu.name}\n{extra}"
    )
    (tmp_path / fmu.name).write_bytes(fmu.read_bytes())  # relative to the case
    return path


def test_unknown_and_unconnected_variables_are_reported_at_their_lines(
    tmp_path: Path, crashing_fmu: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    extra = (
        "  variables:\n"
        "    x_mes: sensor.hipap.north\n"  # line 9: no such FMU variable
        "    thrust: cmd.thruster.9\n"  # line 10: no such thruster
        "  parameters: {gain: 1}\n"  # line 11: no such parameter
    )
    path = _case_yaml(tmp_path, crashing_fmu, extra)
    from hilbench.scenario import load_testcases

    (case,) = load_testcases(path)
    with pytest.raises(InputError) as info:
        build_simulation(case, 1)
    text = "\n".join(map(str, info.value.problems))
    assert re.search(r"fmu-case.yaml:9:\d+: control.variables.x_mes: the FMU has no variable "
                     r"'x_mes'; did you mean 'x_meas'", text), text  # fmt: skip
    assert re.search(r":10:\d+: .*'cmd.thruster.9' is nothing the bench takes", text), text
    assert re.search(r":11:\d+: .*no parameter 'gain'", text), text
    assert re.search(r":7:\d+: control.fmu: FMU input 'x_meas' is connected to nothing", text), text
    # and through the command line: exit status 2, the problems at their lines
    from hilbench.cli import main

    assert main(["validate", str(path)]) == 2  # EXIT_USAGE: the case is wrong
    said = capsys.readouterr()
    assert "fmu-case.yaml:9:" in said.out + said.err and "Traceback" not in said.err


def test_validate_knows_the_alarms_an_fmu_has(
    tmp_path: Path, keeper_fmu: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from hilbench.cli import main

    criteria = "criteria:\n  - {name: lost, expect: 'raised(cs.alarm.hipap_lost)'}\n"
    path = _case_yaml(tmp_path, keeper_fmu, criteria)
    assert main(["validate", str(path)]) == 2  # the FMU has position_lost, not hipap_lost
    assert "cs.alarm.hipap_lost" in capsys.readouterr().err
    mapped = "  variables: {cs.alarm.position_lost: cs.alarm.hipap_lost}\n" + criteria
    assert main(["validate", str(_case_yaml(tmp_path, keeper_fmu, mapped))]) == 0


def test_a_convention_named_fmu_validates(tmp_path: Path, keeper_fmu: Path) -> None:
    path = _case_yaml(tmp_path, keeper_fmu, "  parameters: {kp_xy: 50}\n")
    from hilbench.scenario import load_testcases

    (case,) = load_testcases(path)
    built = build_simulation(case, 1)
    assert built.setup["control_system"]["kind"] == "fmu"
    assert built.setup["control_system"]["fmu"]["name"] == "StationKeeper"
