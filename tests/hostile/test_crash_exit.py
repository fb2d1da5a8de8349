"""A control system that ends its process (os._exit, sys.exit, KeyboardInterrupt) is its
item's ERROR with the reason; the run goes on and records every item."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hostile_crash_run import items, run, write_case


@pytest.fixture(scope="module")
def exits(tmp_path_factory: pytest.TempPathFactory) -> tuple[int, dict[str, dict[str, Any]], Path]:
    cases = tmp_path_factory.mktemp("cases")
    write_case(cases, "a-before")
    write_case(cases, "b-os-exit", "OsExit")
    write_case(cases, "c-sys-exit", "SysExit")
    write_case(cases, "d-keyboard-interrupt", "RaisesKeyboardInterrupt")
    write_case(cases, "e-after")
    out = tmp_path_factory.mktemp("exits-out") / "out"
    code = run([str(cases), "--out", str(out)], report=True)
    return code, items(out), out


def test_os_exit_in_step_is_an_error_naming_the_exit_status(exits: Any) -> None:
    _, got, _ = exits
    item = got["b-os-exit"]
    assert item["status"] == "error"
    assert item["reason"].startswith("crashed: the process running the item exited with status 3")
    assert (got["a-before"]["status"], got["e-after"]["status"]) == ("passed", "passed")


def test_sys_exit_in_step_is_an_error_of_the_control_system(exits: Any) -> None:
    _, got, _ = exits
    item = got["c-sys-exit"]
    assert item["status"] == "error"
    assert "SystemExit: controller shutting down" in item["reason"]
    assert "hostile_systems_crash.py" in item["traceback"]


def test_keyboard_interrupt_from_the_system_is_its_error_not_the_runs(exits: Any) -> None:
    code, got, _ = exits
    assert got["d-keyboard-interrupt"]["status"] == "error"
    assert "KeyboardInterrupt" in got["d-keyboard-interrupt"]["reason"]
    assert code == 1  # failures or errors; 3 would say the run was interrupted
    assert got["e-after"]["status"] == "passed" and got["e-after"]["sim_time"] == 2.0


def test_the_errors_are_counted_in_the_report_and_the_run_is_not_shown_clean(
    exits: Any,
) -> None:
    _, _, out = exits
    page = (out / "index.html").read_text()
    assert "Not a complete run: 3 item(s) in error and 0 not run" in page
    assert page.count('class="status s-error"') >= 6  # summary row and heading, 3 items
