"""The bounds of hilbench/scenario/bounds.py: their figures, and the defaults they assume."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.printable import first_unsafe, visible
from hilbench.scenario import bounds
from hilbench.scenario.merge import project_root
from hilbench.scenario.units import UnitError, convert, parse_si
from hilbench.sim.build import DEFAULT_CONTROL_PERIOD
from hilbench.vessel.plant import DEFAULT_STEP


def test_the_bounds_assume_the_benchs_own_defaults() -> None:
    # the step and log-row counts of a case that gives no step use these
    assert bounds.BENCH_STEP == DEFAULT_STEP
    assert bounds.BENCH_CONTROL_PERIOD == DEFAULT_CONTROL_PERIOD


def test_the_documented_figures() -> None:
    assert bounds.MAX_DURATION == 604800.0  # 7 x 24 x 3600 s
    # 7 days fit at the default step, not at the finest one
    assert bounds.MAX_DURATION / bounds.BENCH_STEP < bounds.MAX_STEPS
    assert bounds.MAX_DURATION / bounds.MIN_STEP > bounds.MAX_STEPS
    # an 8-hour soak logs at the default period within the rows; 7 days need >= 0.61 s
    assert 8 * 3600 / bounds.BENCH_CONTROL_PERIOD < bounds.MAX_LOG_ROWS
    assert bounds.MAX_DURATION / 0.61 < bounds.MAX_LOG_ROWS < bounds.MAX_DURATION / 0.6


@pytest.mark.parametrize("text", ["1e999", "1e999 s", "1e307 km", "-1e999"])
def test_a_number_too_large_for_a_float_is_refused_with_or_without_unit(text: str) -> None:
    with pytest.raises(UnitError, match="not a finite number"):
        convert(text, "m")
    with pytest.raises(UnitError, match="not a finite number"):
        parse_si(text)


def test_an_integer_too_large_for_a_float_is_refused() -> None:
    with pytest.raises(UnitError, match="a number of 400 digits is not a finite number"):
        convert(10**399, "s")
    assert convert(10**20, "s") == 1e20  # large but finite: the field's own bound decides


def test_project_root_is_the_nearest_marker_else_the_folder_given(tmp_path: Path) -> None:
    deep = tmp_path / "a" / "b"
    deep.mkdir(parents=True)
    case = deep / "c.yaml"
    assert project_root(case, given=tmp_path / "a") == (tmp_path / "a").resolve()
    assert project_root(case, given=case) == deep.resolve()
    (tmp_path / "a" / "pyproject.toml").write_text("")
    assert project_root(case, given=deep) == (tmp_path / "a").resolve()
    (deep / ".git").mkdir()
    assert project_root(case) == deep.resolve()


def test_visible_escapes_controls_and_bidi_but_keeps_tab_newline_and_other_text() -> None:
    assert visible("a\tb\nc") == "a\tb\nc"
    assert visible("\x00\x1b\r\x7f\x85") == "\\x00\\x1b\\x0d\\x7f\\x85"
    assert visible("\u202a\u202e\u2066\u2069\u200f") == "\\u202a\\u202e\\u2066\\u2069\\u200f"
    assert visible("Ålesund 5° ±0.1 m → ok") == "Ålesund 5° ±0.1 m → ok"
    assert first_unsafe("ok\u2067x\x00") == "\\u2067"
