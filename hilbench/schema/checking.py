"""A pytest plugin for hilbench's own test suite: every record.json the bench writes while
a test runs is validated against the published schema (record-v1.json), and a record that
does not validate fails the test that wrote it.

It wraps hilbench.runner.results.write_run_record, which writes every record.json the
bench makes (the end of a run, and `hilbench report` rebuilding one), so runs made
in-process by a test (hilbench.cli.main) are all covered; runs a test starts in a child
process (a subprocess `hilbench run`) are not. Validation uses `jsonschema` (the dev
extra), not pydantic: the point is that the published schema, read by a tool that is
not hilbench, accepts what hilbench writes. tests/package/conftest.py installs it.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Generator
from pathlib import Path
from typing import Any

import pytest

CHECKED: list[Path] = []  # every record.json validated in this process
VIOLATIONS: list[str] = []  # not yet reported against a test


def install() -> bool:
    """Wrap write_run_record (once); False when jsonschema is not installed."""
    try:
        import jsonschema  # noqa: F401
    except ImportError:
        return False
    from hilbench.runner import results
    from hilbench.schema import record_problems

    original: Callable[..., Path] = results.write_run_record
    if getattr(original, "schema_checked", False):
        return True

    def checked(run_dir: Path, items: list[Any], **fields: object) -> Path:
        path = original(run_dir, items, **fields)
        problems = record_problems(json.loads(path.read_text(encoding="utf-8")))
        CHECKED.append(path)
        if problems:
            VIOLATIONS.append(f"{path}:\n  " + "\n  ".join(problems[:20]))
        return path

    checked.schema_checked = True  # type: ignore[attr-defined]
    results.write_run_record = checked  # type: ignore[assignment]
    return True


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(
    item: pytest.Item, call: pytest.CallInfo[None]
) -> Generator[None, Any, None]:
    outcome: Any = yield
    if not VIOLATIONS or call.when != "teardown":
        return
    report = outcome.get_result()
    report.outcome = "failed"
    report.longrepr = (
        "record.json written during this test does not validate against the published "
        "schema hilbench/schema/record-v1.json:\n" + "\n".join(VIOLATIONS)
    )
    VIOLATIONS.clear()
