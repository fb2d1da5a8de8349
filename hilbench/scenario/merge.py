"""`extends:`: a test case written as changes to a base test case.

Mappings merge key by key (recursively); everything else, lists included, is replaced by
the extending file's value. A mapping that chooses another alternative replaces the base's
whole: a current or waves with another `model:`, a `control:` naming another kind than the
base's (reference, module, command, ardupilot); the same kind merges like any mapping.
`vessel: name` counts as `vessel: {fixture: name}` (so a child may add overrides).
The base's `id` is not inherited. Bases may extend further bases; a cycle is an error.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hilbench.scenario.setup import CONTROL_KINDS
from hilbench.scenario.sources import Doc
from hilbench.yamlload import InputError, Loc, Problem, read_yaml

NOT_INHERITED = ("id", "extends")
SHORTHANDS = ("vessel", "sensors")  # `vessel: minerva` is `vessel: {fixture: minerva}`


def read_doc(path: Path) -> Doc:
    doc = Doc.of(read_yaml(path))
    if doc.data is None:
        doc.data = {}
    if not isinstance(doc.data, dict):
        raise InputError([doc.problem((), "a test case is a mapping of keys (key: value)")])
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


def resolve_extends(path: Path, chain: tuple[Path, ...] = ()) -> Doc:
    """The document at path with its `extends:` chain merged under it."""
    doc = read_doc(path)
    ref = doc.data.get("extends")
    if ref is None:
        return doc
    if not isinstance(ref, str) or not ref.strip():
        raise InputError([doc.problem(("extends",), "expected the path of a base test case")])
    base_path = (path.parent / ref).resolve()
    seen = (*chain, path.resolve())
    if base_path in seen:
        names = " -> ".join(p.name for p in (*seen[seen.index(base_path) :], base_path))
        raise InputError([doc.problem(("extends",), f"extends cycle: {names}")])
    if not base_path.is_file():
        raise InputError([doc.problem(("extends",), f"base test case not found: {ref}")])
    base = resolve_extends(base_path, seen)
    for key in NOT_INHERITED:
        base.data.pop(key, None)
    return merge(base, doc)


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


__all__ = ["InputError", "Problem", "merge", "read_doc", "resolve_extends"]
