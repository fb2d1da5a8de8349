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


def test_a_session_recorded_outside_the_case_s_project_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # the recorded case finds its fixtures through the project: outside it, it would not run
    project = tmp_path / "project"
    (project / "cases").mkdir(parents=True)
    (project / "hilbench.toml").write_text("# a project\n")
    case = project / "cases" / "live-station.yaml"
    case.write_text(
        "id: live-station\nvessel: minerva-kirkeby-master\nenvironment: {seabed: {depth: 150}}\n"
        "initial: {depth: 100}\nduration: 10 s\n"
    )
    outside = tmp_path / "elsewhere" / "session.yaml"
    out = tmp_path / "run"
    args = ["run", str(case), "--live", "--record-case", str(outside), "--out", str(out)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert f"--record-case {outside}: outside the case's project {project}" in err
    assert not out.exists() and not outside.exists()
