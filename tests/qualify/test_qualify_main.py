"""`hilbench qualify` checks the unmodified reference first: a failing item aborts, a skipped
one (an ArduSub case without a binary) is left out; the last line is the score."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.qualify import run


def _fake_program(baseline: dict[str, str], per_mutant: dict[str, str]):
    def program(paths, out: Path, args, mutant, stop_first, seed_index=0):
        return dict(baseline if mutant is None else per_mutant)

    return program


def test_skipped_items_are_left_out_and_the_score_is_the_last_line(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    baseline = {"a": "passed", "b": "passed", "sitl": "skipped"}
    monkeypatch.setattr(
        run,
        "_run_program",
        _fake_program(baseline, {"a": "failed", "b": "passed", "sitl": "skipped"}),
    )
    argv = ["testcases", "--mutants", "gain-sign-error,degrees-for-radians", "--out", str(tmp_path)]
    assert run.qualify_main(argv) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert "left out, skipped here: sitl" in "\n".join(out)
    assert out[-1] == "qualify_score 2/2"
    assert (tmp_path / "qualify.json").is_file() and (tmp_path / "qualify.html").is_file()


def test_a_failing_reference_aborts_with_the_items_named(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    baseline = {"a": "passed", "b": "failed", "c": "error"}
    monkeypatch.setattr(run, "_run_program", _fake_program(baseline, {}))
    assert run.qualify_main(["testcases", "--out", str(tmp_path)]) == 2
    assert "does not pass 2 item(s): b, c" in capsys.readouterr().err


def test_catch_margins_read_the_failing_criteria_of_a_record(tmp_path: Path) -> None:
    import json

    items = [
        {
            "id": "near",
            "status": "failed",
            "criteria": [
                {"verdict": "fail", "measured": 3.06, "limit": 3.0},
                {"verdict": "pass", "measured": 0.1, "limit": 3.0},
            ],
        },
        {
            "id": "never",
            "status": "failed",
            "criteria": [
                {"verdict": "fail", "measured": None, "limit": 10.0},
                {"verdict": "fail", "measured": 4.0, "limit": 3.0},
            ],
        },
        {"id": "ok", "status": "passed", "criteria": []},
    ]
    (tmp_path / "record.json").write_text(json.dumps({"items": items}), encoding="utf-8")
    margins = run.catch_margins(tmp_path)
    assert margins["near"] == pytest.approx(0.02)
    assert margins["never"] is None and "ok" not in margins


def test_qualify_s_passes_are_the_seed_indices_of_hilbench_run_seeds() -> None:
    assert run.seed_list(1) == [0]
    assert run.seed_list(3) == [0, 1, 2]
    assert [run.seed_label(k) for k in range(3)] == ["case", "case+1000", "case+2000"]
