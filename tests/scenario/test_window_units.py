from pathlib import Path

import pytest

from hilbench.scenario import load_testcases
from hilbench.yamlload import InputError

CASE = """id: w
vessel: minerva-kirkeby-master
duration: 60 s
events:
  - {name: go, at: 10 s, command: {mode: dp}}
criteria:
  - name: c
    expect: max(truth.down) < 200 m
    after: go + 20 {unit}
"""


@pytest.mark.parametrize("unit", ["km", "m", "deg"])
def test_a_window_with_a_length_or_angle_for_a_time_is_refused_at_its_column(
    tmp_path: Path, unit: str
) -> None:
    f = tmp_path / "w.yaml"
    f.write_text(CASE.replace("{unit}", unit))
    with pytest.raises(
        InputError, match=rf"w.yaml:9:\d+: criteria\[0\]\.after: '20 {unit}' is not a time"
    ):
        load_testcases(f)


def test_time_units_in_a_window_are_accepted(tmp_path: Path) -> None:
    f = tmp_path / "w.yaml"
    f.write_text(CASE.replace("{unit}", "s").replace("go + 20 s", "go + 0.5 min"))
    (case,) = load_testcases(f)
    assert case.criteria[0].after == "go + 0.5 min"
