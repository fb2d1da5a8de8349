"""Options of the live console given without --live are refused, not silently ignored."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.cli import main

HERE = Path(__file__).parent


@pytest.mark.parametrize("option", [["--record-case", "x.yaml"], ["--paused"]])
def test_a_live_option_without_live_is_a_usage_error(
    option: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    args = ["run", str(HERE / "live-station.yaml"), "--out", str(out), *option]
    assert main(args) == 2
    assert "need --live" in capsys.readouterr().err
    assert not out.exists() and not (tmp_path / "x.yaml").exists()
