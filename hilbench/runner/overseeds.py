"""On the controller: the verdict of every statistical criterion (`over_seeds:`) over the
seeds of its case, as a test item of its own in pytest's results.

The seed items are judged one by one (their statistical criteria as per-seed checks,
hilbench.runner.seeds.pooled); once all have run, this plugin counts, per case and
statistical criterion, the seeds whose check passed, judges the share
(seeds.over_seeds_verdicts) and reports it as a test report with the node id
`<case's node id>::over_seeds[<criterion>]`: passed, failed, or skipped ("not judged: needs
--seeds N >= k"). It is emitted before the JUnit writer and the terminal summary run, so
both show it, and a failed share makes the run's exit status 1. The run record gets the
same verdicts (RunRecord.over_seeds, written by results.write_run_record).
"""

from __future__ import annotations

from typing import Any

import pytest

from hilbench.runner.record import ItemRecord, OverSeedsVerdict
from hilbench.runner.seeds import over_seeds_verdicts, split_seeded_id, verdict_line


class OverSeedsJudge:
    def __init__(self, config: pytest.Config) -> None:
        self.config = config
        self.records: dict[str, ItemRecord] = {}
        self.nodeids: dict[str, str] = {}  # case id (without [seed=S]) -> its node id
        self.verdicts: list[OverSeedsVerdict] = []

    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        for name, value in report.user_properties:
            if name == "hilbench_record":
                rec = ItemRecord.model_validate_json(str(value))
                if any(c.over_seeds is not None for c in rec.criteria):
                    self.records[rec.id] = rec
                    case, _ = split_seeded_id(rec.id)
                    self.nodeids.setdefault(case, split_seeded_id(report.nodeid)[0])

    @pytest.hookimpl(tryfirst=True)  # before the JUnit writer and the terminal summary
    def pytest_sessionfinish(self, session: pytest.Session) -> None:
        if not self.records:
            return
        self.verdicts = over_seeds_verdicts(self.records.values())
        for v in self.verdicts:
            nodeid = f"{self.nodeids.get(v.case, v.case)}::over_seeds[{v.criterion}]"
            for report in reports_of(v, nodeid):
                self.config.hook.pytest_runtest_logreport(report=report)
        failed = any(v.verdict == "fail" for v in self.verdicts)
        if failed and session.exitstatus == pytest.ExitCode.OK:
            session.exitstatus = pytest.ExitCode.TESTS_FAILED

    def pytest_terminal_summary(self, terminalreporter: Any) -> None:
        if not self.verdicts:
            return
        terminalreporter.section("hilbench statistical criteria (over seeds)")
        for v in self.verdicts:
            terminalreporter.write_line(verdict_line(v))


def reports_of(v: OverSeedsVerdict, nodeid: str) -> list[pytest.TestReport]:
    """setup, call and teardown reports of the verdict's test item (a skip: setup only)."""
    location = (nodeid.split("::")[0], None, nodeid)
    keywords = {"hilbench": 1, "over_seeds": 1}
    text = verdict_line(v)

    def report(when: str, outcome: str, longrepr: Any = None) -> pytest.TestReport:
        return pytest.TestReport(
            nodeid,
            location,
            keywords,
            outcome,  # type: ignore[arg-type]
            longrepr,
            when,  # type: ignore[arg-type]
            sections=[("over seeds", text)],
            user_properties=[("hilbench_over_seeds", v.model_dump_json())],
        )

    if v.verdict == "not_judged":
        return [
            report("setup", "skipped", (location[0], 0, v.reason)),
            report("teardown", "passed"),
        ]
    call = report("call", "passed") if v.verdict == "pass" else report("call", "failed", text)
    return [report("setup", "passed"), call, report("teardown", "passed")]
