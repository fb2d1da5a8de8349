"""hilbench as an installed tool: the shipped data, a user's project, finding fixtures.

The API other rooms call (all paths are real file-system paths):

    shipped_root() -> Path            # holds fixtures/ and testcases/ (package data or checkout)
    shipped_fixtures() -> Path        # vessels/, propulsion/, sensors/, fmea/
    shipped_testcases() -> Path       # the shipped test program
    find_project(start) -> Project | None   # hilbench.toml or [tool.hilbench], upward
    project_for(case_file) -> Project       # the case's project, or the current folder's
    resolve_fixture(kind, ref, case_file=..., written_in=...) -> Path   # FixtureError
    search_folders(kind, case_file) -> list[Path]; known_fixtures(kind, case_file)
    default_worksheet(start) -> Path | None  # the FMEA worksheet a report traces
    case_defaults(case_file) -> dict         # the project's default control: and link:
    is_testcase_yaml(path) -> bool           # a test case, or a fixture beside the cases

kind is one of "vessel", "propulsion", "sensors", "fmea" (see hilbench.project.fixtures).
"""

from hilbench.project.config import (
    CONFIG_FILE,
    Project,
    ProjectSettings,
    case_defaults,
    default_worksheet,
    find_project,
    project_for,
)
from hilbench.project.fixtures import (
    KIND_FOLDERS,
    TESTCASE_KEYS,
    FixtureError,
    allowed_roots,
    is_path_reference,
    is_testcase_yaml,
    known_fixtures,
    resolve_fixture,
    search_folders,
)
from hilbench.project.shipped import shipped_fixtures, shipped_root, shipped_testcases

__all__ = [
    "CONFIG_FILE",
    "KIND_FOLDERS",
    "TESTCASE_KEYS",
    "FixtureError",
    "Project",
    "ProjectSettings",
    "allowed_roots",
    "case_defaults",
    "default_worksheet",
    "find_project",
    "is_path_reference",
    "is_testcase_yaml",
    "known_fixtures",
    "project_for",
    "resolve_fixture",
    "search_folders",
    "shipped_fixtures",
    "shipped_root",
    "shipped_testcases",
]
