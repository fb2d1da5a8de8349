"""The generated JSON Schema accepts what the loader accepts and documents units."""

from pathlib import Path

import pytest

from hilbench.scenario import jsonschema as schema_module
from hilbench.yamlload import read_yaml

DATA = Path(__file__).parent / "data"
jsonschema = pytest.importorskip("jsonschema")  # optional: the schema itself needs no package


@pytest.fixture(scope="module")
def validator() -> "jsonschema.protocols.Validator":
    schema = schema_module.testcase_json_schema()
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema)


SHIPPED = Path(__file__).parents[2] / "testcases"
# shipped bases (_*.yaml) may lack required keys that the files extending them add
FILES = sorted(DATA.glob("*.yaml")) + sorted(
    p for p in SHIPPED.rglob("*.yaml") if not p.name.startswith("_")
)


@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_example_and_shipped_files_are_valid(
    path: Path, validator: "jsonschema.protocols.Validator"
) -> None:
    errors = [e.message for e in validator.iter_errors(read_yaml(path).data)]
    assert errors == []


def test_mistakes_are_invalid(validator: "jsonschema.protocols.Validator") -> None:
    v = validator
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


def test_every_key_is_described() -> None:
    schema = schema_module.testcase_json_schema()
    models = {"TestCase": schema, **schema["$defs"]}
    undescribed = [
        f"{name}.{key}"
        for name, model in models.items()
        for key, prop in model.get("properties", {}).items()
        if not prop.get("description")
    ]
    assert undescribed == []
