"""Loading test cases: files or directories, `extends:` merged, `matrix:` expanded, validated.

Every problem in every file is collected and raised together as one InputError, each with
file:line:column, the path of the field and what was expected. Files whose name starts with
`_` (e.g. `_base.yaml`) are bases for `extends:` only and are not test cases themselves.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from hilbench.project import case_defaults, is_testcase_yaml
from hilbench.scenario.checks import check_case
from hilbench.scenario.errors import problems_from_validation
from hilbench.scenario.matrix import item_suffix, matrix_combinations, substitute
from hilbench.scenario.merge import inside, project_root, resolve_extends
from hilbench.scenario.sources import Doc
from hilbench.scenario.testcase import TestCase
from hilbench.yamlload import InputError, Problem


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


def _items(path: Path, root: Path) -> tuple[list[TestCase], list[Problem]]:
    """The test items of one file (its `extends:` chain from under root)."""
    try:
        doc = resolve_extends(path, root=root)
        if isinstance(doc.data, dict):  # the project's control: and link:, unless given
            doc.data = {**case_defaults(path), **doc.data}
    except InputError as exc:
        return [], exc.problems
    combos, problems = matrix_combinations(doc)
    if problems:
        return [], problems
    given = doc.data.get("id")
    base_id = given if isinstance(given, str) and given else path.stem
    items: list[TestCase] = []
    per_item: list[list[Problem]] = []
    used_anywhere: set[str] = set()
    for values in combos:
        data, used, found = substitute(doc, values)
        used_anywhere |= used
        item_doc = Doc(data, doc.marks, doc.key_marks, doc.file)
        case = _validate(item_doc, found)
        if case is not None:
            _finish(case, item_doc, base_id + item_suffix(values), path, values)
            found += check_case(case)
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
    paths: Iterable[str | Path], named: Iterable[Path] = ()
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
                items, found = _items(f, root)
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


def load_testcases(path: str | Path, named: Iterable[Path] = ()) -> list[TestCase]:
    """All test items at path (a file, or a directory searched recursively for *.yaml).

    named: the paths given on the command line, when path is one file found below them:
    without a project marker, the outermost named folder holding it is the project that
    `extends:` may reach (merge.project_root). Raises InputError listing every problem.
    """
    cases, problems = _load([path], named)
    if problems:
        raise InputError(problems)
    return cases


def validate_paths(paths: Iterable[str | Path]) -> list[Problem]:
    """Every problem in the test cases at paths (empty: all valid), for `hilbench validate`."""
    return _load(paths)[1]
