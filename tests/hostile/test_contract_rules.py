"""The contract's rules (hilbench.control.contract), and the wire's decoder applying the very
same ones: what a system may send, and the words for what it may not."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest

from hilbench.control.contract import (
    ContractError,
    ControlOutput,
    ControlStatus,
    checked_commands,
    checked_output,
    checked_status,
    raised_text,
)
from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.operator import status_from_json, status_to_json

IDS = ["1", "2", "3"]


@pytest.mark.parametrize(
    ("commands", "message"),
    [
        ({"x1": 0.1, "x2": 0.1}, "unknown thrusters 'x1', 'x2' (the vessel's thrusters are "
         "'1', '2', '3')"),
        ({1: 0.1}, "unknown thrusters 1 (the vessel's thrusters are '1', '2', '3'; ids are text)"),
        ({"1": "0.5"}, "thruster '1' command '0.5' (str), not a number"),
        ({"1": None}, "thruster '1' command None, not a number"),
        ({"1": True}, "thruster '1' command True (bool), not a number"),
        ({"1": np.array([0.5])}, "thruster '1' command array([0.5]) (ndarray), not a number"),
        ({"1": math.nan}, "thruster '1' command nan (float), not a finite number"),
        ({"1": -math.inf}, "thruster '1' command -inf (float), not a finite number"),
        ({"1": 10**400}, "a number too large for a float"),
        ([0.1, 0.2, 0.3], "thruster_commands [0.1, 0.2, 0.3] (list), not a dict"),
        (None, "thruster_commands None, not a dict of thruster id -> number"),
    ],
)  # fmt: skip
def test_wrong_thruster_commands_are_refused_in_words(commands: Any, message: str) -> None:
    with pytest.raises(ContractError, match=r"^control system sent ") as info:
        checked_commands(commands, IDS)
    assert message in str(info.value)


def test_commands_may_leave_thrusters_out_and_use_any_real_number_type() -> None:
    commands = {"1": np.float32(0.5), "3": np.int64(-1), "2": 3.0}  # 3.0: the thruster saturates
    assert checked_commands(commands, IDS) == {"1": 0.5, "3": -1.0, "2": 3.0}
    assert checked_commands({}, IDS) == {}  # none: every thruster gets 0


def test_not_available_is_nan_or_none_and_is_kept_as_nan() -> None:
    status = ControlStatus(
        "dp", [None, 1, 2.0, np.float32(3), math.nan, 0], np.zeros(6, dtype=int),
        {"lost": np.bool_(True)}, {"q": None, "r": math.nan, "n": 2},
    )  # fmt: skip
    checked = checked_status(status)
    assert np.array_equal(checked.eta_hat, [math.nan, 1, 2, 3, math.nan, 0], equal_nan=True)
    assert checked.nu_hat.dtype == float and checked.alarms == {"lost": True}
    assert math.isnan(checked.signals["q"]) and math.isnan(checked.signals["r"])
    assert checked.signals["n"] == 2.0 and type(checked.signals["n"]) is float
    assert checked_status(checked) is checked  # checked once: the loop's second look is free


@pytest.mark.parametrize(
    ("status", "message"),
    [
        (None, "status None, not a ControlStatus"),
        ({"mode": "dp"}, "status {'mode': 'dp'} (dict), not a ControlStatus"),
        (ControlStatus(mode=None), "status.mode None, not text"),  # type: ignore[arg-type]
        (ControlStatus(mode="x" * 201), "not text of at most 200 characters"),
        (ControlStatus(eta_hat=np.zeros(7)), "status.eta_hat array([0., 0., 0., 0., 0., 0., 0.]) "
         "(ndarray), not 6 numbers"),
        (ControlStatus(eta_hat=[0, 0, "1", 0, 0, 0]), "status.eta_hat[2] '1' (str), not a number"),
        (ControlStatus(nu_hat=[0, 0, 0, math.inf, 0, 0]), "status.nu_hat[3] inf (float), not a "
         "finite number (NaN or None says 'not available')"),
        (ControlStatus(eta_hat=[True] * 6), "status.eta_hat[0] True (bool), not a number"),
        (ControlStatus(alarms={"lost": 1}), "status.alarms['lost'] 1 (int), not True or False"),
        (ControlStatus(alarms={"lost": None}), "status.alarms['lost'] None, not True or False"),
        (ControlStatus(alarms=[]), "status.alarms [] (list), not a dict"),  # type: ignore[arg-type]
        (ControlStatus(signals={"s": "on"}), "status.signals['s'] 'on' (str), not a number"),
        (ControlStatus(signals={"s": -math.inf}), "status.signals['s'] -inf (float), not a finite"),
        (ControlStatus(signals={3: 1.0}), "a status.signals name 3 (int), not text"),  # type: ignore[dict-item]
        (ControlStatus(signals={f"s{i}": 0.0 for i in range(1001)}), "1001 status.signals, more "
         "than 1000"),
    ],
)  # fmt: skip
def test_a_wrong_status_is_refused_in_words(status: Any, message: str) -> None:
    with pytest.raises(ContractError, match=r"^control system sent ") as info:
        checked_status(status)
    assert message in str(info.value)


def test_step_must_return_a_control_output_and_its_commands_are_checked_first() -> None:
    with pytest.raises(ContractError, match="sent None from step"):
        checked_output(None, IDS)
    with pytest.raises(ContractError, match="thruster '1'"):
        checked_output(ControlOutput({"1": None}, None), IDS)  # type: ignore[arg-type]


def test_a_raise_is_named_with_its_message_bounded() -> None:
    assert raised_text(SystemExit(3)) == "control system raised SystemExit: 3"
    assert raised_text(KeyError("kp"), "reset()") == "control system reset() raised KeyError: 'kp'"
    assert len(raised_text(ValueError("x" * 10_000))) < 600


def _through_the_wire(status: ControlStatus) -> ControlStatus:
    line = json.dumps(status_to_json(7, checked_status(status)), allow_nan=False)
    return status_from_json(json.loads(line))


def test_not_available_crosses_the_wire_as_null_and_comes_back_nan() -> None:
    status = ControlStatus("dp", [math.nan] * 6, [0.5] * 6, {"a": False}, {"q": None, "r": 1.5})
    back = _through_the_wire(status)
    assert np.isnan(back.eta_hat).all() and back.nu_hat.tolist() == [0.5] * 6
    assert math.isnan(back.signals["q"]) and back.signals["r"] == 1.5


@pytest.mark.parametrize(
    "fields",
    [
        {"mode": 3},
        {"eta_hat": [0, 0, "abc", 0, 0, 0]},
        {"eta_hat": [0, 0, 0]},
        {"nu_hat": None},
        {"alarms": {"lost": 1}},
        {"alarms": []},
        {"signals": {"s": "on"}},
        {"signals": {"s": True}},
        {"signals": {"s": 10**400}},
    ],
)
def test_a_foreign_systems_status_line_is_judged_by_the_same_rules_in_the_same_words(
    fields: dict[str, Any],
) -> None:
    line = {"type": "status", "step": 0, "mode": "dp", "eta_hat": [0.0] * 6, "nu_hat": [0.0] * 6,
            "alarms": {}, "signals": {}, **fields}  # fmt: skip
    with pytest.raises(ContractError) as in_process:
        checked_status(ControlStatus(**{k: line[k] for k in ControlStatus.__dataclass_fields__}))
    with pytest.raises(ContractError) as wire:
        status_from_json(line)
    assert str(wire.value) == str(in_process.value)
    assert isinstance(wire.value, ProtocolError)  # and still the decoder's own error type
