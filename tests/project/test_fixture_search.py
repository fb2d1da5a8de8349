"""Finding fixtures by name along the search path and by path relative to the file that
names them, confined to the project (hilbench.project.fixtures)."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import pytest

from hilbench.project import (
    FixtureError,
    is_testcase_yaml,
    resolve_fixture,
    search_folders,
    shipped_fixtures,
    shipped_testcases,
)
from hilbench.scenario import load_testcases, loader, validate_paths

ROOT = Path(__file__).resolve().parents[2]
CASE = """\
id: {id}
vessel: {vessel}
initial: {{depth: 100}}
environment: {{seabed: {{depth: 150}}}}
duration: 1 s
"""


def project(tmp: Path) -> Path:
    tmp.mkdir(parents=True, exist_ok=True)
    (tmp / "hilbench.toml").write_text('fixtures = ["fixtures", "more"]\n')
    for folder in ("cases/vessels", "fixtures/vessels", "more/vessels"):
        (tmp / folder).mkdir(parents=True)
    return tmp


def copy_vessel(target: Path, name: str = "minerva-kirkeby-master") -> Path:
    shutil.copy(shipped_fixtures() / "vessels" / f"{name}.yaml", target)
    return target


def test_shipped_data_is_the_checkout_here() -> None:
    assert shipped_fixtures() == ROOT / "fixtures"
    assert shipped_testcases() == ROOT / "testcases"


def test_a_name_is_found_in_the_case_folder_then_the_project_then_hilbench(tmp_path: Path) -> None:
    root = project(tmp_path)
    case = root / "cases" / "c.yaml"
    assert search_folders("vessel", case) == [
        root / "cases" / "vessels",
        root / "fixtures" / "vessels",
        root / "more" / "vessels",
        shipped_fixtures() / "vessels",
    ]
    for folder in ("more", "fixtures", "cases"):  # each one added shadows the ones after it
        copy_vessel(root / folder / "vessels" / "rov.yaml")
        assert (
            resolve_fixture("vessel", "rov", case_file=case) == root / folder / "vessels/rov.yaml"
        )
    shipped = resolve_fixture("vessel", "bluerov2", case_file=case)
    assert shipped == shipped_fixtures() / "vessels" / "bluerov2.yaml"


def test_an_unknown_name_says_where_it_looked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    root = project(tmp_path)
    monkeypatch.chdir(root)
    copy_vessel(root / "more" / "vessels" / "mine.yaml")
    with pytest.raises(FixtureError) as err:
        resolve_fixture("vessel", "my-rov", case_file=root / "cases" / "c.yaml")
    message = str(err.value)
    assert message.startswith("unknown vessel 'my-rov'; known: bluerov2, ")
    assert ", mine, " in message
    looked = "looked for my-rov.yaml in cases/vessels/, fixtures/vessels/, more/vessels/, "
    assert looked + f"{shipped_fixtures() / 'vessels'}/" in message


def test_a_path_is_relative_to_the_file_it_is_written_in(tmp_path: Path) -> None:
    root = project(tmp_path)
    vessel = copy_vessel(root / "fixtures" / "vessels" / "rov.yaml")
    case = root / "cases" / "deep" / "c.yaml"
    found = resolve_fixture("vessel", "../../fixtures/vessels/rov.yaml", case_file=case)
    assert found == vessel
    (root / "fixtures" / "p.yaml").write_text("")
    prop = resolve_fixture("propulsion", "../p.yaml", case_file=case, written_in=vessel)
    assert prop == root / "fixtures" / "p.yaml"


def test_a_missing_path_names_the_file(tmp_path: Path) -> None:
    root = project(tmp_path)
    with pytest.raises(FixtureError, match=r"sensor pack fixture 'x/y.yaml': no such file /"):
        resolve_fixture("sensors", "x/y.yaml", case_file=root / "cases" / "c.yaml")


def test_a_path_out_of_the_project_is_refused(tmp_path: Path) -> None:
    root = project(tmp_path / "proj")
    outside = copy_vessel(tmp_path / "elsewhere.yaml")
    assert outside.is_file()
    with pytest.raises(FixtureError, match=r"leads to .*elsewhere.yaml, outside the project"):
        resolve_fixture("vessel", "../../elsewhere.yaml", case_file=root / "cases" / "c.yaml")


def test_an_absolute_fixture_path_does_not_validate(tmp_path: Path) -> None:
    (tmp_path / "c.yaml").write_text(CASE.format(id="c", vessel="/etc/v.yaml"))
    [problem] = validate_paths([tmp_path / "c.yaml"])
    assert problem.path == "vessel.fixture"


def test_fixtures_beside_the_cases_are_not_test_cases(tmp_path: Path) -> None:
    root = project(tmp_path)
    copy_vessel(root / "cases" / "vessels" / "rov.yaml")
    (root / "cases" / "ci.yml").write_text("name: hil\non: [push]\njobs: {}\n")
    (root / "cases" / "broken.yaml").write_text("vessel: [\n")  # a case that does not parse
    (root / "cases" / "c.yaml").write_text(CASE.format(id="c", vessel="rov"))
    found = [p.name for p in loader.testcase_files(root / "cases")]
    assert found == ["broken.yaml", "c.yaml"]


def test_every_shipped_fixture_is_a_fixture_and_every_case_a_case() -> None:
    fixtures = sorted(shipped_fixtures().rglob("*.yaml"))
    cases = [p for p in shipped_testcases().rglob("*.yaml") if not p.name.startswith("_")]
    assert len(fixtures) >= 16 and len(cases) >= 40
    assert not [p for p in fixtures if is_testcase_yaml(p)]
    assert [p for p in cases if not is_testcase_yaml(p)] == []


def test_a_case_uses_a_vessel_of_its_own_by_path(tmp_path: Path) -> None:
    """The vessel's own `propulsion:` path is relative to the vessel file, its `sensors:`
    name is found along the case's search path."""
    from hilbench.sim.build import build_simulation

    root = project(tmp_path)
    text = (shipped_fixtures() / "vessels" / "bluerov2.yaml").read_text()
    (root / "fixtures" / "propulsion").mkdir()
    shutil.copy(
        shipped_fixtures() / "propulsion" / "bluerov2.yaml", root / "fixtures/propulsion/t.yaml"
    )
    text = text.replace("propulsion: bluerov2", "propulsion: ../propulsion/t.yaml")
    (root / "fixtures" / "vessels" / "v.yaml").write_text(text.replace("mass: 11.5", "mass: 12.0"))
    case = root / "cases" / "c.yaml"
    case.write_text(CASE.format(id="c", vessel="{fixture: ../fixtures/vessels/v.yaml}"))
    [loaded] = load_testcases(case)
    built = build_simulation(loaded, 0)
    assert built.simulation.parts.plant.vessel.mass == 12.0
    assert built.setup["thrusters"] == ["1", "2", "3", "4", "5", "6"]


def test_the_collector_skips_fixtures_beside_the_cases(tmp_path: Path) -> None:
    from hilbench.runner.plugin import _is_testcase_file

    class CollectAll:  # `hilbench run` collects every YAML file below the paths it is given
        def getoption(self, name: str) -> bool:
            return name == "--hilbench-collect-all"

    vessel = copy_vessel(tmp_path / "rov.yaml")
    case = tmp_path / "c.yaml"
    case.write_text(CASE.format(id="c", vessel="rov"))
    config: Any = CollectAll()
    assert (_is_testcase_file(case, config), _is_testcase_file(vessel, config)) == (True, False)
