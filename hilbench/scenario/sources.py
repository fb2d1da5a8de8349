"""Where each value of a test case came from: file, line and column, across `extends:`.

A `Doc` is plain YAML data with the (file, mark) of every node and every mapping key, keyed
by the node's location (a tuple of keys and indices, as in pydantic error locations).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from hilbench.yamlload import LoadedYaml, Loc, Mark, Problem, format_loc

Place = tuple[str, Mark]


@dataclass
class Doc:
    data: Any
    marks: dict[Loc, Place] = field(default_factory=dict)
    key_marks: dict[Loc, Place] = field(default_factory=dict)
    file: str = ""

    @classmethod
    def of(cls, loaded: LoadedYaml) -> Doc:
        f = loaded.file
        return cls(
            loaded.data,
            {loc: (f, m) for loc, m in loaded.marks.items()},
            {loc: (f, m) for loc, m in loaded.key_marks.items()},
            f,
        )

    def place(self, loc: Loc) -> tuple[str, Mark | None]:
        """The deepest existing node along loc."""
        loc = tuple(loc)
        while loc:
            if loc in self.marks:
                return self.marks[loc]
            loc = loc[:-1]
        return self.marks.get((), (self.file, None))  # type: ignore[return-value]

    def problem(
        self, loc: Loc, message: str, key: bool = False, offset: int | None = None
    ) -> Problem:
        """A problem at loc (at its key if `key`), `offset` characters into a text value."""
        place = self.key_marks.get(tuple(loc)) if key else None
        file, mark = place if place else self.place(loc)
        if offset is not None and mark is not None:
            mark, message = mark_in_text(file, mark, offset, message)
        return Problem(file, mark, format_loc(loc), message)


def _child(node: Any, part: int | str) -> tuple[bool, Any]:
    """(True, node[part]) if part indexes the data node, else (False, None)."""
    if isinstance(node, dict) and part in node:
        return True, node[part]
    if isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
        return True, node[part]
    return False, None


def data_loc(data: Any, loc: Loc, keep_last: bool = False) -> Loc:
    """loc without the parts that do not index the data (pydantic's union member tags).

    keep_last: keep a last part that is absent from the data (the name of a missing field).
    """
    out: list[int | str] = []
    node = data
    for i, part in enumerate(loc):
        found, child = _child(node, part)
        if not found and not (keep_last and i == len(loc) - 1):
            continue  # a tag like 'constant' or 'float'
        node = child
        out.append(part)
    return tuple(out)


def _lines(file: str) -> tuple[str, ...]:
    try:
        return _lines_of(file, Path(file).stat().st_mtime_ns)
    except OSError:
        return ()


@lru_cache(maxsize=256)
def _lines_of(file: str, mtime_ns: int) -> tuple[str, ...]:
    try:
        return tuple(Path(file).read_text(encoding="utf-8").splitlines())
    except (OSError, UnicodeDecodeError):
        return ()


def _segments(lines: tuple[str, ...], mark: Mark) -> list[tuple[int, int, str]]:
    """(line, column, text) of each line of the scalar starting at mark, in reading order.

    YAML folds the lines of a multi-line plain, quoted or `>` scalar with one space, and
    keeps `|` scalars' newlines: either way one character joins two segments. Block
    scalars start on the line after their indicator, at the block's indentation.
    """
    first = lines[mark.line - 1]
    start = mark.column - 1
    if first[start : start + 1] in ("|", ">"):
        body = lines[mark.line :]
        if not body or not body[0].strip():
            return []
        indent = len(body[0]) - len(body[0].lstrip())
        out = []
        for i, line in enumerate(body):
            if line.strip() and len(line) - len(line.lstrip()) < indent:
                break
            out.append((mark.line + 1 + i, indent, line[indent:]))
        return out
    if first[start : start + 1] in ("'", '"'):
        start += 1
    out = [(mark.line, start, first[start:])]
    for i, line in enumerate(lines[mark.line :]):
        if not line.startswith(" ") or ":" in line.split("#")[0].split("'")[0]:
            break  # the next key: the scalar ended on the lines before
        stripped = line.lstrip()
        out.append((mark.line + 1 + i, len(line) - len(stripped), stripped))
    return out


def mark_in_text(file: str, mark: Mark, offset: int, message: str) -> tuple[Mark, str]:
    """The mark `offset` characters into the text of the scalar that starts at `mark`.

    Exact for plain, quoted and block scalars without escape sequences; when the file cannot
    be read back the mark of the scalar is kept and the character is named instead.
    """
    lines = _lines(file)
    if 0 < mark.line <= len(lines):
        remaining = offset
        for line, column, text in _segments(lines, mark):
            if remaining <= len(text):
                return Mark(line, column + remaining + 1), message
            remaining -= len(text) + 1
    return mark, f"{message} (character {offset + 1} of the text)"
