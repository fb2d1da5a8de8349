"""`hilbench seeds` on bad options: a message and exit 2, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.qualify.seeds import seeds_main
from hilbench.runner.record import RunRecord


@pytest.mark.parametrize(("option", "value"), [("--seeds", "0"), ("--margin", "-1")])
def test_a_count_or_margin_out_of_range_is_refused(
    option: str, value: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        seeds_main(["somewhere", option, value])
    assert exc.value.code == 2
    assert f"argument {option}" in capsys.readouterr().err


def test_markdown_into_a_folder_not_made_yet_is_written(tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    record = RunRecord(run_id="run", started="2026-12-20T00:00:00+00:00")
    (run / "record.json").write_text(record.model_dump_json())
    out = tmp_path / "deeper" / "table.md"
    assert seeds_main(["--record", str(run), "--markdown", str(out)]) == 0
    assert out.read_text().startswith("| case | criterion |")


def test_markdown_that_cannot_be_written_is_a_usage_error(tmp_path: Path, capsys) -> None:
    run = tmp_path / "run"
    run.mkdir()
    record = RunRecord(run_id="run", started="2026-12-20T00:00:00+00:00")
    (run / "record.json").write_text(record.model_dump_json())
    (tmp_path / "afile").write_text("")
    assert seeds_main(["--record", str(run), "--markdown", str(tmp_path / "afile" / "t.md")]) == 2
    assert "cannot write" in capsys.readouterr().err
