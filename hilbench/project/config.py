"""A user's test project: `hilbench.toml`, or `[tool.hilbench]` in their `pyproject.toml`.

    fixtures = ["fixtures"]        # fixture roots, each with vessels/, propulsion/, sensors/, fmea/
    fmea = "fixtures/fmea"         # the FMEA worksheet the report traces (file or folder)
    link = "inprocess"             # default link of a case without `link:` (or a table)
    [control]                      # default control system of a case without `control:`
    module = "mydp:MyDP"           # or command = [...], or reference = {...}

Paths are relative to the file's folder, the project root. The project is found from a test
case's folder upward, else from the current directory upward: the first folder holding a
`hilbench.toml`, or a `pyproject.toml` with a `[tool.hilbench]` table.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from hilbench.yamlload import InputError, Problem, format_loc

CONFIG_FILE = "hilbench.toml"
PYPROJECT = "pyproject.toml"
MAX_CONFIG_BYTES = 1_000_000


class ProjectSettings(BaseModel):
    """The keys of hilbench.toml (the same under [tool.hilbench] of a pyproject.toml)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    fixtures: list[str] = Field(
        default_factory=lambda: ["fixtures"],
        description="fixture roots, relative to the project root, searched in this order",
    )
    fmea: str | None = Field(None, description="FMEA worksheet file or folder for the report")
    control: dict[str, Any] | None = Field(
        None, description="`control:` of every test case that does not give its own"
    )
    link: str | dict[str, Any] | None = Field(
        None, description="`link:` (a kind, or a table) of every case that gives none"
    )
    campaign: dict[str, Any] | None = Field(
        None,
        description='[campaign]: scheduler = "tcp://HOST:8786" (Dask) and workers = N (local) '
        "for `hilbench campaign`",
    )


@dataclass(frozen=True)
class Project:
    """A found project: its root, the file it was read from, and its settings resolved."""

    root: Path
    file: Path | None  # None: no configuration found, the current directory with defaults
    settings: ProjectSettings

    @property
    def fixture_roots(self) -> tuple[Path, ...]:
        return tuple((self.root / f).resolve() for f in self.settings.fixtures)

    @property
    def fmea(self) -> Path | None:
        return (self.root / self.settings.fmea).resolve() if self.settings.fmea else None

    def link_default(self) -> dict[str, Any] | None:
        return _link_table(self.settings.link)


def _link_table(link: str | dict[str, Any] | None) -> dict[str, Any] | None:
    return {"kind": link} if isinstance(link, str) else link


def find_project(start: str | Path | None = None) -> Project | None:
    """The project holding `start` (a file or folder; default the current directory)."""
    here = Path.cwd() if start is None else Path(start)
    here = here.resolve()
    if not here.is_dir():
        here = here.parent
    for folder in (here, *here.parents):
        candidate = folder / CONFIG_FILE
        if candidate.is_file():
            return Project(folder, candidate, _settings(candidate, _read_toml(candidate)))
        pyproject = folder / PYPROJECT
        if pyproject.is_file():
            table = _read_toml(pyproject).get("tool", {}).get("hilbench")
            if isinstance(table, dict):
                return Project(folder, pyproject, _settings(pyproject, table, "tool.hilbench"))
    return None


def project_for(case_file: str | Path | None = None) -> Project:
    """The project of a test case: found from its folder upward, else from the current
    directory upward; without a configuration, the current directory with the defaults."""
    found = find_project(case_file) if case_file else None
    found = found or find_project()
    return found or Project(Path.cwd().resolve(), None, ProjectSettings())


def _read_toml(path: Path) -> dict[str, Any]:
    if path.stat().st_size > MAX_CONFIG_BYTES:
        raise InputError([Problem(str(path), None, "", f"larger than {MAX_CONFIG_BYTES} bytes")])
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError([Problem(str(path), None, "", f"not valid TOML: {exc}")]) from None


def _settings(path: Path, table: dict[str, Any], prefix: str = "") -> ProjectSettings:
    try:
        settings = ProjectSettings.model_validate(table)
    except ValidationError as exc:
        raise InputError(
            [
                Problem(str(path), None, _key(prefix, e["loc"]), _message(e))
                for e in exc.errors(include_url=False)
            ]
        ) from None
    _check_defaults(path, settings, prefix)
    return settings


def _key(prefix: str, loc: tuple[int | str, ...]) -> str:
    return ".".join(p for p in (prefix, format_loc(loc)) if p)


def _message(error: Any) -> str:
    if error["type"] == "extra_forbidden":
        return "unknown key; known keys are " + ", ".join(ProjectSettings.model_fields)
    return str(error["msg"])


def _check_defaults(path: Path, settings: ProjectSettings, prefix: str) -> None:
    """The default control system and link are checked as a test case's would be."""
    from hilbench.scenario.setup import ControlSetup, LinkSetup

    checks: list[tuple[str, type[BaseModel], Any]] = [
        ("control", ControlSetup, settings.control),
        ("link", LinkSetup, _link_table(settings.link)),
    ]
    problems = []
    for key, model, value in checks:
        if value is None:
            continue
        try:
            model.model_validate(value)
        except ValidationError as exc:
            problems += [
                Problem(str(path), None, _key(prefix, (key, *e["loc"])), str(e["msg"]))
                for e in exc.errors(include_url=False)
            ]
    if problems:
        raise InputError(problems)


def case_defaults(case_file: str | Path | None) -> dict[str, Any]:
    """The project's `control:` and `link:` for a test case that gives neither itself."""
    project = project_for(case_file)
    defaults: dict[str, Any] = {}
    if project.settings.control is not None:
        defaults["control"] = dict(project.settings.control)
    link = project.link_default()
    if link is not None:
        defaults["link"] = dict(link)
    return defaults


def default_worksheet(start: str | Path | None = None) -> Path | None:
    """The project's FMEA worksheet: `fmea =` of its configuration, else the first fixture
    root holding an `fmea/` folder (`fixtures/fmea/` of the current directory without one)."""
    project = project_for(start)
    if project.fmea is not None:
        return project.fmea
    return next((r / "fmea" for r in project.fixture_roots if (r / "fmea").is_dir()), None)
