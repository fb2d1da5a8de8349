"""Loading test cases: files or directories, `extends:` merged, `matrix:` expanded, validated.

Every problem in every file is collected and raised together as one InputError, each with
file:line:column, the path of the field and what was expected. Files whose name starts with
`_` (e.g. `_base.yaml`) are bases for `extends:` only and are not test cases themselves.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from hilbench.project import case_defaults, is_testcase_yaml
from hilbench.scenario.checks import check_case
from hilbench.scenario.errors import problems_from_validation
from hilbench.scenario.matrix import EmptyDraw, item_suffix, matrix_combinations, substitute
from hilbench.scenario.merge import inside, project_root, resolve_extends
from hilbench.scenario.onvessel import facts_of, on_vessel
from hilbench.scenario.requires import unmet
from hilbench.scenario.sources import Doc
from hilbench.scenario.testcase import TestCase
from hilbench.scenario.vehicle import VEHICLE_PREFIX, VehicleError
from hilbench.yamlload import InputError, Problem

VEHICLE_PLACEHOLDER = re.compile(r"\$\{[^}]*" + re.escape(VEHICLE_PREFIX))


def is_testcase_file(path: Path) -> bool:
    """*.yaml or *.yml, and not a base (a name starting with `_`)."""
    return path.suffix in (".yaml", ".yml") and not path.name.startswith("_")


def testcase_files(path: str | Path) -> list[Path]:
    """The test-case files at path: the file itself, or those below a directory, sorted
    (fixtures and other YAML beside the cases are left out: hilbench.project.is_testcase_yaml)."""
    p = Path(path)
    if p.is_dir():
        found = (f for f in p.rglob("*") if f.is_file() and is_testcase_file(f))
        # a link is kept unread: where it points is checked (and refused) by the loader
        return sorted(f for f in found if f.is_symlink() or is_testcase_yaml(f))
    return [p]


def _items(
    path: Path, root: Path, vessel: str | None = None, sensors: str | None = None
) -> tuple[list[TestCase], list[Problem]]:
    """The test items of one file (its `extends:` chain from under root); `vessel`: run on
    this vessel instead of the one the case names (hilbench run --vessel); `sensors`: with
    this sensor pack (--sensors)."""
    try:
        doc = resolve_extends(path, root=root)
        if isinstance(doc.data, dict):  # the project's control: and link:, unless given
            doc.data = {**case_defaults(path), **doc.data}
    except InputError as exc:
        return [], exc.problems
    moved: dict[str, Any] | None = None
    if (vessel is not None or sensors is not None) and isinstance(doc.data, dict):
        try:
            doc.data, moved = on_vessel(doc, vessel, sensors)
        except VehicleError as exc:
            options = " ".join(
                f"--{k} {v}" for k, v in (("vessel", vessel), ("sensors", sensors)) if v
            )
            return [], [doc.problem(("vessel",), f"{options}: {exc}")]
    given = doc.data.get("id") if isinstance(doc.data, dict) else None
    base_id = given if isinstance(given, str) and given else path.stem
    try:
        combos, problems = matrix_combinations(doc, lambda: facts_of(doc.data, doc))
    except EmptyDraw as exc:
        return _not_applicable(doc, base_id, path, str(exc), moved)
    if problems:
        return [], problems
    items: list[TestCase] = []
    per_item: list[list[Problem]] = []
    used_anywhere: set[str] = set()
    vehicle, found_vehicle = _vehicle_placeholders(doc)
    if found_vehicle:
        return [], found_vehicle
    for values in combos:
        data, used, found = substitute(doc, values, vehicle)
        used_anywhere |= used
        item_doc = Doc(data, doc.marks, doc.key_marks, doc.file)
        case = _validate(item_doc, found)
        if case is not None:
            _finish(case, item_doc, base_id + item_suffix(values), path, values)
            found += check_case(case)
            found += _preconditions(case, item_doc, moved)
        if found:
            per_item.append(found)
        elif case is not None:
            items.append(case)
    problems = _merge_item_problems(per_item, combos)
    problems += [
        doc.problem(("matrix", k), f"{k!r} is not used; write ${{{k}}} where it goes", True)
        for k in combos[0]
        if k not in used_anywhere
    ]
    return (items if not problems else []), problems


def _vehicle_placeholders(doc: Doc) -> tuple[dict[str, Any] | None, list[Problem]]:
    """The `${vessel.…}` values, when the case writes one (its vehicle is read only then)."""
    if not VEHICLE_PLACEHOLDER.search(json.dumps(doc.data, default=str)):
        return None, []
    try:
        return facts_of(doc.data, doc).placeholder_values(), []
    except VehicleError as exc:
        return None, [doc.problem(("vessel",), str(exc))]


def _preconditions(case: TestCase, doc: Doc, moved: dict[str, Any] | None) -> list[Problem]:
    """case.unmet set from its `requires:` on its vehicle (a skip, not a problem); the
    problem when the vehicle cannot be read."""
    case._vehicle = dict(moved) if moved else {}
    if not case.requires.given:
        return []
    try:
        facts = facts_of(doc.data, doc)
    except VehicleError as exc:
        return [case.problem(("vessel",), str(exc))]
    case._unmet = unmet(case.requires, facts, case.environment.seabed.depth, case.initial.depth)
    return []


def _not_applicable(
    doc: Doc, base_id: str, path: Path, reason: str, moved: dict[str, Any] | None
) -> tuple[list[TestCase], list[Problem]]:
    """One SKIPPED item for a case whose drawn matrix is empty on this vehicle: its setup
    is validated, its events and criteria (written per drawn value) cannot be."""
    data = {k: v for k, v in doc.data.items() if k not in ("matrix", "events", "criteria")}
    names = list(doc.data.get("matrix") or {})
    reduced = Doc(data, doc.marks, doc.key_marks, doc.file)
    data, _, found = substitute(reduced, {n: "(none)" for n in names})
    item_doc = Doc(data, doc.marks, doc.key_marks, doc.file)
    case = _validate(item_doc, found)
    if case is None or found:
        return [], found
    _finish(case, item_doc, base_id, path, {})
    found = _preconditions(case, item_doc, moved)
    case._unmet = "; ".join(r for r in (case.unmet, reason) if r)
    return ([case] if not found else []), found


def _validate(doc: Doc, problems: list[Problem]) -> TestCase | None:
    try:
        return TestCase.model_validate(doc.data)
    except ValidationError as exc:
        problems += problems_from_validation(exc, doc, TestCase)
        return None


def _finish(case: TestCase, doc: Doc, item_id: str, path: Path, values: dict[str, Any]) -> None:
    case.id = item_id
    case._source = str(path)
    case._doc = doc
    case._parameters = dict(values)


def _merge_item_problems(
    per_item: list[list[Problem]], combos: list[dict[str, Any]]
) -> list[Problem]:
    """Problems of all matrix items, each once; one that not every item has names the items."""
    if not per_item:
        return []
    counts: dict[Problem, int] = {}
    for problems in per_item:
        for p in dict.fromkeys(problems):
            counts[p] = counts.get(p, 0) + 1
    everywhere = len(combos)
    return [p if n == everywhere or everywhere == 1 else _in_some(p, n) for p, n in counts.items()]


def _in_some(p: Problem, n: int) -> Problem:
    return Problem(p.file, p.mark, p.path, f"{p.message} (in {n} matrix item(s))")


def _named_folder(file: Path, named: Iterable[Path]) -> Path | None:
    """The outermost folder of `named` (paths given on the command line) holding file."""
    target = file.resolve()
    holding = [f for f in (p.resolve() for p in named) if f.is_dir() and target.is_relative_to(f)]
    return min(holding, key=lambda f: len(f.parts)) if holding else None


def _load(
    paths: Iterable[str | Path],
    named: Iterable[Path] = (),
    vessel: str | None = None,
    sensors: str | None = None,
) -> tuple[list[TestCase], list[Problem]]:
    cases: list[TestCase] = []
    problems: list[Problem] = []
    for path in paths:
        p = Path(path)
        if not p.exists():
            problems.append(Problem(str(p), None, "", "no such file or directory"))
            continue
        for f in testcase_files(p):
            root = project_root(f, given=_named_folder(f, [p, *named]) or p)
            if p.is_dir() and not inside(f, root):  # a symlink in the tree leading out
                message = "a link to a file outside the project; not read"
                problems.append(Problem(str(f), None, "", message))
                continue
            try:
                items, found = _items(f, root, vessel, sensors)
            except RecursionError:  # a walk over data nested deeper than the stack allows
                items, found = [], [Problem(str(f), None, "", "nested too deeply")]
            cases += items
            problems += sorted(found, key=_position)
    problems += _duplicate_ids(cases)
    return cases, problems


def _position(p: Problem) -> tuple[str, int, int]:
    return (p.file, p.mark.line, p.mark.column) if p.mark else (p.file, 0, 0)


def _duplicate_ids(cases: list[TestCase]) -> list[Problem]:
    first: dict[str, TestCase] = {}
    out = []
    for case in cases:
        if case.id in first:
            file, mark = first[case.id].where(("id",))
            where = f"{file}:{mark.line}" if mark else file
            out.append(case.problem(("id",), f"duplicate test id {case.id!r}; first in {where}"))
        else:
            first[case.id] = case
    return out


def load_testcases(
    path: str | Path,
    named: Iterable[Path] = (),
    vessel: str | None = None,
    sensors: str | None = None,
) -> list[TestCase]:
    """All test items at path (a file, or a directory searched recursively for *.yaml).

    named: the paths given on the command line, when path is one file found below them:
    without a project marker, the outermost named folder holding it is the project that
    `extends:` may reach (merge.project_root). vessel: a vessel fixture name that replaces
    every case's vessel, propulsion and sensor pack (hilbench.scenario.onvessel); sensors: a
    sensor pack name that replaces every case's pack (--sensors). Raises InputError listing
    every problem.
    """
    cases, problems = _load([path], named, vessel, sensors)
    if problems:
        raise InputError(problems)
    return cases


def validate_paths(
    paths: Iterable[str | Path], vessel: str | None = None, sensors: str | None = None
) -> list[Problem]:
    """Every problem in the test cases at paths (empty: all valid), for `hilbench validate`."""
    return _load(paths, vessel=vessel, sensors=sensors)[1]
