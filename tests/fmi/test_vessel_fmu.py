"""The hilbench vessel as an FMU (hilbench fmu export): in an OSP co-simulation with the
station keeper FMU (libcosimpy, OspSystemStructure.xml) it follows the trajectory of
hilbench's own run of the case, and it runs in fmpy as the bench runs it."""

from __future__ import annotations

import gc
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import ROOT, fmu_case, needs_fmi

from hilbench.fmi.osp import system_structure
from hilbench.scenario import load_testcases
from hilbench.scenario.setup import ControlSetup
from hilbench.sim.build import build_simulation

needs_fmi()  # (a conftest may not skip: each module does)

CASE = ROOT / "testcases" / "functional" / "setpoint-step-north.yaml"
POSITION = ("truth.north", "truth.east", "truth.down")


def cosimulate(structure: Path, seconds: float, names: tuple[str, ...]) -> np.ndarray:
    """The vessel's `names` after each step of the system in libcosim, row k at t = (k+1) h."""
    pytest.importorskip("libcosimpy", reason="the FMI extra is missing: pip install -e '.[fmi]'")
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    execution = CosimExecution.from_osp_config_file(str(structure))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    vessel = execution.slave_index_from_instance_name("vessel")
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(vessel)}
    wanted = [refs[n] for n in names]
    rows = []
    for _ in range(round(seconds / 0.1)):
        assert execution.step()
        rows.append(observer.last_real_values(vessel, wanted))
    execution.stop()
    del observer, execution  # the FMUs are terminated and freed here, not at interpreter exit
    gc.collect()
    return np.array(rows)


def test_in_an_osp_cosimulation_the_vessel_follows_hilbench_s_own_run(
    vessel_fmu: Any, keeper_fmu: Path, tmp_path: Path
) -> None:
    structure = system_structure(
        {"vessel": vessel_fmu.fmu, "controller": keeper_fmu},
        0.1,
        tmp_path / "OspSystemStructure.xml",
    )
    connections = ET.parse(structure).getroot().findall(".//{*}VariableConnection")
    assert len(connections) == 5 + 18 + 5  # thrusters; the keeper's 18 sensor inputs; cmd.*
    names = {v.attrib["name"] for c in connections for v in c}
    assert not any(n.startswith("truth.") for n in names)
    cosim = cosimulate(structure, 120.0, POSITION)
    # hilbench's own run: the same keeper FMU, its outputs applied a period later as the
    # co-simulation's connections apply them (timing: cosim)
    case = fmu_case(CASE, keeper_fmu, process="bench", timing="cosim")
    log = build_simulation(case, case.seed).simulation.run().log  # type: ignore[attr-defined]
    own = log[list(POSITION)].to_numpy()[1:]
    assert own.shape == cosim.shape == (1200, 3)
    assert np.max(np.abs(cosim - own)) < 1e-6, np.max(np.abs(cosim - own))  # m
    assert cosim[-1, 0] > 9.0  # the step north was made (10 m at t = 20 s)


def test_the_vessel_fmu_runs_in_fmpy_as_in_the_bench(vessel_fmu: Any) -> None:
    from fmpy import simulate_fmu

    held = {"cmd.thruster.4": 0.3, "cmd.thruster.5": 0.3}
    result = simulate_fmu(str(vessel_fmu.fmu), stop_time=20.0, output_interval=0.1,
                          start_values=held, output=list(POSITION))  # fmt: skip
    (case,) = load_testcases(CASE)
    case = case.model_copy(update={"control": ControlSetup(module="constant_thrust:ConstantThrust"),
                                   "duration": 20.0})  # fmt: skip
    log = build_simulation(case, case.seed).simulation.run().log
    assert len(result) == len(log) == 201
    for name in POSITION:
        np.testing.assert_allclose(result[name], log[name].to_numpy(), rtol=0, atol=1e-9)
    assert result["truth.north"][-1] > 1.0  # surging


def test_the_osp_model_description_groups_the_variables(vessel_fmu: Any) -> None:
    from fmpy import read_model_description

    names = {v.name for v in read_model_description(str(vessel_fmu.fmu)).modelVariables}
    root = ET.parse(vessel_fmu.osp_description).getroot()
    assert root.tag.endswith("OspModelDescription")
    groups = {g.tag.split("}")[1] for g in root.iter() if "name" in g.attrib}
    assert {"Force", "LinearVelocity", "AngularDisplacement", "NmeaGgaFix"} <= groups
    refs = [v.attrib["ref"] for v in root.iter() if v.tag.endswith("Variable")]
    assert refs and set(refs) <= names  # every grouped variable is one of the FMU's
    thrust = root.find(".//{*}Force[@name='thruster_4_thrust']/{*}Variable")
    assert thrust is not None and thrust.attrib == {"ref": "thruster.4.thrust", "unit": "N"}


def test_export_from_fixtures_on_the_command_line(tmp_path: Path) -> None:
    from fmpy import read_model_description, simulate_fmu

    from hilbench.cli import main

    out = tmp_path / "fmus" / "Minerva.fmu"
    argv = ["fmu", "export", "--vessel", "minerva-kirkeby-master", "--out", str(out)]
    assert main(argv) == 0
    assert (tmp_path / "fmus" / "Minerva_OspModelDescription.xml").is_file()
    md = read_model_description(str(out))  # validated by fmpy
    by_name = {v.name: v for v in md.modelVariables}
    assert {f"cmd.thruster.{i}" for i in range(1, 6)} <= {
        n for n, v in by_name.items() if v.causality == "input"
    }
    assert by_name["sensor.dvl.bottom_lock"].type == "Boolean"
    assert by_name["initial.depth"].causality == "parameter"
    assert md.defaultExperiment.stepSize == "0.1"  # the control period
    # a parameter set by the host: the vessel starts at 50 m, its depth sensor says so
    result = simulate_fmu(str(out), stop_time=2.0, output_interval=0.1,
                          start_values={"initial.depth": 50.0},
                          output=["truth.down", "sensor.pressure.depth"])  # fmt: skip
    assert result["truth.down"][0] == 50.0
    assert result["sensor.pressure.depth"][-1] == pytest.approx(50.2, abs=0.2)  # 0.2 m lever arm


def test_a_wrong_export_is_a_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from hilbench.cli import main

    assert main(["fmu", "export", "--vessel", "no-such-rov", "--out", str(tmp_path / "x.fmu")]) == 2
    assert "no-such-rov" in capsys.readouterr().err
    assert main(["fmu", "scenario", str(tmp_path)]) == 2
    assert "not a test-case file" in capsys.readouterr().err
