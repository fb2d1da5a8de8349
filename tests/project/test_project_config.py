"""hilbench.toml / [tool.hilbench]: found upward, checked, and its defaults applied."""

from __future__ import annotations

from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.project import default_worksheet, find_project, project_for
from hilbench.project.scaffold import init_project
from hilbench.scenario import load_testcases
from hilbench.yamlload import InputError

CASE = "id: {id}\nvessel: minerva-kirkeby-master\nduration: 1 s\n"


def test_found_from_a_case_folder_upward(tmp_path: Path) -> None:
    (tmp_path / "hilbench.toml").write_text('fixtures = ["fx"]\nfmea = "fx/fmea"\n')
    deep = tmp_path / "cases" / "a" / "b"
    deep.mkdir(parents=True)
    project = find_project(deep / "c.yaml")
    assert project is not None and project.root == tmp_path.resolve()
    assert project.fixture_roots == ((tmp_path / "fx").resolve(),)
    assert default_worksheet(deep) == (tmp_path / "fx" / "fmea").resolve()


def test_pyproject_without_the_table_is_not_a_project(tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "x"\n')
    inner = tmp_path / "sub"
    inner.mkdir()
    (inner / "pyproject.toml").write_text('[tool.hilbench]\nlink = "tcp"\n')
    assert find_project(inner).root == inner.resolve()  # type: ignore[union-attr]
    assert find_project(tmp_path) is None  # the outer pyproject.toml has no [tool.hilbench]


def test_without_configuration_the_current_folder_is_the_project(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    project = project_for(None)
    assert (project.root, project.file) == (tmp_path.resolve(), None)
    assert project.fixture_roots == ((tmp_path / "fixtures").resolve(),)


def test_an_unknown_key_and_a_bad_default_are_named(tmp_path: Path) -> None:
    (tmp_path / "hilbench.toml").write_text('fixture = ["x"]\n')
    with pytest.raises(InputError, match=r"hilbench.toml: fixture: unknown key; known keys are"):
        find_project(tmp_path)
    (tmp_path / "hilbench.toml").write_text('[control]\nmodule = "no colon"\n')
    with pytest.raises(InputError, match=r"hilbench.toml: control.module: String should match"):
        find_project(tmp_path)
    (tmp_path / "hilbench.toml").write_text('fmea = "x"\nlink = = 1\n')
    with pytest.raises(InputError, match=r"hilbench.toml: not valid TOML: .*line 2"):
        find_project(tmp_path)


def test_the_default_control_and_link_apply_to_cases_without_their_own(tmp_path: Path) -> None:
    (tmp_path / "hilbench.toml").write_text(
        'link = "tcp"\n[control]\nmodule = "mydp:MyDP"\nparameters = {gain = 2.0}\n'
    )
    (tmp_path / "a.yaml").write_text(CASE.format(id="a"))
    (tmp_path / "b.yaml").write_text(CASE.format(id="b") + "control: {reference: {}}\n")
    a, b = load_testcases(tmp_path)
    assert (a.control.module, a.control.parameters, a.link.kind) == (
        "mydp:MyDP",
        {"gain": 2.0},
        "tcp",
    )
    assert (b.control.kind, b.link.kind) == ("reference", "tcp")


def test_init_writes_a_project_that_validates(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["init", "proj"]) == 0
    assert sorted(
        str(p.relative_to(tmp_path / "proj")) for p in (tmp_path / "proj").rglob("*.*")
    ) == [
        "README.md",
        "cases/station-keeping.yaml",
        "ci/github-actions.yml",
        "fixtures/fmea/worksheet.yaml",
        "fixtures/propulsion/my-rov.yaml",
        "fixtures/sensors/my-rov.yaml",
        "fixtures/vessels/my-rov.yaml",
        "hilbench.toml",
    ]
    project = find_project(tmp_path / "proj" / "cases")
    assert project is not None and project.settings.control == {"reference": {}}
    assert main(["validate", "proj/cases"]) == 0
    assert main(["init", "proj"]) == 2  # nothing is overwritten


def test_init_into_an_existing_pyproject(tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "mine"\n')
    init_project(tmp_path, pyproject=True)
    assert not (tmp_path / "hilbench.toml").exists()
    text = (tmp_path / "pyproject.toml").read_text()
    assert text.startswith('[project]\nname = "mine"\n')
    project = find_project(tmp_path)
    assert project is not None and project.file == (tmp_path / "pyproject.toml").resolve()
    assert (project.settings.fixtures, project.settings.link) == (["fixtures"], "inprocess")
    assert project.settings.control == {"reference": {}}
    with pytest.raises(FileExistsError):
        init_project(tmp_path, pyproject=True)
