"""Reading and writing findings.yaml safely, keeping the user's comments where it can.

Reading: PyYAML's SafeLoader with a size bound (hilbench.yamlload), validated by the
pydantic Register; a bad file is an InputError naming file, line and field.

Writing changes as little text as it can: a finding that changed has its own block (from
its `- ` to the next finding's) written anew, new findings are appended after the last,
and everything else (the comments at the top, comments between findings, findings that
did not change) is kept byte for byte. Comments inside a rewritten finding's block are
lost. When the file is not a plain block list (flow style `findings: []`, anchors, a
layout this cannot follow), the file is written whole, its leading comment lines kept.
The result is read back and compared with what was meant before it replaces the file
(atomically), so a layout this did not foresee can never corrupt the register.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from hilbench.findings.model import Finding, Register
from hilbench.runner.results import write_atomically
from hilbench.yamlload import InputError, LoadedYaml, parse_yaml, read_yaml, validate

HEADER = (
    "# Findings register of this HIL test project (hilbench findings --help).\n"
    "# status: open -> fixed -> retest-passed -> closed; hilbench run --findings marks retests.\n"
)


def load_register(path: Path) -> Register:
    """The register at path; an empty one when the file does not exist yet."""
    if not path.exists():
        return Register()
    loaded = read_yaml(path)
    if loaded.data is None:
        return Register()
    _refuse_repeated_ids(loaded)
    return validate(Register, loaded)


def _refuse_repeated_ids(loaded: LoadedYaml) -> None:
    """An id given twice, at the line of its second use (the model's check knows no line)."""
    entries = loaded.data.get("findings") if isinstance(loaded.data, dict) else None
    if not isinstance(entries, list):
        return
    first: dict[str, int] = {}
    for i, entry in enumerate(entries):
        fid = entry.get("id") if isinstance(entry, dict) else None
        if not isinstance(fid, str):
            continue
        if fid in first:
            mark = loaded.mark_for(("findings", first[fid], "id"))
            at = f" (first at line {mark.line})" if mark else ""
            raise InputError([loaded.problem(("findings", i, "id"), f"{fid!r} given twice{at}")])
        first[fid] = i


def _dump_finding(f: Finding, dash_column: int) -> str:
    data = f.model_dump(mode="json", exclude_defaults=False)
    if not data["history"]:
        data.pop("history")
    text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)
    pad = " " * dash_column
    lines = text.splitlines()
    return "".join(
        (pad + ("- " if i == 0 else "  ") + line).rstrip() + "\n" for i, line in enumerate(lines)
    )


def _whole_file(old_text: str, register: Register) -> str:
    lead = []
    for line in old_text.splitlines(keepends=True):
        if line.strip() and not line.lstrip().startswith("#"):
            break
        lead.append(line)
    head = "".join(lead) or HEADER
    if not register.findings:
        return head + "findings: []\n"
    return head + "findings:\n" + "".join(_dump_finding(f, 2) for f in register.findings)


def _blocks(text: str, loaded: LoadedYaml) -> list[tuple[int, int]] | None:
    """(first line, end line) 0-based half-open of each finding's block, or None when the
    layout is not a block list of mappings, one `- ` per finding."""
    lines = text.splitlines(keepends=True)
    data = loaded.data
    if not isinstance(data, dict) or not isinstance(data.get("findings"), list):
        return None
    n = len(data["findings"])
    if n == 0:
        return None
    starts = []
    for i in range(n):
        mark = loaded.marks.get(("findings", i))
        if mark is None:
            return None
        line, col = mark.line - 1, mark.column - 1
        if col < 2 or lines[line][col - 2 : col] != "- ":
            return None  # flow style, or a layout this does not follow
        starts.append(line)
    ends = [*starts[1:], len(lines)]
    blocks = []
    for start, end in zip(starts, ends, strict=True):
        while end > start + 1 and (not lines[end - 1].strip() or lines[end - 1].lstrip()[0] == "#"):
            end -= 1  # comments before the next finding stay with it
        blocks.append((start, end))
    last_key = max((ln for ln, _ in _content_lines(lines)), default=0)
    if blocks[-1][1] <= last_key:  # keys after the list (another top-level key)
        return None
    return blocks


def _content_lines(lines: list[str]) -> list[tuple[int, str]]:
    return [(i, s) for i, s in enumerate(lines) if s.strip() and not s.lstrip().startswith("#")]


def register_text(old_text: str, old: Register, new: Register, file: str) -> str:
    """The file's new text: `old_text` (which holds `old`) changed to hold `new`."""
    if not old_text.strip() or not old.findings:
        return _whole_file(old_text, new)
    loaded = parse_yaml(old_text, file)
    blocks = _blocks(old_text, loaded)
    old_ids = [f.id for f in old.findings]
    new_ids = [f.id for f in new.findings]
    if blocks is None or new_ids[: len(old_ids)] != old_ids:
        return _whole_file(old_text, new)  # removed or reordered findings: write it whole
    lines = old_text.splitlines(keepends=True)
    mark = loaded.marks[("findings", 0)]
    dash = mark.column - 3
    out: list[str] = []
    pos = 0
    for (start, end), before, after in zip(blocks, old.findings, new.findings, strict=False):
        out += lines[pos:start]
        out.append("".join(lines[start:end]) if before == after else _dump_finding(after, dash))
        pos = end
    tail = lines[pos:]
    if tail and not tail[-1].endswith("\n"):
        tail[-1] += "\n"
    added = "".join(_dump_finding(f, dash) for f in new.findings[len(old_ids) :])
    if not tail:
        return "".join(out) + added
    # new findings go after the last finding, before trailing comments
    return "".join(out) + added + "".join(tail)


def write_register(path: Path, new: Register) -> None:
    """Write `new` to path, changing only what changed (see the module docstring)."""
    old_text = path.read_text(encoding="utf-8") if path.exists() else ""
    old = load_register(path)
    text = register_text(old_text, old, new, str(path))
    if _read_back(text, str(path)) != new:  # a layout the block edit got wrong
        text = _whole_file(old_text, new)
        if _read_back(text, str(path)) != new:
            raise RuntimeError(f"{path}: the register could not be written faithfully")
    write_atomically(path, text)


def _read_back(text: str, file: str) -> Register | None:
    try:
        loaded = parse_yaml(text, file)
        data: Any = loaded.data
        return Register.model_validate(data) if data is not None else Register()
    except Exception:
        return None
