"""Safe YAML loading that remembers where every value came from.

Every fixture and test case is untrusted input: it is parsed with PyYAML's SafeLoader only,
bounded in size, and validated by a pydantic model. When validation fails, the error names
the file, the line and column of the offending value, the dotted path of the field, and
what was expected, e.g.

    testcases/fmea/hipap-freeze.yaml:14:5: events[2].fault.sensor: unknown sensor 'hipap2'
"""

from __future__ import annotations

import difflib
import stat
import types
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar, Union, get_args, get_origin

import yaml
from pydantic import BaseModel, ValidationError

from hilbench.printable import visible

MAX_YAML_BYTES = 2_000_000
MAX_YAML_VALUES = 200_000  # aliases can make a small file expand to billions of values

M = TypeVar("M", bound=BaseModel)

Loc = tuple[int | str, ...]


@dataclass(frozen=True)
class Mark:
    line: int  # 1-based
    column: int  # 1-based


@dataclass(frozen=True)
class Problem:
    file: str
    mark: Mark | None
    path: str  # dotted field path, e.g. "events[2].fault.sensor"
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.mark.line}:{self.mark.column}" if self.mark else self.file
        text = f"{where}: {self.path}: {self.message}" if self.path else f"{where}: {self.message}"
        return visible(text)  # a key or value echoed from a file may hold control characters


class InputError(Exception):
    """One or more problems in a user's file. str() gives one line per problem."""

    def __init__(self, problems: Sequence[Problem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


@dataclass
class LoadedYaml:
    """Plain data (dicts, lists, scalars) plus the source position of every node."""

    file: str
    data: Any
    marks: dict[Loc, Mark]  # position of each value
    key_marks: dict[Loc, Mark]  # position of each mapping key, by the key's full location

    def mark_for(self, loc: Loc) -> Mark | None:
        """The mark of the deepest existing node along loc (a pydantic error location)."""
        loc = tuple(loc)
        while loc:
            if loc in self.marks:
                return self.marks[loc]
            loc = loc[:-1]
        return self.marks.get(())

    def problem(self, loc: Loc, message: str) -> Problem:
        return Problem(self.file, self.mark_for(loc), format_loc(loc), message)


class _UniqueKeyLoader(yaml.SafeLoader):
    """SafeLoader that refuses duplicate mapping keys (a silent override is a bug source)."""


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> Any:
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)  # type: ignore[no-untyped-call]
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
    _construct_mapping,  # type: ignore[arg-type]
)


class _TooLargeError(Exception):
    pass


def _collect_marks(
    node: yaml.Node, loc: Loc, marks: dict[Loc, Mark], key_marks: dict[Loc, Mark]
) -> None:
    if len(marks) >= MAX_YAML_VALUES:
        raise _TooLargeError
    marks[loc] = Mark(node.start_mark.line + 1, node.start_mark.column + 1)
    if isinstance(node, yaml.MappingNode):
        for key_node, value_node in node.value:
            key = key_node.value
            key_marks[(*loc, key)] = Mark(
                key_node.start_mark.line + 1, key_node.start_mark.column + 1
            )
            _collect_marks(value_node, (*loc, key), marks, key_marks)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _collect_marks(item, (*loc, i), marks, key_marks)


def parse_yaml(text: str, file: str) -> LoadedYaml:
    """Parse YAML text safely; raise InputError with the position of a syntax error."""
    if len(text.encode("utf-8", errors="replace")) > MAX_YAML_BYTES:
        raise InputError([Problem(file, None, "", f"file larger than {MAX_YAML_BYTES} bytes")])
    try:
        # one parse: the node graph gives the marks, the same graph the data
        loader = _UniqueKeyLoader(text)  # a SafeLoader subclass: no python tags
        try:
            node = loader.get_single_node()
            data = loader.construct_document(node) if node is not None else None
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = Mark(mark.line + 1, mark.column + 1) if mark else None
        raise InputError([Problem(file, where, "", f"YAML syntax: {exc.problem}")]) from None
    except yaml.YAMLError as exc:
        raise InputError([Problem(file, None, "", f"YAML syntax: {exc}")]) from None
    except RecursionError:  # PyYAML composes recursively
        raise InputError([Problem(file, None, "", "YAML nested too deeply")]) from None
    except ValueError as exc:  # an integer of over 4300 digits, a date like 2026-13-01
        message = f"a value that cannot be read: {str(exc).split(';')[0]}"
        raise InputError([Problem(file, None, "", message)]) from None
    marks: dict[Loc, Mark] = {}
    key_marks: dict[Loc, Mark] = {}
    if node is not None:
        try:
            _collect_marks(node, (), marks, key_marks)
        except _TooLargeError:
            message = f"more than {MAX_YAML_VALUES} values (are aliases expanding?)"
            raise InputError([Problem(file, None, "", message)]) from None
        except RecursionError:
            raise InputError([Problem(file, None, "", "YAML nested too deeply")]) from None
    return LoadedYaml(file, data, marks, key_marks)


