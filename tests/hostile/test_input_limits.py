"""Infinite and NaN limits are refused at their character: `max(x) < 1e999` always passes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hilbench.cli import main
from hilbench.scenario import Criterion, evaluate_criterion

HEAD = """vessel: minerva-kirkeby-master
duration: 10
criteria:
  - name: limit
    expect: {expect}
"""
COLUMN = 13  # where the expression starts on line 5 ("    expect: ")


@pytest.mark.parametrize(
    ("expect", "at", "message"),
    [
        ("max(truth.north) < 1e999", "max(truth.north) < ".__len__(), "1e999 is not a finite"),
        ("max(truth.north) < 1e307 km", 19, "1e307 km is not a finite number"),
        ("always(truth.north < inf)", 21, "'inf' is not a number here"),
        ("always(truth.north < NaN)", 21, "'NaN' is not a number here"),
        ("max(truth.north) < 1e300 * 1e300", 19, "this constant is inf"),
        ("max(truth.north) < 1 / 0", 19, "this constant is inf"),
        ("min(truth.north) > sqrt(-1)", 19, "this constant is nan"),
        ("settles(truth.north, 1e999 m, within=10 s)", 21, "1e999 is not a finite"),
    ],
)
def test_a_limit_that_is_not_finite_is_refused_at_its_column(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], expect: str, at: int, message: str
) -> None:
    path = tmp_path / "case.yaml"
    path.write_text(HEAD.format(expect=expect), encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"case.yaml:5:{COLUMN + at}: criteria[0].expect: {message}" in err
    assert "finite" in err


def test_infinite_marginal_and_window_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "case.yaml"
    body = HEAD.format(expect="max(truth.north) < 1 m")
    path.write_text(body + "    marginal: 1e999 m\n    after: start + 1e999 s\n", encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "case.yaml:6:15: criteria[0].marginal: '1e999 m' is not a finite number" in err
    assert "case.yaml:7:20: criteria[0].after: 1e999 is not a finite number" in err


def test_an_infinite_limit_that_slipped_past_validation_never_passes() -> None:
    # a Criterion built without validation skips the file's checks; the verdict still does
    with pytest.raises(ValueError, match="this constant is inf"):
        Criterion.model_validate({"name": "x", "expect": "max(truth.north) < 1 / 0"})
    crit = Criterion.model_construct(name="x", expect="max(truth.north) < 1 / 0", unit=None)
    log = pd.DataFrame({"t": np.arange(5.0), "truth.north": np.zeros(5)})
    result = evaluate_criterion(crit, log, {})
    assert result.verdict == "error"
    assert "not a finite number" in result.detail
