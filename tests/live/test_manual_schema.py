"""The `manual:` field: declared actions, what the page may change, the event each use becomes."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from pydantic import ValidationError

from hilbench.scenario import TestCase, load_testcases
from hilbench.scenario.manual import ManualAction
from hilbench.yamlload import InputError

HERE = Path(__file__).parent


def _case(**extra: Any) -> TestCase:
    data: dict[str, Any] = {"vessel": "minerva-kirkeby-master", "duration": 10}
    data.update(extra)
    return TestCase.model_validate(data)


def test_the_shipped_example_declares_four_actions() -> None:
    case = load_testcases(HERE / "live-station.yaml")[0]
    assert [m.name for m in case.manual] == [
        "freeze_hipap",
        "lose_thruster",
        "move",
        "more_current",
    ]
    assert [m.action for m in case.manual] == [
        "sensor_fault",
        "thruster_failure",
        "command",
        "environment",
    ]
    assert case.manual[2].defaults() == {"setpoint.north": 2.0, "setpoint.east": 1.0}


def test_a_use_becomes_an_at_event_with_the_forms_values() -> None:
    move = ManualAction.model_validate(
        {
            "name": "move",
            "command": {"setpoint": {"north": 2, "east": 1}},
            "editable": ["setpoint.north"],
        }
    )
    ev = move.event_at(12.5, "move_2", {"setpoint.north": 7})
    assert (ev.name, ev.at, ev.action) == ("move_2", 12.5, "command")
    assert ev.command is not None and ev.command.setpoint is not None
    assert (ev.command.setpoint.north, ev.command.setpoint.east) == (7.0, 1.0)
    assert move.command is not None and move.command.setpoint is not None
    assert move.command.setpoint.north == 2.0  # the declaration is unchanged


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"setpoint.east": 3}, "not an editable field"),
        ({"setpoint.north": 1e12}, "less than or equal"),  # the schema's own bound
        ({"setpoint.north": "x" * 500}, "at most 200 characters"),
        ({"setpoint.north": [1, 2]}, "a number or a text"),
    ],
)
def test_the_page_may_change_only_editable_fields_within_the_schema(
    values: dict[str, Any], message: str
) -> None:
    move = ManualAction.model_validate(
        {"name": "move", "command": {"setpoint": {"north": 2}}, "editable": ["setpoint.north"]}
    )
    with pytest.raises(ValueError, match=message):
        move.event_at(1.0, "move", values)


@pytest.mark.parametrize(
    ("manual", "message"),
    [
        ([{"name": "a"}], "exactly one action"),
        (
            [{"name": "a", "power": "trip", "sensor_fault": {"sensor": "hipap", "kind": "freeze"}}],
            "exactly one action",
        ),
        ([{"name": "a", "at": 3, "power": "trip"}], "at: does not go with a manual action"),
        ([{"name": "a", "power": "trip", "editable": ["setpoint.north"]}], "not a field"),
        ([{"name": "a", "power": "trip"}, {"name": "a", "power": "restore"}], "unique"),
        ([{"name": "bad name", "power": "trip"}], "pattern"),
    ],
)
def test_bad_declarations_are_refused(manual: list[dict[str, Any]], message: str) -> None:
    with pytest.raises(ValidationError, match=message):
        _case(manual=manual)


def test_events_may_be_named_as_manual_actions() -> None:
    # a recorded session's events are named after the actions they came from
    events = [{"name": "trip", "at": 1, "power": "trip"}]
    case = _case(events=events, manual=[{"name": "trip", "power": "trip"}])
    assert case.event_names == ["trip"]


def test_a_bad_declaration_names_its_line(tmp_path: Path) -> None:
    f = tmp_path / "c.yaml"
    f.write_text(
        "vessel: minerva-kirkeby-master\nduration: 10\nmanual:\n"
        "  - name: freeze\n    sensor_fault: {sensor: hipap, kind: bias}\n"
    )
    with pytest.raises(InputError) as info:
        load_testcases(f)
    text = str(info.value)
    assert "c.yaml:4" in text or "c.yaml:5" in text
    assert "bias needs value" in text


def test_a_button_naming_a_sensor_the_vessel_lacks_is_refused_before_the_run(
    tmp_path: Path,
) -> None:
    from hilbench.sim.build import build_simulation

    f = tmp_path / "c.yaml"
    f.write_text(
        "vessel: minerva-kirkeby-master\nduration: 10\nmanual:\n"
        "  - name: freeze\n    sensor_fault: {sensor: hipap9, kind: freeze}\n"
    )
    (case,) = load_testcases(f)
    with pytest.raises(InputError) as info:
        build_simulation(case, case.seed)
    assert str(info.value).startswith(f"{f}:5:")
    assert "manual[0].sensor_fault: unknown sensor 'hipap9'; known sensors are hipap" in str(
        info.value
    )
