"""A run's program file takes every phase `hilbench run --phase` and the package know."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.runner.program import load_program
from hilbench.runner.record import PHASES
from hilbench.yamlload import InputError


@pytest.mark.parametrize("phase", PHASES)
def test_every_package_phase_is_a_program_phase(tmp_path: Path, phase: str) -> None:
    path = tmp_path / "program.yaml"
    path.write_text(f"title: t\nphase: {phase}\n", encoding="utf-8")
    assert load_program(path).phase == phase


def test_an_unknown_phase_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "program.yaml"
    path.write_text("title: t\nphase: sea trial\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"program.yaml:2:\d+: phase"):
        load_program(path)
