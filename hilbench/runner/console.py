"""What `hilbench run -v` prints: one line per item as it ends, and the text helpers the
console summary shares (item order by matrix value, reasons shortened at a word)."""

from __future__ import annotations

import re
import textwrap
import time
from typing import Any

import pytest

from hilbench.runner.record import CriterionResult, ItemRecord

SHOWN_SENSE = {"<": "<", "<=": "≤", ">": ">", ">=": "≥"}
REASON_WIDTH = 100  # characters of an error's or skip's reason on its line
_NUMBER = re.compile(r"(?:(?<==)-)?\d+(?:\.\d+)?")  # a sign only right after `name=`


def item_sort_key(item_id: str) -> tuple[Any, ...]:
    """Numbers in an id compare as numbers: `[thruster=2]` before `[thruster=10]`,
    `[speed=0.25]` before `[speed=0.3]`."""
    key: list[tuple[int, Any]] = []
    pos = 0
    for m in _NUMBER.finditer(item_id):
        key += [(0, item_id[pos : m.start()]), (1, float(m.group()))]
        pos = m.end()
    key.append((0, item_id[pos:]))
    return tuple(key)


def shorten_words(text: str, width: int) -> str:
    """The first line of text, cut at a word boundary (never inside a word) with an ellipsis."""
    first = text.strip().splitlines()[0] if text.strip() else ""
    more = first != text.strip()
    if len(first) <= width and not more:
        return first
    return textwrap.shorten(first + (" …" if more else ""), width=width, placeholder=" …")


def _number(value: float | None, unit: str) -> str:
    if value is None:
        return "undefined"
    return f"{value:.4g} {unit}".rstrip()


def comparison(c: CriterionResult) -> str:
    """`67.6 m ≥ 63.8 m` for a criterion that holds; `1.2 m, not < 1 m` for one that fails."""
    name = f"{c.name}: " if c.name else ""
    measured = _number(c.measured, c.unit)
    if c.verdict == "error" and c.detail:
        return f"{name}{measured} ({shorten_words(c.detail, REASON_WIDTH // 2)})"
    if c.limit is None or c.sense not in SHOWN_SENSE:
        return f"{name}{measured} ({c.verdict})"
    op, limit = SHOWN_SENSE[c.sense], _number(c.limit, c.unit)
    if c.verdict == "fail":
        return f"{name}{measured}, not {op} {limit}"
    if c.verdict == "error":
        return f"{name}{measured}, limit {op} {limit} (error)"
    marginal = f" (marginal from {_number(c.marginal, c.unit)})" if c.verdict == "marginal" else ""
    return f"{name}{measured} {op} {limit}{marginal}"


def item_line(record: ItemRecord, worst: CriterionResult | None) -> str:
    """`PASSED  id  worst criterion with its comparison  (12.3 s)`; a reason when no
    criterion was judged."""
    what = comparison(worst) if worst else shorten_words(record.reason, REASON_WIDTH) or "-"
    return f"{record.status.upper():<7} {record.id}  {what}  ({record.wall_time:.1f} s)"


class ItemLines:
    """On the controller: one line per item (pytest's progress letters left out for them)."""

    def __init__(self, config: pytest.Config) -> None:
        self.config = config
        self.done = 0
        self.session: pytest.Session | None = None
        self.started = time.monotonic()

    @pytest.hookimpl(tryfirst=True)
    def pytest_report_teststatus(self, report: pytest.TestReport) -> tuple[str, str, str] | None:
        if _record_of(report) is None or report.when == "teardown":
            return None
        if report.when == "setup" and report.passed:
            return None
        category = {"setup": "error", "call": "failed"}[report.when] if report.failed else ""
        category = category or report.outcome
        return category, "", category.upper()

    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        record = _record_of(report)
        if record is None or report.when == "teardown":
            return
        if report.when == "setup" and report.passed:
            return
        from hilbench.runner.results import worst_criterion

        self.done += 1
        total = self.session.testscollected if self.session else 0
        count = f"[{self.done}/{total}] " if total else ""
        left = time_left(time.monotonic() - self.started, self.done, total)
        reporter = self.config.pluginmanager.get_plugin("terminalreporter")
        if reporter is not None:
            reporter.write_line(count + item_line(record, worst_criterion(record)) + left)

    def pytest_sessionstart(self, session: pytest.Session) -> None:
        self.session = session
        self.started = time.monotonic()


def time_left(elapsed: float, done: int, total: int) -> str:
    """`, about 4 min left` from the mean time per item so far (throughput, so it holds with
    parallel workers too); nothing for short runs or once all are done."""
    if done <= 0 or total <= done:
        return ""
    seconds = elapsed / done * (total - done)
    if seconds < 60:
        return ""
    return f", about {seconds / 60:.0f} min left"


def _record_of(report: pytest.TestReport) -> ItemRecord | None:
    for name, value in report.user_properties:
        if name == "hilbench_record":
            return ItemRecord.model_validate_json(str(value))
    return None
