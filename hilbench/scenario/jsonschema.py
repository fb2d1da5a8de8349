"""The JSON Schema of a test case (`hilbench schema`), for editors to complete and check YAML.

Generated from the pydantic models, so it cannot drift from what the loader accepts; the
descriptions carry the units. Added by hand: an event's "exactly one trigger, exactly one
action" as oneOf; the `vessel: name` shorthand; that a file with `extends:` needs no required
keys (its base has them, a vessel's fixture too); and that a `${name}` matrix placeholder
or a `${vessel.…}` capability may stand for any number or boolean.
"""

from __future__ import annotations

from typing import Any

from hilbench.scenario.events import ACTIONS
from hilbench.scenario.setup import CONTROL_KINDS
from hilbench.scenario.testcase import TestCase

SCHEMA_ID = "https://hilbench.example/schemas/testcase.json"
SUBSCHEMAS = frozenset(
    {"anyOf", "oneOf", "allOf", "prefixItems", "items", "additionalProperties"}
    | {"if", "then", "else"}
)
# ${name} of a matrix parameter, ${vessel.max_speed.sway} of the vehicle, or a factor of one
PLACEHOLDER = {
    "type": "string",
    "pattern": r"^\$\{\s*(\d+(\.\d+)?\s*\*\s*)?[A-Za-z_][A-Za-z0-9_.]*\s*\}$",
}


def testcase_json_schema() -> dict[str, Any]:
    schema = TestCase.model_json_schema(mode="validation")
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["$id"] = SCHEMA_ID
    schema["title"] = "hilbench test case"
    schema["if"] = {"required": ["extends"]}
    schema["then"] = {}
    schema["else"] = {"required": schema.pop("required")}
    defs = schema["$defs"]
    for key in ("vessel", "sensors"):  # the shorthand `vessel: minerva`
        prop = schema["properties"][key]
        ref = prop.pop("$ref")
        name = {"type": "string", "description": "fixture name"}
        prop["anyOf"] = [name, {"$ref": ref}]
        # an extending file may give only overrides: the fixture is its base's
        loose = {k: v for k, v in defs[ref.rsplit("/", 1)[-1]].items() if k != "required"}
        schema["then"].setdefault("properties", {})[key] = {"anyOf": [name, loose]}
        schema["properties"][key] = {k: v for k, v in prop.items() if k != "anyOf"}
        schema["else"].setdefault("properties", {})[key] = {"anyOf": prop["anyOf"]}
    defs["Event"]["allOf"] = [
        {"oneOf": [{"required": ["at"]}, {"required": ["when"]}]},
        {"oneOf": [{"required": [a]} for a in ACTIONS]},
    ]
    defs["ControlSetup"]["oneOf"] = [{"required": [k]} for k in CONTROL_KINDS]
    _allow_placeholders(schema)
    return schema


def _allow_placeholders(node: Any) -> None:
    """Wherever a number, integer or boolean is expected, also accept "${name}"."""
    if isinstance(node, list):
        for item in node:
            _allow_placeholders(item)
        return
    if not isinstance(node, dict):
        return
    for key, value in list(node.items()):
        if key in ("properties", "$defs", "patternProperties"):
            for sub in value.values():
                _allow_placeholders(sub)
        elif key in SUBSCHEMAS:
            _allow_placeholders(value)
    if node.get("type") in ("number", "integer", "boolean"):
        keep = ("description", "title", "default")
        typed = {k: node.pop(k) for k in list(node) if k not in keep}
        node["anyOf"] = [typed, PLACEHOLDER]
