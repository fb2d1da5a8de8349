"""Test cases that ask for more than the bench can run are refused by `hilbench validate`
(exit 2) at their line, with the bound, before anything runs (hilbench/scenario/bounds.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.scenario import bounds

HEAD = "vessel: minerva-kirkeby-master\n"  # line 1; the field under test is on line 2


def validate(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(["validate", str(path)])
    return code, capsys.readouterr().err


def refused(tmp_path: Path, capsys: pytest.CaptureFixture[str], body: str) -> str:
    path = tmp_path / "case.yaml"
    path.write_text(HEAD + body, encoding="utf-8")
    code, err = validate(path, capsys)
    assert code == 2, err
    assert "Traceback" not in err
    return err


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        # 1e308 validated before, then an OverflowError counting steps; 1e9 s ran for ever
        ("duration: 1e308\n", "case.yaml:2:11: duration: 1e+308 s is longer than 7 days"),
        ("duration: 1e9 s\n", "case.yaml:2:11: duration: 1e+09 s is longer than 7 days"),
        ("duration: 1e999\n", "case.yaml:2:11: duration: '1e999' is not a finite number"),
        ("duration: .inf\n", "case.yaml:2:11: duration: inf is not a finite number"),
        ("duration: 1" + "0" * 400 + "\n", "duration: a number of 401 digits is not a finite"),
        ("duration: 10\nstep: 1e-12\n", "case.yaml:3:7: step: 1e-12 s is shorter than 0.0001 s"),
        (
            "duration: 10\ncontrol_period: 1e-9\n",
            "case.yaml:3:17: control_period: 1e-09 s is shorter than 0.0001 s",
        ),
        (
            "duration: 60\nlog_period: 120\n",
            "case.yaml:3:13: log_period: 120 s is longer than the test (60 s)",
        ),
        ("duration: 60\nstep: 61\n", "case.yaml:3:7: step: 61 s is longer than the test (60 s)"),
        (
            "duration: 10\nevents:\n  - {when: truth.down > 1, delay: 1e9, power: trip}\n",
            "case.yaml:4:35: events[0].delay: 1e+09 s is longer than the test (10 s)",
        ),
        # the plant overflows to NaN long before these: nothing would be tested
        (
            "duration: 10\ninitial: {north: 1e308}\n",
            "case.yaml:3:18: initial.north: Input should be less than or equal to 1000000",
        ),
        (
            "duration: 10\ninitial: {r: -1e9}\n",
            "case.yaml:3:14: initial.r: Input should be greater than or equal to -360",
        ),
        (
            "duration: 10\nevents:\n  - {at: 1, command: {setpoint: {depth: 1e300}}}\n",
            "events[0].command.setpoint.depth: Input should be less than or equal to 12000",
        ),
    ],
)
def test_a_single_field_out_of_bounds_is_refused_at_its_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], body: str, expected: str
) -> None:
    assert expected in refused(tmp_path, capsys, body)


def test_too_many_plant_steps_are_refused_at_the_step(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # 6 days at a 1 ms step, 10 steps per control period: each field is within its own
    # bound, together they are 5.2e8 steps, 26 times MAX_STEPS
    err = refused(tmp_path, capsys, "duration: 144 h\nstep: 0.001\nlog_period: 10\n")
    assert (
        "case.yaml:3:7: step: 518400 s at a step of 0.001 s is 518400000 plant steps; "
        f"an item may take at most {bounds.MAX_STEPS}"
    ) in err


def test_the_default_step_counts_too(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # the finest step: 1e-4 s, for 7 days is 6e9 steps; at the bench's 0.05 s, 7 days passes
    err = refused(tmp_path, capsys, "duration: 168 h\nstep: 0.0001\nlog_period: 1\n")
    assert "6048000000 plant steps" in err
    path = tmp_path / "ok.yaml"
    path.write_text(HEAD + "duration: 168 h\nlog_period: 1\n", encoding="utf-8")
    from hilbench.scenario import validate_paths

    assert validate_paths([path]) == []  # 1.2e7 steps, 604800 rows


def test_too_many_log_rows_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # 3 days logged at the default 0.1 s: 2.6e6 rows of ~2.3 KB each
    err = refused(tmp_path, capsys, "duration: 72 h\n")
    assert (
        "case.yaml:2:11: duration: 259200 s logged every 0.1 s is 2592000 log rows; an "
        f"item's log may hold at most {bounds.MAX_LOG_ROWS}"
    ) in err


def test_absurd_numbers_of_events_criteria_and_matrix_items_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    assert (bounds.MAX_EVENTS, bounds.MAX_CRITERIA) == (10_000, 1_000)  # docs/testcases.md
    # smaller bounds for the test: parsing 10001 events of YAML alone takes seconds
    monkeypatch.setattr(bounds, "MAX_EVENTS", 40)
    monkeypatch.setattr(bounds, "MAX_CRITERIA", 20)
    n_events = bounds.MAX_EVENTS + 1
    events = "".join("  - {at: 1, power: trip}\n" for _ in range(n_events))
    err = refused(tmp_path, capsys, f"duration: 10\nevents:\n{events}")
    assert f"case.yaml:4:3: events: {n_events} events; a test case may have at most" in err
    n_crit = bounds.MAX_CRITERIA + 1
    crit = "".join(f"  - {{name: c{i}, expect: max(t) < 1}}\n" for i in range(n_crit))
    err = refused(tmp_path, capsys, f"duration: 10\ncriteria:\n{crit}")
    assert f"case.yaml:4:3: criteria: {n_crit} criteria; a test case may have at most" in err
    # 5 parameters of 10 values: 100000 items, refused before any is made
    matrix = "".join(f"  p{k}: [{', '.join(str(v) for v in range(10))}]\n" for k in range(5))
    uses = " ".join(f"${{p{k}}}" for k in range(5))
    err = refused(tmp_path, capsys, f"duration: 10\ntitle: {uses}\nmatrix:\n{matrix}")
    assert (
        "case.yaml:5:3: matrix: 100000 items; one file may expand into at most "
        f"{bounds.MAX_MATRIX_ITEMS}"
    ) in err


def test_a_huge_seed_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    err = refused(tmp_path, capsys, "duration: 10\nseed: 99999999999999999999\n")
    assert "case.yaml:3:7: seed: Input should be less than or equal to 9223372036854775807" in err
    err = refused(tmp_path, capsys, "duration: 10\nseed: " + "9" * 5000 + "\n")
    assert "case.yaml: a value that cannot be read: Exceeds the limit (4300 digits)" in err
    err = refused(tmp_path, capsys, "duration: 10\ntitle: 2026-13-01\n")  # a date, once read
    assert "case.yaml: a value that cannot be read: month must be in 1..12" in err
