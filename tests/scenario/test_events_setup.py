"""Events and setup: the models' rules, SI payloads, and a dump that validates again."""

import json
import math
from pathlib import Path

import pytest
from pydantic import ValidationError

from hilbench.scenario.events import Event, PathPattern
from hilbench.scenario.loader import load_testcases
from hilbench.scenario.setup import ControlSetup, InitialState, Uncertainty
from hilbench.scenario.testcase import TestCase

DATA = Path(__file__).parent / "data"


def event(**kw: object) -> Event:
    return Event.model_validate(kw)


def test_exactly_one_trigger_and_one_action() -> None:
    assert event(at=3, power="trip").action == "power"
    with pytest.raises(ValidationError, match="exactly one trigger"):
        event(power="trip")
    with pytest.raises(ValidationError, match="found both"):
        event(at=1, when="x > 1", power="trip")
    with pytest.raises(ValidationError, match="found none"):
        event(at=1)
    with pytest.raises(ValidationError, match="found power, end"):
        event(at=1, power="trip", end=True)
    with pytest.raises(ValidationError, match="edge only go with when"):
        event(at=1, edge="falling", end=True)
    with pytest.raises(ValidationError, match="end: true ends the test"):
        event(at=1, end=False)


def test_when_conditions_are_pointwise_and_callable() -> None:
    e = event(when="truth.down > 50 m and cs.alarm.x < 0.5", delay="2 s", end="deep")
    cond = e.condition()
    assert cond is not None and e.delay == 2.0 and e.action_spec == "deep"
    assert cond({"truth.down": 51.0, "cs.alarm.x": 0.0}, 1.0) is True
    assert cond({"truth.down": 49.0, "cs.alarm.x": 0.0}, 1.0) is False
    with pytest.raises(ValidationError, match=r"rms\(\) needs a window"):
        event(when="rms(truth.down) > 1", end=True)


def test_command_payloads_are_si_and_radians() -> None:
    e = event(at=0, command={"mode": "dp", "setpoint": {"north": 3, "heading": 90}})
    assert e.action_spec.payloads() == [
        ("mode", {"mode": "dp"}),
        ("setpoint", {"north": 3.0, "heading": pytest.approx(math.pi / 2)}),
    ]
    with pytest.raises(ValidationError, match="at least one of north"):
        event(at=0, command={"setpoint": {}})


def test_lawnmower_points() -> None:
    # heading 0: legs run north, spacing steps east (turn right), back south, ...
    p = PathPattern(pattern="lawnmower", legs=3, spacing=5, length=20, speed=0.5)
    got = p.lawnmower_points(0.0, 0.0, 10.0)
    want = [[0, 0, 10], [20, 0, 10], [20, 5, 10], [0, 5, 10], [0, 10, 10], [20, 10, 10]]
    assert [pytest.approx(g) for g in want] == got
    # heading 90 (east), turn left: the second leg lies north of the first
    q = PathPattern(
        pattern="lawnmower", legs=2, spacing=5, length=20, speed=0.5, heading=90, turn="left"
    )
    assert q.lawnmower_points(0.0, 0.0, 10.0)[2] == pytest.approx([5, 20, 10])


def test_sensor_fault_parameters_fit_the_kind() -> None:
    e = event(at=1, sensor_fault={"sensor": "hipap", "kind": "bias", "value": 2, "field": "north"})
    assert e.action_spec.spec() == {"kind": "bias", "value": 2.0, "field": "north"}
    with pytest.raises(ValidationError, match="bias needs value"):
        event(at=1, sensor_fault={"sensor": "hipap", "kind": "bias"})
    with pytest.raises(ValidationError, match="rate does not apply to freeze"):
        event(at=1, sensor_fault={"sensor": "hipap", "kind": "freeze", "rate": 1})
    with pytest.raises(ValidationError, match="Input should be 'dropout'"):
        event(at=1, sensor_fault={"sensor": "hipap", "kind": "melt"})


def test_control_system_is_one_of_four() -> None:
    assert ControlSetup(reference={}).kind == "reference"
    assert ControlSetup(module="my_dp.control:Controller").kind == "module"
    assert ControlSetup(command=["./dp", "--port", "5000"]).kind == "command"
    assert ControlSetup(ardupilot={"binary": "ardusub"}).kind == "ardupilot"
    with pytest.raises(ValidationError, match="exactly one"):
        ControlSetup(reference={}, command=["x"])
    with pytest.raises(ValidationError, match=r"found command, ardupilot"):
        ControlSetup(command=["x"], ardupilot={})
    with pytest.raises(ValidationError, match="under ardupilot: parameters:"):
        ControlSetup(ardupilot={}, parameters={"FS_GCS_ENABLE": 4})
    with pytest.raises(ValidationError, match="exactly one"):
        ControlSetup()
    with pytest.raises(ValidationError, match="should match pattern"):
        ControlSetup(module="os.system")


def test_initial_state_in_si() -> None:
    s = InitialState(north=1, depth=100, heading=180, r=10)
    assert s.eta() == pytest.approx([1, 0, 100, 0, 0, math.pi])
    assert s.nu()[5] == pytest.approx(math.radians(10))


def test_uncertainty_spread_brackets_one() -> None:
    assert Uncertainty().spread == (0.7, 1.3)
    with pytest.raises(ValidationError, match="0 < low <= 1 <= high"):
        Uncertainty(spread=(1.1, 1.3))


def test_dump_validates_again_to_the_same_case() -> None:
    cases = load_testcases(DATA)
    assert "every-key" in [c.id for c in cases]
    for case in cases:
        dumped = json.loads(json.dumps(case.model_dump(mode="json")))
        again = TestCase.model_validate(dumped)
        assert again.model_dump(mode="json") == dumped


def test_thruster_failure_parameters_fit_the_mode() -> None:
    e = event(
        at=1, thruster_failure={"thruster": "1", "mode": "reduced", "params": {"fraction": 0.5}}
    )
    assert e.action_spec.params == {"fraction": 0.5}
    with pytest.raises(ValidationError, match="oscillating needs amplitude, frequency"):
        event(at=1, thruster_failure={"thruster": "1", "mode": "oscillating"})
    with pytest.raises(ValidationError, match="fraction does not apply to loss"):
        event(at=1, thruster_failure={"thruster": "1", "mode": "loss", "params": {"fraction": 1}})


def test_link_fault_parameters_fit_the_kind() -> None:
    e = event(at=1, link_fault={"kind": "latency", "params": {"extra": "200 ms"}})
    assert e.action_spec.params == {"extra": pytest.approx(0.2)}
    with pytest.raises(ValidationError, match="packet_loss needs probability"):
        event(at=1, link_fault={"kind": "packet_loss"})
    with pytest.raises(ValidationError, match="std does not apply to disconnect"):
        event(at=1, link_fault={"kind": "disconnect", "params": {"std": 0.1}})
    with pytest.raises(ValidationError, match=r"probability is a number in \(0, 1\]"):
        event(at=1, link_fault={"kind": "corrupt", "params": {"probability": 2}})
    assert event(at=1, clear_link_fault={}).action_spec.kind is None


def test_a_thruster_id_may_be_written_as_a_number() -> None:
    assert event(at=1, restore_thruster={"thruster": 3}).action_spec.thruster == "3"
    with pytest.raises(ValidationError):
        event(at=1, restore_thruster={"thruster": True})
