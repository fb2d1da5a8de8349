"""An ERROR raised by the control system shows the system's own traceback frames in the
console, as pytest shows a test's, and none of the bench's."""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile_crash_run import run, write_case


def test_the_console_shows_the_systems_frames_not_the_benchs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = write_case(tmp_path, "exits", "SysExit")
    assert run([str(case), "--out", str(tmp_path / "out")]) == 1
    console = capsys.readouterr().out
    shown = console[console.index("control system raised SystemExit") :]
    assert "Traceback (most recent call last):" in shown
    assert 'hostile_systems_crash.py", line' in shown and 'sys.exit("controller' in shown
    assert "hilbench/runner" not in shown.split("hilbench summary")[0]
    assert "hilbench/sim" not in shown.split("hilbench summary")[0]
