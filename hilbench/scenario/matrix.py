"""`matrix:`: one test case file expands into one item per combination of values.

    id: thruster-loss
    matrix: {thruster: ["1", "2"], seed: [1, 2, 3]}
    seed: ${seed}                          # the whole string: the value keeps its type (int)
    events: [{at: 60, thruster_failure: {thruster: "${thruster}", mode: loss}}]

gives six items, thruster-loss[thruster=1,seed=1] ... thruster-loss[thruster=2,seed=3].
`${name}` inside a longer string is replaced by the value's text; `$${` writes a literal `${`.
"""

from __future__ import annotations

import itertools
import re
from typing import Any

from hilbench.printable import first_unsafe
from hilbench.scenario.bounds import MAX_MATRIX_ITEMS
from hilbench.scenario.sources import Doc
from hilbench.yamlload import Loc, Problem

PLACEHOLDER = re.compile(r"\$\$\{|\$\{([^}]*)\}")
PARAMETER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
MAX_ITEMS = MAX_MATRIX_ITEMS
Scalar = str | int | float | bool


def value_text(value: Scalar) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def matrix_combinations(doc: Doc) -> tuple[list[dict[str, Scalar]], list[Problem]]:
    """The combinations of the document's matrix ([{}] without one), or the problems."""
    if "matrix" not in doc.data:
        return [{}], []
    m = doc.data["matrix"]
    problems: list[Problem] = []
    if not isinstance(m, dict):
        return [], [doc.problem(("matrix",), "expected a mapping: parameter -> list of values")]
    if not m:
        return [], [doc.problem(("matrix",), "the matrix expands to nothing (no parameters)")]
    for name, values in m.items():
        loc = ("matrix", name)
        if not isinstance(name, str) or not PARAMETER.match(name):
            problems.append(
                doc.problem(loc, "a parameter name is a word: letters, digits, _", True)
            )
        elif not isinstance(values, list):
            problems.append(doc.problem(loc, "expected a list of values"))
        elif not values:
            problems.append(
                doc.problem(loc, f"the matrix expands to nothing ({name} has no values)")
            )
        else:
            for i, v in enumerate(values):
                if not isinstance(v, str | int | float | bool):
                    problems.append(doc.problem((*loc, i), "a matrix value is a number or text"))
                elif isinstance(v, str) and first_unsafe(v) is not None:
                    message = (
                        f"holds the control or bidirectional character {first_unsafe(v)}; "
                        "a matrix value goes into the item's id, which may not"
                    )
                    problems.append(doc.problem((*loc, i), message))
            texts = [value_text(v) for v in values]
            if len(set(texts)) != len(texts):
                problems.append(doc.problem(loc, "values repeat: items would share an id"))
    if problems:
        return [], problems
    count = 1
    for values in m.values():
        count *= len(values)
    if count > MAX_ITEMS:
        message = f"{count} items; one file may expand into at most {MAX_ITEMS}"
        return [], [doc.problem(("matrix",), message)]
    names = list(m)
    return [dict(zip(names, combo, strict=True)) for combo in itertools.product(*m.values())], []


def item_suffix(values: dict[str, Scalar]) -> str:
    if not values:
        return ""
    return "[" + ",".join(f"{k}={value_text(v)}" for k, v in values.items()) + "]"


def substitute(doc: Doc, values: dict[str, Scalar]) -> tuple[Any, set[str], list[Problem]]:
    """The data with ${name} replaced (the matrix itself left out), the names used, problems."""
    used: set[str] = set()
    problems: list[Problem] = []

    def walk(node: Any, loc: Loc) -> Any:
        if isinstance(node, dict):
            return {k: walk(v, (*loc, k)) for k, v in node.items() if loc or k != "matrix"}
        if isinstance(node, list):
            return [walk(v, (*loc, i)) for i, v in enumerate(node)]
        if isinstance(node, str) and "$" in node:
            return text(node, loc)
        return node

    def text(s: str, loc: Loc) -> Any:
        whole = PLACEHOLDER.fullmatch(s)
        if whole and whole.group(1) is not None:
            name = whole.group(1).strip()
            if name in values:
                used.add(name)
                return values[name]

        def repl(m: re.Match[str]) -> str:
            if m.group(1) is None:
                return "${"
            name = m.group(1).strip()
            if name not in values:
                known = ", ".join(values) if values else "none: the test case has no matrix"
                problems.append(
                    doc.problem(loc, f"unknown placeholder ${{{name}}}; matrix parameters: {known}")
                )
                return m.group()
            used.add(name)
            return value_text(values[name])

        return PLACEHOLDER.sub(repl, s)

    return walk(doc.data, ()), used, problems
