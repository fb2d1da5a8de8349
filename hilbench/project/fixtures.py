"""Finding a fixture: by name along the search path, or by a path relative to the file that
names it; and telling fixtures from test cases in a folder of YAML files.

A name (`minerva-kirkeby-master`, no `/`, no `.yaml`) is looked up as `<root>/<kind folder>/
<name>.yaml` in these roots, first found wins:

1. the test case's own folder (`cases/vessels/my-rov.yaml` for a case in `cases/`),
2. the project's fixture roots (`fixtures = [...]` in hilbench.toml; default `fixtures/`),
3. the fixtures shipped with hilbench.

A path (`../vessels/my-rov.yaml`: it holds a `/` or ends in `.yaml`/`.yml`) is relative to
the folder of the file it is written in: the test case for the case's keys and overrides, the
vessel fixture for the vessel's own `propulsion:` and `sensors:`. It must stay inside the
project root, a fixture root or the shipped fixtures.
"""

from __future__ import annotations

from pathlib import Path

from hilbench.project.config import Project, project_for
from hilbench.project.shipped import shipped_fixtures
from hilbench.yamlload import InputError, read_yaml

KIND_FOLDERS = {
    "vessel": "vessels",
    "propulsion": "propulsion",
    "sensors": "sensors",
    "fmea": "fmea",
}
KIND_TITLES = {
    "vessel": "vessel",
    "propulsion": "propulsion",
    "sensors": "sensor pack",
    "fmea": "FMEA worksheet",
}
SUFFIXES = (".yaml", ".yml")
# Keys a test case may have at its top level and no fixture has: a YAML file in a folder of
# test cases holding none of them is a fixture (or other data) and is not collected.
TESTCASE_KEYS = frozenset({"id", "extends", "duration", "events", "criteria", "matrix"})


class FixtureError(ValueError):
    """A fixture that cannot be found or may not be read; the text says where it looked."""


def is_path_reference(ref: str) -> bool:
    """A path (relative to the file it is written in) rather than a name."""
    return ref.endswith(SUFFIXES) or "/" in ref or "\\" in ref


def search_folders(kind: str, case_file: str | Path | None = None) -> list[Path]:
    """Where a fixture name of this kind is looked for, in order."""
    sub = KIND_FOLDERS[kind]
    roots: list[Path] = []
    if case_file:
        roots.append(Path(case_file).resolve().parent)
    roots += project_for(case_file).fixture_roots
    roots.append(shipped_fixtures().resolve())
    return [root / sub for root in dict.fromkeys(roots)]


def known_fixtures(kind: str, case_file: str | Path | None = None) -> list[str]:
    """Every name of this kind found along the search path."""
    names = {
        f.stem
        for folder in search_folders(kind, case_file)
        if folder.is_dir()
        for f in folder.iterdir()
        if f.suffix in SUFFIXES and f.is_file()
    }
    return sorted(names)


def allowed_roots(case_file: str | Path | None = None) -> list[Path]:
    """The folders a fixture path written in a file may point into."""
    project = project_for(case_file)
    return list(dict.fromkeys([project.root, *project.fixture_roots, shipped_fixtures().resolve()]))


def resolve_fixture(
    kind: str,
    ref: str | Path,
    *,
    case_file: str | Path | None = None,
    written_in: str | Path | None = None,
) -> Path:
    """The file a fixture reference names (kind: vessel, propulsion, sensors or fmea).

    case_file: the test case it serves (for the search path and the project); written_in:
    the file the reference is written in (default the case file), which a relative path
    starts from and which confines it to the project. Raises FixtureError.
    """
    written_in = written_in if written_in is not None else case_file
    text = str(ref)
    if isinstance(ref, Path) or is_path_reference(text):
        return _by_path(kind, Path(text), case_file, written_in)
    return _by_name(kind, text, case_file)


def _by_name(kind: str, name: str, case_file: str | Path | None) -> Path:
    folders = search_folders(kind, case_file)
    for folder in folders:
        for suffix in SUFFIXES:
            candidate = folder / f"{name}{suffix}"
            if candidate.is_file():
                return candidate
    looked = ", ".join(_shown(f) + "/" for f in folders)
    known = ", ".join(known_fixtures(kind, case_file)) or "none"
    raise FixtureError(
        f"unknown {KIND_TITLES[kind]} {name!r}; known: {known}; looked for {name}.yaml in {looked}"
    )


def _by_path(
    kind: str, path: Path, case_file: str | Path | None, written_in: str | Path | None
) -> Path:
    base = Path(written_in).resolve().parent if written_in else Path.cwd()
    full = (base / path).resolve()
    if written_in is not None:
        _confine(full, path, project_for(case_file or written_in), case_file or written_in)
    if not full.is_file():
        raise FixtureError(
            f"{KIND_TITLES[kind]} fixture {str(path)!r}: no such file {_shown(full)}"
        )
    return full


def _confine(full: Path, given: Path, project: Project, case_file: str | Path) -> None:
    roots = allowed_roots(case_file)
    if any(full.is_relative_to(root) for root in roots):
        return
    where = ", ".join(_shown(r) + "/" for r in roots)
    config = _shown(project.file) if project.file else "no hilbench.toml found"
    raise FixtureError(
        f"fixture path {str(given)!r} leads to {_shown(full)}, outside the project: fixture "
        f"paths must stay inside {where} (project: {config}; add the folder to `fixtures` "
        "in hilbench.toml to allow it)"
    )


def _shown(path: Path) -> str:
    """A path as the user reads it: relative to the current directory when below it."""
    try:
        return str(path.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def is_testcase_yaml(path: Path) -> bool:
    """Whether a YAML file met in a folder walk is a test case (not a fixture beside them).

    A file that does not parse, or whose top level is not a mapping, counts as a test case,
    so that its problem is reported rather than hidden."""
    try:
        data = read_yaml(path).data
    except (InputError, OSError):
        return True
    return not isinstance(data, dict) or bool(TESTCASE_KEYS & set(data))
