"""The bounds and the containment of `extends:` refuse nothing the project ships: every test
case of testcases/ (which extend _minerva.yaml and _minerva-dp.yaml) still validates."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.scenario import load_testcases
from hilbench.scenario.bounds import MAX_LOG_ROWS, MAX_STEPS, effective_timing

TESTCASES = Path(__file__).parents[2] / "testcases"


def test_hilbench_validate_accepts_the_shipped_testcases(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(TESTCASES.parent)
    assert main(["validate", "testcases/"]) == 0, capsys.readouterr().err
    assert "testcases/: valid" in capsys.readouterr().out


def test_the_shipped_testcases_stay_well_inside_the_bounds() -> None:
    cases = load_testcases(TESTCASES)
    assert len(cases) > 30
    for case in cases:
        step, _, log_period = effective_timing(case)
        assert case.duration / step < MAX_STEPS / 100, case.id
        assert case.duration / log_period < MAX_LOG_ROWS / 100, case.id
