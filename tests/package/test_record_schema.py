"""The published JSON Schema of record.json: in sync with RunRecord, and every record.json
the test suite writes validates against it (hilbench.schema.checking, installed for the
whole session by conftest.py), checked with `jsonschema`, a reader that is not hilbench."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hilbench.runner import results
from hilbench.runner.record import ItemRecord
from hilbench.schema import SCHEMA_FILE, SCHEMA_VERSION, checking, record_problems, schema_text

pytest.importorskip("jsonschema", reason="jsonschema (the dev extra) validates the records")


def test_the_shipped_schema_is_the_one_runrecord_generates() -> None:
    assert SCHEMA_FILE.read_text(encoding="utf-8") == schema_text(), (
        "hilbench/schema/record-v1.json is out of date: python -m hilbench.schema --write"
    )
    schema = json.loads(schema_text())
    assert schema["x-hilbench-schema-version"] == SCHEMA_VERSION
    assert schema["$id"].endswith(f"record-v{SCHEMA_VERSION}.json")
    assert {"run_id", "started"} <= set(schema["required"])


def test_the_project_runs_records_validate(project) -> None:
    for run in (project.fat, project.retest):
        data = json.loads((run / "record.json").read_text(encoding="utf-8"))
        assert record_problems(data) == []
        assert data["phase"] in ("FAT", "retest")


def test_a_wrong_record_is_refused_with_its_path() -> None:
    data = {"run_id": "r", "started": "t", "items": [{"id": "a", "status": "fine"}]}
    problems = record_problems(data)
    assert len(problems) == 1 and problems[0].startswith("items/0/status: 'fine' is not one of")


def test_every_record_the_suite_writes_is_checked(tmp_path: Path) -> None:
    # the session's check wraps the one function that writes record.json
    assert getattr(results.write_run_record, "schema_checked", False)
    before = len(checking.CHECKED)
    results.write_run_record(tmp_path, [ItemRecord(id="a", status="passed")])
    assert checking.CHECKED[before:] == [tmp_path / "record.json"] and not checking.VIOLATIONS
