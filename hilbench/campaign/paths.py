"""Dotted paths into a test case's plain data: `environment.current.speed`, `events[1].at`,
`sensors.overrides.hipap.noise_std`, and `events[+]` (append to the list)."""

from __future__ import annotations

import copy
import re
from typing import Any

_PART = re.compile(r"([A-Za-z_][A-Za-z0-9_\-]*)|\[(\d+|\+)\]")
APPEND = "+"
PathPart = str | int


class PathError(ValueError):
    pass


def parse_path(text: str) -> tuple[PathPart, ...]:
    """'events[1].thruster_failure.thruster' -> ('events', 1, 'thruster_failure', 'thruster')."""
    parts: list[PathPart] = []
    pos = 0
    while pos < len(text):
        if parts and text[pos] == "." and not text.startswith(".[", pos):
            pos += 1
        m = _PART.match(text, pos)
        if not m:
            raise PathError(f"{text!r}: expected a key or [index] at character {pos + 1}")
        if m.group(1) is not None:
            parts.append(m.group(1))
        else:
            index = m.group(2)
            parts.append(APPEND if index == APPEND else int(index))
        pos = m.end()
    if not parts or not isinstance(parts[0], str):
        raise PathError(f"{text!r}: a path starts with a key of the test case")
    if APPEND in parts[:-1]:
        raise PathError(f"{text!r}: [+] (append) can only end a path")
    return tuple(parts)


def set_path(data: dict[str, Any], path: tuple[PathPart, ...], value: Any) -> None:
    """Set the value at path in data (in place), creating mappings on the way; `[+]` appends
    (a None value appends nothing: the axis value 'none', e.g. no thruster failure)."""
    node: Any = data
    for i, part in enumerate(path[:-1]):
        nxt = path[i + 1]
        if isinstance(part, int):
            if not isinstance(node, list) or not -len(node) <= part < len(node):
                raise PathError(f"no element [{part}] at {_text(path[: i + 1])}")
            node = node[part]
            continue
        if not isinstance(node, dict):
            raise PathError(f"{_text(path[:i])} is not a mapping")
        if part not in node or node[part] is None:
            node[part] = [] if nxt == APPEND else {}
        node = node[part]
    last = path[-1]
    if last == APPEND:
        if not isinstance(node, list):
            raise PathError(f"{_text(path[:-1])} is not a list")
        if value is not None:
            node.append(copy.deepcopy(value))
    elif isinstance(last, int):
        if not isinstance(node, list) or not -len(node) <= last < len(node):
            raise PathError(f"no element [{last}] at {_text(path)}")
        node[last] = copy.deepcopy(value)
    else:
        if not isinstance(node, dict):
            raise PathError(f"{_text(path[:-1])} is not a mapping")
        node[last] = copy.deepcopy(value)


def fill(template: Any, value: Any) -> Any:
    """The template with every "${value}" replaced: the whole string keeps the value's type,
    inside a longer string its text (as a test case's matrix does)."""
    if isinstance(template, dict):
        return {k: fill(v, value) for k, v in template.items()}
    if isinstance(template, list):
        return [fill(v, value) for v in template]
    if isinstance(template, str):
        if template == "${value}":
            return value
        return template.replace("${value}", str(value))
    return template


def _text(path: tuple[PathPart, ...]) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) or p == APPEND else (f".{p}" if out else p)
    return out or "the test case"
