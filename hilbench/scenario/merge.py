"""`extends:`: a test case written as changes to a base test case.

Mappings merge key by key (recursively); everything else, lists included, is replaced by
the extending file's value. A mapping that chooses another alternative replaces the base's
whole: a current or waves with another `model:`, a `control:` naming another kind than the
base's (reference, module, command, ardupilot); the same kind merges like any mapping.
`vessel: name` counts as `vessel: {fixture: name}` (so a child may add overrides).
The base's `id` is not inherited. Bases may extend further bases; a cycle is an error.

Containment: a test case may come from an untrusted pull request, so `extends:` reaches only
.yaml/.yml files inside the project: the nearest folder above the test case holding
`hilbench.toml`, `pyproject.toml` or `.git`, else the folder named on the command line
(`project_root`). Paths are compared after resolving symlinks, so neither `../..` nor a link
leads out. A file none of whose top-level keys is a test-case key is not a test case: it is
refused whole, and nothing of its content is shown.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hilbench.scenario.setup import CONTROL_KINDS
from hilbench.scenario.sources import Doc
from hilbench.scenario.testcase import TestCase
from hilbench.yamlload import InputError, Loc, Problem, read_yaml

NOT_INHERITED = ("id", "extends")
SHORTHANDS = ("vessel", "sensors")  # `vessel: minerva` is `vessel: {fixture: minerva}`
PROJECT_MARKERS = ("hilbench.toml", "pyproject.toml", ".git")
BASE_SUFFIXES = (".yaml", ".yml")


class NotATestCaseError(InputError):
    """A YAML mapping none of whose top-level keys is a test-case key: refused whole, its
    content never shown (it may be any file of the machine)."""

    def __init__(self, file: str, keys: int) -> None:
        self.keys = keys
        super().__init__([Problem(file, None, "", self.what() + " (its content is not shown)")])

    def what(self) -> str:
        return f"not a test case: none of its {self.keys} top-level keys is a test-case key"


def project_root(path: Path, given: Path | None = None) -> Path:
    """The folder whose files the test case at path may extend: the nearest folder above it
    holding a PROJECT_MARKERS entry; else `given` (the path named on the command line, its
    folder if it is a file); else the test case's own folder. Folders resolved, but not a
    test case that is itself a symlink: its project is where the link lies."""
    start = path.parent.resolve()
    for folder in (start, *start.parents):
        if any(_exists(folder / marker) for marker in PROJECT_MARKERS):
            return folder
    if given is None:
        return start
    top = given.resolve()
    return top if top.is_dir() else top.parent


def _exists(p: Path) -> bool:
    try:
        return p.exists()
    except OSError:
        return False


def inside(path: Path, root: Path) -> bool:
    """Whether path, symlinks resolved, lies under root."""
    try:
        return path.resolve().is_relative_to(root)
    except (OSError, RuntimeError, ValueError):  # a symlink loop, a NUL in the name
        return False


def read_doc(path: Path) -> Doc:
    doc = Doc.of(read_yaml(path))
    if doc.data is None:
        doc.data = {}
    if not isinstance(doc.data, dict):
        raise InputError([doc.problem((), "a test case is a mapping of keys (key: value)")])
    if doc.data and not any(key in TestCase.model_fields for key in doc.data):
        raise NotATestCaseError(doc.file, len(doc.data))
    for key in SHORTHANDS:
        if isinstance(doc.data.get(key), str):
            doc.data[key] = {"fixture": doc.data[key]}
            doc.marks[(key, "fixture")] = doc.marks[(key,)]
    return doc


def _replaces(b: dict[str, Any], c: dict[str, Any], loc: Loc) -> bool:
    """Whether the child's mapping chooses another alternative than the base's."""
    if "model" in b and "model" in c and b["model"] != c["model"]:
        return True
    if loc != ("control",):
        return False
    kinds_c = {k for k in c if k in CONTROL_KINDS}
    return bool(kinds_c) and kinds_c != {k for k in b if k in CONTROL_KINDS}


def resolve_extends(path: Path, chain: tuple[Path, ...] = (), root: Path | None = None) -> Doc:
    """The document at path with its `extends:` chain merged under it; bases only from
    under root (default: project_root(path))."""
    root = project_root(path) if root is None else root
    doc = read_doc(path)
    ref = doc.data.get("extends")
    if ref is None:
        return doc
    base_path = _base_path(doc, path, ref, root)
    seen = (*chain, path.resolve())
    if base_path in seen:
        names = " -> ".join(p.name for p in (*seen[seen.index(base_path) :], base_path))
        raise InputError([doc.problem(("extends",), f"extends cycle: {names}")])
    try:
        base = resolve_extends(base_path, seen, root)
    except NotATestCaseError as exc:
        if Path(exc.problems[0].file) != base_path:
            raise
        message = f"{ref} is {exc.what()} (its content is not shown)"
        raise InputError([doc.problem(("extends",), message)]) from None
    for key in NOT_INHERITED:
        base.data.pop(key, None)
    return merge(base, doc)


def _base_path(doc: Doc, path: Path, ref: Any, root: Path) -> Path:
    """The resolved path of the base `extends: ref` names, refused unless it is a .yaml or
    .yml file under root. The base is not opened before it passes."""

    def refuse(message: str) -> InputError:
        return InputError([doc.problem(("extends",), message)])

    if not isinstance(ref, str) or not ref.strip() or "\0" in ref:
        raise refuse("expected the path of a base test case")
    candidate = path.parent / ref
    if not inside(candidate, root):
        raise refuse(f"{ref} is outside the project ({root}); extends: reaches only files under it")
    if not ref.endswith(BASE_SUFFIXES):
        raise refuse(f"{ref}: a base test case is a .yaml or .yml file")
    base_path = candidate.resolve()
    try:
        found = base_path.is_file()
    except OSError:
        found = False
    if not found:
        raise refuse(f"base test case not found: {ref}")
    return base_path


def merge(base: Doc, child: Doc) -> Doc:
    out = Doc(None, file=child.file)
    out.data = _merge(base, child, (), out)
    return out


def _merge(base: Doc, child: Doc, loc: Loc, out: Doc) -> Any:
    b, c = _at(base.data, loc), _at(child.data, loc)
    if not (isinstance(b, dict) and isinstance(c, dict)) or _replaces(b, c, loc):
        return _copy(child, loc, out)
    _copy_marks(child, loc, out)
    merged: dict[str, Any] = {}
    for key in [*b, *(k for k in c if k not in b)]:
        sub = (*loc, key)
        if key in b and key in c:
            merged[key] = _merge(base, child, sub, out)
        else:
            merged[key] = _copy(child if key in c else base, sub, out)
    return merged


def _at(data: Any, loc: Loc) -> Any:
    for part in loc:
        data = data[part]
    return data


def _copy_marks(src: Doc, loc: Loc, out: Doc) -> None:
    if loc in src.marks:
        out.marks[loc] = src.marks[loc]
    if loc in src.key_marks:
        out.key_marks[loc] = src.key_marks[loc]


def _copy(src: Doc, loc: Loc, out: Doc) -> Any:
    """The subtree of src at loc, with its marks."""
    _copy_marks(src, loc, out)
    value = _at(src.data, loc)
    if isinstance(value, dict):
        return {k: _copy(src, (*loc, k), out) for k in value}
    if isinstance(value, list):
        return [_copy(src, (*loc, i), out) for i in range(len(value))]
    return value


__all__ = ["InputError", "Problem", "merge", "project_root", "read_doc", "resolve_extends"]
