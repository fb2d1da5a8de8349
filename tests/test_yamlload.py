from pathlib import Path

import pytest
from pydantic import BaseModel, ConfigDict, PositiveFloat

from hilbench.yamlload import InputError, load_model, parse_yaml


class Inner(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str
    gain: PositiveFloat


class Outer(BaseModel):
    model_config = ConfigDict(extra="forbid")
    title: str
    items: list[Inner]


def test_wrong_value_names_file_line_column_and_path(tmp_path: Path) -> None:
    f = tmp_path / "case.yaml"
    f.write_text("title: x\nitems:\n  - name: a\n    gain: 1\n  - name: b\n    gain: -2\n")
    with pytest.raises(InputError) as err:
        load_model(Outer, f)
    assert str(err.value).startswith(f"{f}:6:11: items[1].gain: ")


def test_unknown_key_points_at_the_key(tmp_path: Path) -> None:
    f = tmp_path / "case.yaml"
    f.write_text("title: x\nitems: []\ntitel: y\n")
    with pytest.raises(InputError) as err:
        load_model(Outer, f)
    assert str(err.value) == f"{f}:3:1: titel: unknown key; did you mean title or items?"


def test_missing_field_and_syntax_error_are_positioned(tmp_path: Path) -> None:
    f = tmp_path / "case.yaml"
    f.write_text("title: x\nitems:\n  - name: a\n")
    with pytest.raises(InputError, match=r":3:5: items\[0\]\.gain: required field missing"):
        load_model(Outer, f)
    with pytest.raises(InputError, match=r"x\.yaml:2:\d+: YAML syntax"):
        parse_yaml("a: [1, 2\nb: 3\n", "x.yaml")


def test_duplicate_keys_and_python_tags_are_refused() -> None:
    with pytest.raises(InputError, match="duplicate key 'a'"):
        parse_yaml("a: 1\na: 2\n", "d.yaml")
    with pytest.raises(InputError, match="YAML syntax"):
        parse_yaml("a: !!python/object/apply:os.system ['true']\n", "evil.yaml")
