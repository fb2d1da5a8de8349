"""`hilbench fmu scenario`/`export` on bad input: a message and exit 2, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.cli import main

CASE = """\
id: one-fault
vessel: minerva-kirkeby-master
environment: {seabed: {depth: 150}}
initial: {depth: 100}
duration: 20 s
events:
  - {name: freeze, at: 5 s, sensor_fault: {sensor: hipap, kind: freeze, duration: 5 s}}
"""


def test_scenario_out_in_a_folder_not_made_yet_is_written(tmp_path: Path) -> None:
    case = tmp_path / "c.yaml"
    case.write_text(CASE)
    out = tmp_path / "out" / "deeper" / "c.json"
    assert main(["fmu", "scenario", str(case), "--out", str(out)]) == 0
    assert '"events"' in out.read_text()


def test_scenario_out_that_cannot_be_written_is_a_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = tmp_path / "c.yaml"
    case.write_text(CASE)
    (tmp_path / "afile").write_text("")
    assert main(["fmu", "scenario", str(case), "--out", str(tmp_path / "afile" / "c.json")]) == 2
    assert "cannot write" in capsys.readouterr().err


def test_a_typo_in_the_case_is_a_usage_error_at_its_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = tmp_path / "c.yaml"
    case.write_text(CASE.replace("duration: 20 s", "duraton: 20 s"))
    assert main(["fmu", "scenario", str(case)]) == 2
    assert f"{case}:5:1: duraton: unknown key" in capsys.readouterr().err


@pytest.mark.parametrize("step", ["-1", "0", "nan"])
def test_system_refuses_a_base_step_that_is_not_positive(
    step: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fmu = tmp_path / "v.fmu"
    fmu.write_bytes(b"")  # never opened: the step is checked first
    out = tmp_path / "s.xml"
    assert main(["fmu", "system", f"vessel={fmu}", "--step", step, "--out", str(out)]) == 2
    assert "a base step of more than 0 s" in capsys.readouterr().err and not out.exists()
