"""The published JSON Schema of a run's record.json (hilbench.runner.record.RunRecord).

The schema is generated from the pydantic model, stamped with a version, and shipped as
package data (`record-v1.json`) so that tools that read a run directory (a class society's
archive, a supplier's dashboard) need not read hilbench's source. tests/package/
test_record_schema.py regenerates it and compares it with the shipped file, so the two
cannot drift apart; `python -m hilbench.schema --write` rewrites the file after a change
to the model.

Versioning: SCHEMA_VERSION counts incompatible changes (a field removed or renamed, a
type narrowed). Adding an optional field keeps the version; the file then changes and the
sync test says to rewrite it.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from hilbench.runner.record import RunRecord

SCHEMA_VERSION = 1
SCHEMA_ID = f"https://hilbench.invalid/schema/record-v{SCHEMA_VERSION}.json"
SCHEMA_FILE = Path(__file__).parent / f"record-v{SCHEMA_VERSION}.json"


def record_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of record.json, as generated from RunRecord."""
    body = RunRecord.model_json_schema(mode="serialization")
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA_ID,
        "x-hilbench-schema-version": SCHEMA_VERSION,
        **body,
        "title": "hilbench run record (record.json)",
        "description": "The record of one hilbench run: header, configuration control and "
        "one entry per test item (hilbench.runner.record.RunRecord).",
    }


def schema_text() -> str:
    return json.dumps(record_schema(), indent=2, sort_keys=True) + "\n"


def shipped_schema() -> dict[str, Any]:
    data: dict[str, Any] = json.loads(SCHEMA_FILE.read_text(encoding="utf-8"))
    return data


def record_problems(data: Any) -> list[str]:
    """What makes `data` (a parsed record.json) invalid against the shipped schema, one
    line each with the JSON path; empty when valid. Needs `jsonschema` (the dev extra)."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(shipped_schema())
    return [
        f"{'/'.join(str(p) for p in err.absolute_path) or '(top)'}: {err.message}"
        for err in sorted(validator.iter_errors(data), key=lambda e: list(e.absolute_path))
    ]


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args == ["--write"]:
        SCHEMA_FILE.write_text(schema_text(), encoding="utf-8")
        print(f"wrote {SCHEMA_FILE}")
        return 0
    if args == ["--check"]:
        same = SCHEMA_FILE.is_file() and SCHEMA_FILE.read_text(encoding="utf-8") == schema_text()
        print(
            "in sync"
            if same
            else f"{SCHEMA_FILE} is out of date: python -m hilbench.schema --write"
        )
        return 0 if same else 1
    print(schema_text(), end="")
    return 0
