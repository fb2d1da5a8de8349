"""The bench names and the binding of an FMU's variables to them (hilbench.fmi.variables),
and the bench view they are read from (hilbench.fmi.control.BenchView). Pure Python: these
run without the FMI extra."""

from __future__ import annotations

import math

import numpy as np

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    NominalModel,
    OperatorCommand,
    SensorMounting,
    ThrusterInfo,
)
from hilbench.fmi.control import BenchView
from hilbench.fmi.variables import FmuVariable, bind, convert
from hilbench.sensors.messages import DvlReading, HipapFix

Z3 = np.zeros(3)


def config() -> ControlConfig:
    model = NominalModel("m", np.eye(6), np.eye(6), np.eye(6), np.ones(6), 1.0, 1.0, Z3, Z3)
    thrusters = tuple(ThrusterInfo(i, Z3, np.array([1.0, 0, 0]), 100.0, 80.0) for i in "12")
    sensors = (
        SensorMounting("hipap", "hipap", Z3, Z3, 1.0),
        SensorMounting("dvl", "dvl", Z3, Z3, 5.0),
    )
    return ControlConfig(model, thrusters, sensors, 0.1)


def var(name: str, causality: str, type_: str = "Real", vr: int = 0) -> FmuVariable:
    return FmuVariable(name, vr, type_, causality)


def test_variables_named_by_the_convention_connect_themselves() -> None:
    variables = [var("sensor.hipap.north", "input"),
                 var("sensor.dvl.bottom_lock", "input", "Boolean"),
                 var("cmd.mode", "input", "Integer"), var("cmd.thruster.1", "output"),
                 var("cs.alarm.lost", "output", "Boolean"),
                 var("debug_gain", "output")]  # fmt: skip
    b = bind(variables, config(), {}, {})
    assert b.problems == []
    assert [c.bench for c in b.inputs] == [
        "sensor.hipap.north",
        "sensor.dvl.bottom_lock",
        "cmd.mode",
    ]
    # an output no rule names is logged as a signal
    assert [c.bench for c in b.outputs] == [
        "cmd.thruster.1",
        "cs.alarm.lost",
        "cs.signal.debug_gain",
    ]


def test_a_mapping_connects_other_names_and_every_mismatch_is_a_problem() -> None:
    variables = [var("x", "input"), var("tau", "output"), var("z", "input"), var("w9", "output"),
                 var("sensor.gps.north", "input"), var("kp", "parameter"),
                 var("n", "parameter", "Integer")]  # fmt: skip
    mapping = {"x": "sensor.hipap.north", "tau": "cmd.thruster.2", "w9": "cmd.thruster.9",
               "nope": "sensor.hipap.east"}  # fmt: skip
    b = bind(variables, config(), mapping, {"kp": 2, "n": 1.5, "kpp": 1})
    assert [(c.variable.name, c.bench) for c in b.inputs] == [("x", "sensor.hipap.north")]
    assert [(c.variable.name, c.bench) for c in b.outputs] == [("tau", "cmd.thruster.2")]
    assert [v.name for v, _ in b.parameters] == ["kp"]
    text = {loc: m for loc, m in b.problems}
    assert "nothing the bench takes" in text[("control", "variables", "w9")]
    assert "no variable 'nope'" in text[("control", "variables", "nope")]
    assert "is Integer; 1.5 is not one" in text[("control", "parameters", "n")]
    assert "no parameter 'kpp'; did you mean 'kp'" in text[("control", "parameters", "kpp")]
    unconnected = [m for loc, m in b.problems if loc == ("control", "fmu")]
    assert any("'z' is connected to nothing" in m for m in unconnected)
    # a convention name for a sensor the pack does not have is unconnected as well
    assert any("'sensor.gps.north' is connected to nothing" in m for m in unconnected)


def test_an_fmu_that_commands_no_thruster_is_a_problem() -> None:
    b = bind([var("cs.estimate.north", "output")], config(), {}, {})
    assert [m for _, m in b.problems] == [
        "the FMU commands no thruster: it has no output connected to cmd.thruster.<id>"
    ]


def test_values_take_the_variable_s_type() -> None:
    assert convert(np.bool_(True), "Boolean") is True
    assert convert(math.nan, "Boolean") is False  # NaN asserts nothing
    assert convert(2.0, "Integer") == 2 and convert(2.5, "Integer") is None
    assert convert(True, "Real") == 1.0 and convert("1", "Real") is None


def test_the_bench_view_holds_each_sensor_s_latest_message() -> None:
    view = BenchView(config())
    assert view.value("sensor.hipap.valid", 0.0) is False
    assert math.isnan(view.value("sensor.hipap.age", 0.0))
    assert math.isnan(view.value("cmd.setpoint.north", 0.0))
    fix = HipapFix("hipap", 0.5, 1.0, True, "B01", 0, 0, 0, 0, 100.0, 3.0, 4.0, 0.2, 0.0)
    dvl = DvlReading("dvl", 0.9, 1.0, False, True, 0.1, 0.2, 0.3, 0, 0, 0)
    commands = (OperatorCommand("mode", {"mode": "dp"}),
                OperatorCommand("setpoint", {"north": 5.0}),
                OperatorCommand("parameter", {"name": "kp", "value": 1.0}))  # fmt: skip
    rest = view.take(ControlInput(1.0, (fix, dvl), commands))
    assert rest == [("parameter", {"name": "kp", "value": 1.0})]  # for the caller
    assert (
        view.value("sensor.hipap.north", 1.0) == 3.0
        and view.value("sensor.hipap.depth", 1.0) == 100.0
    )
    assert view.value("sensor.hipap.age", 1.0) == 0.5 and view.value("sensor.hipap.new", 1.0)
    assert view.value("sensor.dvl.u", 1.0) == 0.1 and view.value("sensor.dvl.valid", 1.0) is False
    assert view.value("cmd.mode", 1.0) == 1 and view.value("cmd.setpoint.north", 1.0) == 5.0
    view.take(ControlInput(1.1, ()))
    assert view.value("sensor.hipap.new", 1.1) is False  # held, not new
    assert view.value("sensor.hipap.north", 1.1) == 3.0
    assert view.value("sensor.hipap.age", 1.1) == 1.1 - 0.5
