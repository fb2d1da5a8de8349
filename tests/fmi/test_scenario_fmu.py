"""A case's timed faults as a libcosim scenario (hilbench fmu scenario): which faults map,
to which variables, and that in a co-simulation of the vessel FMU each acts at its time."""

from __future__ import annotations

import gc
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import needs_fmi

from hilbench.fmi.osp import system_structure
from hilbench.fmi.scenario import scenario_for_file

needs_fmi()  # (a conftest may not skip: each module does)

CASE = """\
id: fmu-scenario
vessel: minerva-kirkeby-master
environment: {seabed: {depth: 150}}
initial: {depth: 100}
duration: 60 s
seed: 1
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - {name: hipap_bias, at: 30 s, sensor_fault: {sensor: hipap, kind: bias, field: north, value: 3}}
  - {name: imu_bias, at: 30 s, sensor_fault: {sensor: imu, kind: bias, value: 2}}
  - {name: dvl_freeze, at: 40 s, sensor_fault: {sensor: dvl, kind: freeze, duration: 5}}
  - {name: lose_4, at: 50 s, thruster_failure: {thruster: 4, mode: loss}}
  - name: depth_stuck
    at: 55 s
    sensor_fault: {sensor: pressure, kind: stuck, value: 90, duration: 2}
  - {name: depth_drift, at: 10 s, sensor_fault: {sensor: pressure, kind: drift, rate: 0.01}}
  - {name: late, when: truth.north > 100, thruster_failure: {thruster: 1, mode: loss}}
"""


@pytest.fixture
def case_file(tmp_path: Path) -> Path:
    path = tmp_path / "fmu-scenario.yaml"
    path.write_text(CASE)
    return path


def test_the_timed_faults_map_onto_the_vessel_fmu_s_variables(case_file: Path) -> None:
    _, sc = scenario_for_file(case_file)
    assert sc.end == 60.0
    assert sc.events == [
        {"time": 30.0, "model": "vessel", "variable": "sensor.hipap.north", "action": "bias",
         "value": 3.0},
        {"time": 30.0, "model": "vessel", "variable": "sensor.imu.heading", "action": "bias",
         "value": math.radians(2.0)},  # the YAML's degrees, the FMU's radians
        {"time": 40.0, "model": "vessel", "variable": "fault.dvl.freeze", "action": "override",
         "value": True},
        {"time": 45.0, "model": "vessel", "variable": "fault.dvl.freeze", "action": "reset"},
        {"time": 50.0, "model": "vessel", "variable": "fault.thruster.4.loss",
         "action": "override", "value": True},
        {"time": 55.0, "model": "vessel", "variable": "sensor.pressure.depth",
         "action": "override", "value": 90.0},
        {"time": 57.0, "model": "vessel", "variable": "sensor.pressure.depth", "action": "reset"},
    ]  # fmt: skip
    assert len(sc.skipped) == 2
    assert "depth_drift" in sc.skipped[0] and "no variable" in sc.skipped[0]
    assert "late" in sc.skipped[1] and "when:" in sc.skipped[1]


def test_in_libcosim_each_fault_acts_at_its_time(
    case_file: Path, vessel_fmu: Any, keeper_fmu: Path, tmp_path: Path
) -> None:
    pytest.importorskip("libcosimpy", reason="the FMI extra is missing: pip install -e '.[fmi]'")
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    from hilbench.cli import main

    scenario = tmp_path / "scenario.json"  # as the command line writes it
    assert main(["fmu", "scenario", str(case_file), "--out", str(scenario)]) == 0
    assert len(json.loads(scenario.read_text())["events"]) == 7
    structure = system_structure({"vessel": vessel_fmu.fmu, "controller": keeper_fmu}, 0.1,
                                 tmp_path / "OspSystemStructure.xml")  # fmt: skip
    execution = CosimExecution.from_osp_config_file(str(structure))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    manager = CosimManipulator.create_scenario_manager()
    execution.add_manipulator(manager)
    assert execution.load_scenario(manager, str(scenario))
    vessel = execution.slave_index_from_instance_name("vessel")
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(vessel)}
    names = ["sensor.hipap.north", "sensor.imu.heading", "sensor.dvl.u", "thruster.4.thrust",
             "truth.yaw", "sensor.pressure.depth", "truth.down"]  # fmt: skip
    rows, times = [], []
    for k in range(1, 581):
        assert execution.step()
        times.append(0.1 * k)
        rows.append(observer.last_real_values(vessel, [refs[n] for n in names]))
    execution.stop()
    del manager, observer, execution
    gc.collect()
    t, x = np.array(times), np.array(rows)
    hipap, heading, dvl_u, thrust, yaw, depth, down = x.T

    def jump_time(values: np.ndarray, size: float) -> float:
        """The time of the first step change of exactly `size` (between two messages the
        held value does not move, so a bias shows as a clean step)."""
        (at,) = np.flatnonzero(np.isclose(np.diff(values), size, rtol=0, atol=1e-9))[:1]
        return float(t[at + 1])

    assert 30.0 <= jump_time(hipap, 3.0) <= 30.1 + 1e-9
    # the IMU has a message every period: its bias shows against the truth, 2 deg on
    # noise of 0.4 deg (std of the mean of 40 samples: 0.06 deg)
    error = np.degrees(np.angle(np.exp(1j * (heading - yaw))))
    before, after = error[(t > 26) & (t < 30)].mean(), error[(t > 30.05) & (t < 34)].mean()
    assert after - before == pytest.approx(2.0, abs=0.3)
    frozen = (t > 40.15) & (t < 45.0)
    assert np.ptp(dvl_u[frozen]) == 0.0 and np.ptp(dvl_u[(t > 35) & (t < 40)]) > 0
    assert np.ptp(dvl_u[t > 45.5]) > 0  # reset: the DVL's messages again
    assert np.all(thrust[t >= 50.15] == 0.0)
    stuck = (t > 55.15) & (t < 57.0)
    assert np.all(depth[stuck] == 90.0)  # (and the keeper, believing it, dives)
    after = t > 57.15  # reset: the gauge again, 0.2 m below the body origin
    assert np.max(np.abs(depth[after] - (down[after] + 0.2))) < 0.2
    assert np.max(np.abs(thrust[(t > 45) & (t < 50)])) > 0.1  # N: it was working
