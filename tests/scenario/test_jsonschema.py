"""The generated JSON Schema accepts what the loader accepts and documents units."""

from pathlib import Path

import pytest

from hilbench.scenario import jsonschema as schema_module
from hilbench.yamlload import read_yaml

DATA = Path(__file__).parent / "data"
jsonschema = pytest.importorskip("jsonschema")  # optional: the schema itself needs no package


def validator() -> "jsonschema.protocols.Validator":
    schema = schema_module.testcase_json_schema()
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema)


@pytest.mark.parametrize("name", sorted(p.name for p in DATA.glob("*.yaml")))
def test_example_files_are_valid(name: str) -> None:
    errors = list(validator().iter_errors(read_yaml(DATA / name).data))
    assert errors == []


def test_mistakes_are_invalid() -> None:
    v = validator()
    good = {"vessel": "minerva", "duration": 10}
    assert v.is_valid(good)
    assert not v.is_valid({"vessel": "minerva"})  # no duration, no extends
    assert v.is_valid({"extends": "_base.yaml"})
    assert not v.is_valid({**good, "duraton": 3})
    assert not v.is_valid({**good, "events": [{"at": 1}]})  # no action
    assert not v.is_valid({**good, "events": [{"at": 1, "end": True, "power": "trip"}]})
    assert v.is_valid({**good, "events": [{"when": "truth.down > 3", "end": True}]})
    assert v.is_valid({**good, "seed": "${seed}", "duration": "2 min"})


def test_descriptions_carry_units() -> None:
    schema = schema_module.testcase_json_schema()
    current = schema["$defs"]["ConstantCurrent"]["properties"]
    assert current["direction"]["description"].startswith("deg")
    assert schema["properties"]["duration"]["description"].startswith("s ")
