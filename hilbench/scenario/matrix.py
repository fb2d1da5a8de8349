"""`matrix:`: one test case file expands into one item per combination of values.

    id: thruster-loss
    matrix: {thruster: ["1", "2"], seed: [1, 2, 3]}
    seed: ${seed}                          # the whole string: the value keeps its type (int)
    events: [{at: 60, thruster_failure: {thruster: "${thruster}", mode: loss}}]

gives six items, thruster-loss[thruster=1,seed=1] ... thruster-loss[thruster=2,seed=3].
`${name}` inside a longer string is replaced by the value's text; `$${` writes a literal `${`.

A parameter may instead draw its values from the vehicle (hilbench.scenario.vehicle), so
that one case covers every thruster or sensor the vessel has, whichever vessel that is:

    matrix: {thruster: {from: thrusters, where: {axis: horizontal}}}
    matrix: {sensor: {from: sensors, where: {kind: hipap}}}

gives one item per horizontal thruster id (per HiPAP name), sorted by value as numbers where
they are numbers (`2` before `10`). A vessel with none gives no items: the case is SKIPPED
with that reason (loader), as an unmet `requires:` is.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable
from typing import Any

from hilbench.printable import first_unsafe
from hilbench.scenario.bounds import MAX_MATRIX_ITEMS
from hilbench.scenario.sources import Doc
from hilbench.scenario.vehicle import (
    VEHICLE_PLACEHOLDERS,
    VEHICLE_PREFIX,
    VehicleError,
    VehicleFacts,
)
from hilbench.yamlload import Loc, Problem

PLACEHOLDER = re.compile(r"\$\$\{|\$\{([^}]*)\}")
PARAMETER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
MAX_ITEMS = MAX_MATRIX_ITEMS
Scalar = str | int | float | bool
DRAWN_FROM = {"thrusters": ("axis",), "sensors": ("kind",)}
NUMBER = re.compile(r"-?\d+(?:\.\d+)?")
SCALED = re.compile(r"\s*(?P<factor>\d+(?:\.\d+)?)\s*\*\s*(?P<name>vessel\.[A-Za-z_.]+)\s*")


class EmptyDraw(Exception):  # noqa: N818 (a skip, not an error)
    """A fixture-drawn parameter the vehicle has no value for: the case does not apply."""


def natural_key(value: Scalar) -> tuple[tuple[int, Any], ...]:
    """Numbers in a value compare as numbers: "2" before "10"."""
    text = value_text(value)
    key: list[tuple[int, Any]] = []
    pos = 0
    for m in NUMBER.finditer(text):
        key += [(0, text[pos : m.start()]), (1, float(m.group()))]
        pos = m.end()
    key.append((0, text[pos:]))
    return tuple(key)


def drawn_values(
    doc: Doc, name: str, spec: dict[str, Any], facts: Callable[[], VehicleFacts]
) -> tuple[list[Scalar], list[Problem]]:
    """The values of `{from: thrusters|sensors, where: {...}}` on this vehicle, sorted."""
    loc = ("matrix", name)
    unknown = sorted(str(k) for k in spec if k not in ("from", "where"))
    if unknown:
        message = f"unknown key {unknown[0]!r}; a drawn parameter is {{from: ..., where: {{...}}}}"
        return [], [doc.problem((*loc, unknown[0]), message, True)]
    source = spec.get("from")
    if source not in DRAWN_FROM:
        known = ", ".join(DRAWN_FROM)
        return [], [doc.problem((*loc, "from"), f"draws from one of {known}, not {source!r}")]
    where = spec.get("where") or {}
    if not isinstance(where, dict):
        return [], [doc.problem((*loc, "where"), "expected a mapping: field -> value")]
    for key, want in where.items():
        if key not in DRAWN_FROM[source]:
            known = ", ".join(DRAWN_FROM[source])
            message = f"{source} are selected by {known}, not {key!r}"
            return [], [doc.problem((*loc, "where", key), message, True)]
        if not isinstance(want, str):
            return [], [doc.problem((*loc, "where", key), "expected a word, e.g. horizontal")]
    try:
        vehicle = facts()
    except VehicleError as exc:
        return [], [doc.problem(("vessel",), str(exc))]
    if source == "thrusters":
        items = [(t.id, {"axis": t.axis}) for t in vehicle.thrusters]
    else:
        items = [(s.name, {"kind": s.kind}) for s in vehicle.sensors]
    chosen = [v for v, fields in items if all(fields[k] == w for k, w in where.items())]
    if not chosen:
        what = ", ".join(f"{k} {w}" for k, w in where.items()) or "any"
        owner = vehicle.propulsion if source == "thrusters" else vehicle.sensor_pack
        raise EmptyDraw(f"needs a {source[:-1]} with {what}; {owner} has none ({name})")
    return sorted(chosen, key=natural_key), []


def value_text(value: Scalar) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _no_vehicle() -> VehicleFacts:
    raise VehicleError("a drawn matrix needs the case's vehicle")


def matrix_combinations(
    doc: Doc, facts: Callable[[], VehicleFacts] = _no_vehicle
) -> tuple[list[dict[str, Scalar]], list[Problem]]:
    """The combinations of the document's matrix ([{}] without one), or the problems.

    facts: the case's vehicle, for parameters drawn from it. Raises EmptyDraw when one draws
    nothing on this vehicle."""
    if "matrix" not in doc.data:
        return [{}], []
    m = doc.data["matrix"]
    problems: list[Problem] = []
    if isinstance(m, dict):
        m = dict(m)
        for name, values in m.items():
            if isinstance(values, dict) and isinstance(name, str):
                m[name], found = drawn_values(doc, name, values, facts)
                if found:
                    return [], found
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
            problems.append(
                doc.problem(loc, "expected a list of values, or {from: thrusters|sensors, ...}")
            )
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


def substitute(
    doc: Doc, values: dict[str, Scalar], vehicle: dict[str, Any] | None = None
) -> tuple[Any, set[str], list[Problem]]:
    """The data with ${name} replaced (the matrix itself left out), the names used, problems.

    vehicle: the `${vessel.…}` capability values of the case's vehicle (VehicleFacts), when
    the case writes any; a matrix parameter of the same name wins."""
    used: set[str] = set()
    known_values: dict[str, Any] = {**(vehicle or {}), **values}

    def scaled(name: str) -> tuple[bool, Any]:
        """`${1.6 * vessel.max_speed.sway}`: a factor times a vehicle number (four figures)."""
        m = SCALED.fullmatch(name)
        if m is None or not isinstance(known_values.get(m["name"]), int | float):
            return False, None
        return True, float(f"{float(m['factor']) * known_values[m['name']]:.4g}")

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
            if name in known_values:
                used.add(name)
                return known_values[name]
            ok, value = scaled(name)
            if ok:
                return value

        def repl(m: re.Match[str]) -> str:
            if m.group(1) is None:
                return "${"
            name = m.group(1).strip()
            ok, value = scaled(name)
            if ok:
                return value_text(value)
            if name not in known_values:
                known = ", ".join(values) if values else "none: the test case has no matrix"
                message = f"unknown placeholder ${{{name}}}; matrix parameters: {known}"
                if name.startswith(VEHICLE_PREFIX):
                    message = f"unknown placeholder ${{{name}}}; the vehicle's are " + ", ".join(
                        f"${{{n}}}" for n in VEHICLE_PLACEHOLDERS
                    )
                problems.append(doc.problem(loc, message))
                return m.group()
            used.add(name)
            return value_text(known_values[name])

        return PLACEHOLDER.sub(repl, s)

    return walk(doc.data, ()), used, problems
