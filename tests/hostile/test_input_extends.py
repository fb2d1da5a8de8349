"""`extends:` reaches only test cases inside the project, and never shows what it refused.

The project is the nearest folder above the test case holding hilbench.toml, pyproject.toml
or .git (here: hilbench.toml in tmp_path/project), else the folder named on the command line.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.scenario import load_testcases

SECRET = "root: x:0:0:root:/root:/bin/bash\napi_token: hunter2-s3cr3t\n"
CASE = "vessel: minerva-kirkeby-master\nduration: 10\n"


@pytest.fixture
def project(tmp_path: Path) -> Path:
    (tmp_path / "secret.yaml").write_text(SECRET, encoding="utf-8")  # outside the project
    top = tmp_path / "project"
    (top / "testcases" / "sub").mkdir(parents=True)
    (top / "bases").mkdir()
    (top / "hilbench.toml").write_text("", encoding="utf-8")
    (top / "bases" / "_base.yaml").write_text(CASE, encoding="utf-8")
    (top / "notes.yaml").write_text(SECRET, encoding="utf-8")  # inside, not a test case
    return top


def validate(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(["validate", str(path)])
    return code, capsys.readouterr().err


def write(project: Path, extends: str) -> Path:
    path = project / "testcases" / "sub" / "case.yaml"
    path.write_text(f"title: a child\nextends: {extends}\n", encoding="utf-8")
    return path


def test_a_base_anywhere_in_the_project_is_merged(project: Path) -> None:
    [case] = load_testcases(write(project, "../../bases/_base.yaml"))
    assert (case.title, case.duration) == ("a child", 10.0)


@pytest.mark.parametrize(
    "extends",
    [
        "/etc/passwd",
        "/etc/hostname.yaml",
        "../../../secret.yaml",
        "../../../../../../../../../../../etc/passwd",
        "../../../project/../secret.yaml",
    ],
)
def test_a_base_outside_the_project_is_refused_at_the_extends_line(
    project: Path, capsys: pytest.CaptureFixture[str], extends: str
) -> None:
    code, err = validate(write(project, extends), capsys)
    assert code == 2
    assert f"case.yaml:2:10: extends: {extends} is outside the project ({project})" in err
    assert "hunter2" not in err and "api_token" not in err and "root" not in err.split(")")[-1]


def test_a_symlink_out_of_the_project_is_refused(
    project: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    link = project / "bases" / "_linked.yaml"
    link.symlink_to(project.parent / "secret.yaml")
    code, err = validate(write(project, "../../bases/_linked.yaml"), capsys)
    assert code == 2
    assert "case.yaml:2:10: extends: ../../bases/_linked.yaml is outside the project" in err
    assert "hunter2" not in err and "api_token" not in err
    # a test case in the tree that is itself a link out is not read either
    (project / "testcases" / "sub" / "case.yaml").unlink()
    (project / "testcases" / "evil.yaml").symlink_to(project.parent / "secret.yaml")
    code, err = validate(project / "testcases", capsys)
    assert code == 2
    assert "evil.yaml: a link to a file outside the project; not read" in err
    assert "hunter2" not in err and "api_token" not in err
    # even when the link's target lies in another project (here: a folder with a .git)
    other = project.parent / "home"
    (other / ".git").mkdir(parents=True)
    (other / "creds.yaml").write_text(SECRET, encoding="utf-8")
    (project / "testcases" / "evil.yaml").unlink()
    (project / "testcases" / "evil.yaml").symlink_to(other / "creds.yaml")
    code, err = validate(project / "testcases", capsys)
    assert code == 2
    assert "evil.yaml: a link to a file outside the project; not read" in err


def test_a_yaml_file_of_the_project_that_is_not_a_test_case_is_not_shown(
    project: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, err = validate(write(project, "../../notes.yaml"), capsys)
    assert code == 2
    assert (
        "case.yaml:2:10: extends: ../../notes.yaml is not a test case: none of its 2 "
        "top-level keys is a test-case key (its content is not shown)"
    ) in err
    assert "hunter2" not in err and "api_token" not in err
    # named directly on the command line, the same
    code, err = validate(project / "notes.yaml", capsys)
    assert code == 2 and "not a test case" in err and "api_token" not in err


def test_only_yaml_files_are_bases(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err = validate(write(project, "../../hilbench.toml"), capsys)
    assert code == 2
    assert "case.yaml:2:10: extends: ../../hilbench.toml: a base test case is a .yaml" in err


def test_without_a_project_marker_the_folder_given_is_the_project(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "secret.yaml").write_text(SECRET, encoding="utf-8")
    cases = tmp_path / "cases"
    (cases / "sub").mkdir(parents=True)
    (cases / "_base.yaml").write_text(CASE, encoding="utf-8")
    (cases / "sub" / "a.yaml").write_text("extends: ../_base.yaml\n", encoding="utf-8")
    assert [c.id for c in load_testcases(cases)] == ["a"]
    (cases / "sub" / "b.yaml").write_text("extends: ../../secret.yaml\n", encoding="utf-8")
    code, err = validate(cases, capsys)
    assert code == 2
    assert f"b.yaml:1:10: extends: ../../secret.yaml is outside the project ({cases})" in err
    assert "hunter2" not in err


def test_run_collects_what_validate_accepts_without_a_marker(tmp_path: Path) -> None:
    # the pytest plugin loads one file at a time; the folder named on the command line is
    # still the project
    cases = tmp_path / "cases"
    (cases / "sub").mkdir(parents=True)
    (cases / "_base.yaml").write_text(CASE.replace("10", "1"), encoding="utf-8")
    (cases / "sub" / "a.yaml").write_text("extends: ../_base.yaml\n", encoding="utf-8")
    out = tmp_path / "run"
    args = ["run", str(cases), "--out", str(out), "-p", "no:cacheprovider", "--hilbench-no-report"]
    assert main(args) == 0
    assert (out / "record.json").is_file()