def read_yaml(path: str | Path) -> LoadedYaml:
    """Read and parse a YAML file (bounded size); errors name the file."""
    p = Path(path)
    too_large = InputError([Problem(str(p), None, "", f"file larger than {MAX_YAML_BYTES} bytes")])
    try:
        info = p.stat()
        if not stat.S_ISREG(info.st_mode):  # a pipe or a device would block or never end
            raise InputError([Problem(str(p), None, "", "not a regular file")])
        if info.st_size > MAX_YAML_BYTES:
            raise too_large
        with p.open("rb") as f:
            raw = f.read(MAX_YAML_BYTES + 1)  # bounded: a file may grow, /proc files say 0
        if len(raw) > MAX_YAML_BYTES:
            raise too_large
        text = raw.decode("utf-8")
    except OSError as exc:
        raise InputError([Problem(str(p), None, "", f"cannot read: {exc.strerror}")]) from None
    except UnicodeDecodeError:
        raise InputError([Problem(str(p), None, "", "not UTF-8 text")]) from None
    return parse_yaml(text, str(p))


def format_loc(loc: Iterable[int | str]) -> str:
    """('events', 2, 'fault', 'sensor') -> 'events[2].fault.sensor'."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """The pydantic models a field's type can hold (through Optional, unions, lists...)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    origin = get_origin(annotation)
    if origin in (Union, types.UnionType) or origin is not None:
        return [m for arg in get_args(annotation) for m in _models_in(arg)]
    return []


def keys_at(model: type[BaseModel], loc: Loc) -> list[str]:
    """The keys the models at `loc` (a mapping's location in the data) accept."""
    models = [model]
    for part in loc:
        if isinstance(part, int):
            continue  # a list's item: the same models as the list's
        fields = [m.model_fields[part] for m in models if part in m.model_fields]
        models = [sub for f in fields for sub in _models_in(f.annotation)]
    names = [n for m in models for n in m.model_fields]
    names += [f.alias for m in models for f in m.model_fields.values() if f.alias]
    return list(dict.fromkeys(names))


def unknown_key_message(key: Any, known: Sequence[str]) -> str:
    close = difflib.get_close_matches(str(key), list(known), n=2) if isinstance(key, str) else []
    return f"unknown key; did you mean {' or '.join(close)}?" if close else "unknown key"


def problems_from_validation(
    exc: ValidationError,
    loaded: LoadedYaml,
    prefix: Loc = (),
    model: type[BaseModel] | None = None,
) -> list[Problem]:
    """Turn a pydantic ValidationError into positioned problems.

    prefix: where the validated data sits inside the loaded document.
    """
    problems = []
    for err in exc.errors(include_url=False):
        # pydantic puts the tag of a discriminated/tagged union into loc; drop non-data parts
        loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p.startswith("function-")))
        full = (*prefix, *loc)
        message = err["msg"]
        if err["type"] == "extra_forbidden":
            mark = loaded.key_marks.get(full) or loaded.mark_for(full)
            known = keys_at(model, loc[:-1]) if model is not None and loc else []
            message = unknown_key_message(loc[-1] if loc else None, known)
            problems.append(Problem(loaded.file, mark, format_loc(full), message))
            continue
        if err["type"] == "missing":
            message = "required field missing"
        problems.append(loaded.problem(full, message))
    return problems


def validate(model: type[M], loaded: LoadedYaml, data: Any = None, prefix: Loc = ()) -> M:
    """Validate loaded (or a part of it, `data` found at `prefix`) against a pydantic model."""
    payload = loaded.data if data is None else data
    try:
        return model.model_validate(payload)
    except ValidationError as exc:
        raise InputError(problems_from_validation(exc, loaded, prefix, model)) from None


def load_model(model: type[M], path: str | Path) -> M:
    """Read a YAML file and validate it as `model`, raising InputError on any problem."""
    return validate(model, read_yaml(path))
