"""`hilbench init DIR`: a test project in the user's repository, ready to run.

    DIR/hilbench.toml                       fixture search path, worksheet, default control, link
    DIR/cases/station-keeping.yaml          an example case; passes on the reference system
    DIR/fixtures/vessels/my-rov.yaml        copies of a shipped vessel, its propulsion and
    DIR/fixtures/propulsion/my-rov.yaml     sensor pack, renamed, as the user's starting point
    DIR/fixtures/sensors/my-rov.yaml
    DIR/fixtures/fmea/worksheet.yaml        an FMEA worksheet with one item and one requirement
    DIR/ci/github-actions.yml               a CI job
    DIR/README.md

With --pyproject the configuration goes into DIR/pyproject.toml as [tool.hilbench] instead.
Nothing is overwritten: existing files are named and the command exits 2.
"""

from __future__ import annotations

import argparse
import re
import sys
from importlib.resources import files
from pathlib import Path

from hilbench.project.config import CONFIG_FILE, PYPROJECT
from hilbench.project.shipped import shipped_fixtures

EXIT_OK, EXIT_USAGE = 0, 2
TEMPLATE_VESSEL = "minerva-kirkeby-project-corrected"  # mass, CoG and inertia: easy to edit
USER_NAME = "my-rov"


def _template(name: str) -> str:
    return (files("hilbench.project") / "templates" / name).read_text(encoding="utf-8")


def _copied_fixture(kind_folder: str, name: str, renames: dict[str, str]) -> str:
    """A shipped fixture's text with its name fields renamed, and a header saying so."""
    text = (shipped_fixtures() / kind_folder / f"{name}.yaml").read_text(encoding="utf-8")
    for key, value in renames.items():
        text = re.sub(rf"(?m)^{key}: .*$", f"{key}: {value}", text, count=1)
    header = (
        f"# Copied by `hilbench init` from hilbench's {kind_folder}/{name}.yaml: replace the\n"
        "# numbers with your vehicle's (hilbench's docs/models.md explains every field).\n"
    )
    return header + text


def project_files(directory: Path, pyproject: bool = False) -> dict[Path, str]:
    """Every file `hilbench init` writes, by path, with its text."""
    vessel_text = (shipped_fixtures() / "vessels" / f"{TEMPLATE_VESSEL}.yaml").read_text("utf-8")
    shipped = {k: re.search(rf"(?m)^{k}: (\S+)", vessel_text) for k in ("propulsion", "sensors")}
    propulsion, sensors = (m.group(1) if m else "" for m in shipped.values())
    readme = _template("README.md")
    for key, value in (
        ("{name}", directory.resolve().name),
        ("{vessel}", TEMPLATE_VESSEL),
        ("{propulsion}", propulsion),
        ("{sensors}", sensors),
    ):
        readme = readme.replace(key, value)
    rename = {"propulsion": USER_NAME, "sensors": USER_NAME}
    out = {
        directory / "README.md": readme,
        directory / "cases" / "station-keeping.yaml": _template("station-keeping.yaml"),
        directory / "fixtures" / "vessels" / f"{USER_NAME}.yaml": _copied_fixture(
            "vessels", TEMPLATE_VESSEL, {"name": USER_NAME, **rename}
        ),
        directory / "fixtures" / "propulsion" / f"{USER_NAME}.yaml": _copied_fixture(
            "propulsion", propulsion, {}
        ),
        directory / "fixtures" / "sensors" / f"{USER_NAME}.yaml": _copied_fixture(
            "sensors", sensors, {}
        ),
        directory / "fixtures" / "fmea" / "worksheet.yaml": _template("worksheet.yaml"),
        directory / "ci" / "github-actions.yml": _template("github-actions.yml").replace(
            "{project}", _in_repository(directory)
        ),
    }
    config = _template("hilbench.toml")
    if pyproject:
        out[directory / PYPROJECT] = _pyproject_text(directory / PYPROJECT, config)
    else:
        out[directory / CONFIG_FILE] = config
    return out


def _in_repository(directory: Path) -> str:
    """The project's folder as a CI job in the repository sees it: relative to the current
    directory (where `hilbench init` is run, the repository's root as a rule)."""
    if not directory.is_absolute():
        return directory.as_posix()
    try:
        return directory.resolve().relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return directory.name


def _pyproject_text(path: Path, config: str) -> str:
    """The user's pyproject.toml with the configuration appended as [tool.hilbench]."""
    existing = path.read_text(encoding="utf-8") if path.is_file() else ""
    table = re.sub(r"(?m)^\[control\]$", "[tool.hilbench.control]", config)
    first_key = table.index("\nfixtures = ")
    table = table[:first_key] + "\n[tool.hilbench]" + table[first_key:]
    return existing + ("\n" if existing and not existing.endswith("\n") else "") + table


def init_project(directory: Path, pyproject: bool = False) -> list[Path]:
    """Write the project; FileExistsError names every file that is already there."""
    planned = project_files(directory, pyproject)
    keep = {directory / PYPROJECT} if pyproject else set()
    present = [p for p in planned if p.exists() and p not in keep]
    if pyproject and "[tool.hilbench]" in _existing(directory / PYPROJECT):
        present.append(directory / PYPROJECT)
    if present:
        raise FileExistsError(", ".join(str(p) for p in present))
    for path, text in planned.items():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return list(planned)


def _existing(path: Path) -> str:
    return path.read_text(encoding="utf-8") if path.is_file() else ""


def init_main(argv: list[str]) -> int:
    """`hilbench init DIR [--pyproject]`."""
    parser = argparse.ArgumentParser(
        prog="hilbench init",
        description="scaffold a hilbench test project: configuration, fixture folders (with a "
        "copy of a shipped vessel to edit), an FMEA worksheet, one example case, a CI job",
    )
    parser.add_argument("directory", type=Path, metavar="DIR", help="created if missing")
    parser.add_argument(
        "--pyproject",
        action="store_true",
        help="write the configuration as [tool.hilbench] into DIR/pyproject.toml "
        f"instead of DIR/{CONFIG_FILE}",
    )
    args = parser.parse_args(argv)
    try:
        written = init_project(args.directory, args.pyproject)
    except FileExistsError as exc:
        print(f"hilbench init: would overwrite {exc}; nothing was written", file=sys.stderr)
        return EXIT_USAGE
    for path in written:
        print(f"wrote {path}")
    cases = args.directory / "cases"
    print(f"next: hilbench run {cases}    (in CI: hilbench run {cases} --junitxml junit.xml)")
    return EXIT_OK
