"""pytest plugin: YAML test cases are pytest items (pytest's "non-python tests").

So -k, -m (tags and categories), -x, --lf, --junitxml and pytest-xdist's -n work unchanged.
A YAML file is collected when it lies in a folder named `testcases` (at any depth) or when
`--hilbench-collect-all` is given (as `hilbench run` does for the paths it is handed); file
names starting with `_` are bases for `extends:` and are never collected themselves.

Statuses: the simulation runs in the item's setup, so a control system that crashes, hangs
or breaks the protocol, or a diverging plant, is a pytest ERROR; a failed criterion is a
FAIL; the two never mix.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from hilbench.runner import results
from hilbench.runner.record import ItemRecord

OUT_KEY = "hilbench_out"


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("hilbench", "hilbench YAML test cases")
    group.addoption("--hilbench-out", default=None, help="run directory (default reports/<id>)")
    group.addoption("--hilbench-seed", type=int, default=None, help="override every seed")
    group.addoption(
        "--hilbench-seeds",
        type=int,
        default=1,
        help="run every item at N seeds: its own and N-1 derived ones (ids end in [seed=S])",
    )
    group.addoption(
        "--hilbench-collect-all",
        action="store_true",
        help="collect every *.yaml given, not only those under a 'testcases' folder",
    )
    group.addoption(
        "--hilbench-timeout", type=float, default=600.0, help="wall-clock limit per test item, s"
    )
    group.addoption("--hilbench-no-report", action="store_true", help="do not write index.html")
    group.addoption(
        "--hilbench-mutant",
        default=None,
        help="run the reference system's cases against this mutant (hilbench qualify)",
    )
    group.addoption("--hilbench-report-fmea", default=None, help="FMEA worksheet for the report")
    group.addoption(
        "--hilbench-program", default=None, help="program file: title, revision, phase, SUT"
    )


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "hilbench: a YAML test case run by hilbench")
    for category in ("functional", "failure", "performance", "integration"):
        config.addinivalue_line("markers", f"{category}: hilbench test-case category")
    workerinput = getattr(config, "workerinput", None)
    if workerinput is not None and OUT_KEY in workerinput:
        out = workerinput[OUT_KEY]
    else:
        out = config.getoption("--hilbench-out") or str(results.default_run_dir())
    config.stash[_out_key] = Path(out)
    if workerinput is None:
        _check_program(config.getoption("--hilbench-program"))
        config.pluginmanager.register(RecordCollector(config), "hilbench-records")


@pytest.hookimpl(optionalhook=True)  # pytest-xdist's hook; without xdist it never fires
def pytest_configure_node(node: Any) -> None:  # every worker writes into one run dir
    node.workerinput[OUT_KEY] = str(node.config.stash[_out_key])


_out_key = pytest.StashKey[Path]()


def _is_testcase_file(path: Path, config: pytest.Config) -> bool:
    if path.suffix not in (".yaml", ".yml") or path.name.startswith("_"):
        return False
    if config.getoption("--hilbench-collect-all"):
        return True
    return "testcases" in path.parts


def pytest_collect_file(parent: pytest.Collector, file_path: Path) -> pytest.Collector | None:
    if _is_testcase_file(file_path, parent.config):
        return YamlTestFile.from_parent(parent, path=file_path)
    return None


class YamlTestFile(pytest.File):
    def collect(self) -> Iterator[pytest.Item]:
        from hilbench.scenario import load_testcases
        from hilbench.yamlload import InputError

        try:
            cases = load_testcases(self.path)
        except InputError as exc:
            yield InvalidTestCase.from_parent(self, name=self.path.stem, problems=str(exc))
            return
        for case, seed in _seeded(cases, self.config):
            item = TestCaseItem.from_parent(self, name=case.id, case=case, seed=seed)
            item.add_marker("hilbench")
            item.add_marker(case.category)
            for tag in case.tags:
                marker = tag.replace("-", "_")
                self.config.addinivalue_line("markers", f"{marker}: test-case tag")
                item.add_marker(marker)
            yield item


def _seeded(cases: list[Any], config: pytest.Config) -> Iterator[tuple[Any, int | None]]:
    """Each case with the seed its item runs at (None: its own or --hilbench-seed); with
    --hilbench-seeds N > 1, N items per case with ids ending in [seed=S]."""
    from hilbench.runner.seeds import derived_seeds, seeded_id

    n = int(config.getoption("--hilbench-seeds"))
    if n < 1:
        raise pytest.UsageError(f"--seeds needs a count of at least 1, got {n}")
    given = config.getoption("--hilbench-seed")
    for case in cases:
        if n == 1:
            yield case, None
            continue
        for seed in derived_seeds(case.seed if given is None else int(given), n):
            yield case.model_copy(update={"id": seeded_id(case.id, seed), "seed": seed}), seed


class TestCaseValidationError(Exception):
    pass


class InvalidTestCase(pytest.Item):
    """A file that does not validate: an ERROR that prints the positioned problems."""

    def __init__(self, *, problems: str, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.problems = problems

    def setup(self) -> None:
        raise TestCaseValidationError(self.problems)

    def _repr_failure_py(
        self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None
    ) -> Any:
        return str(excinfo.value)

    def runtest(self) -> None:  # never reached: setup raises
        raise TestCaseValidationError(self.problems)

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None) -> str:
        return str(excinfo.value)

    def reportinfo(self) -> tuple[Path, int, str]:
        return self.path, 0, f"invalid test case {self.name}"


class CriteriaFailedError(Exception):
    pass


class TestCaseItem(pytest.Item):
    def __init__(self, *, case: Any, seed: int | None = None, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.case = case
        self.seed = seed  # None: the case's own, or --hilbench-seed
        self.outcome: Any = None
        self.record: ItemRecord | None = None

    def setup(self) -> None:
        from hilbench.runner import execute

        config = self.config
        self.outcome = execute.simulate(
            self.case,
            run_dir=config.stash[_out_key],
            seed=self.seed if self.seed is not None else config.getoption("--hilbench-seed"),
            timeout=config.getoption("--hilbench-timeout"),
            mutant=config.getoption("--hilbench-mutant"),
        )
        if self.outcome.status in ("error", "skipped"):
            self._finish(execute.judge(self.case, self.outcome))
            if self.outcome.status == "skipped":
                pytest.skip(self.outcome.reason)
            raise execute.TestCaseError(self.outcome.reason)

    def runtest(self) -> None:
        from hilbench.runner import execute

        record = execute.judge(self.case, self.outcome)
        self._finish(record)
        if record.status == "failed":
            raise CriteriaFailedError(results.failure_text(record))

    def _finish(self, record: ItemRecord) -> None:
        self.record = record
        self.user_properties.append(("hilbench_record", record.model_dump_json()))
        results.save_item(self.config.stash[_out_key], record)

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None) -> str:
        if isinstance(excinfo.value, CriteriaFailedError | TestCaseValidationError):
            return str(excinfo.value)
        from hilbench.runner import execute

        if isinstance(excinfo.value, execute.TestCaseError):
            return f"ERROR: {excinfo.value}"
        return str(super().repr_failure(excinfo))

    def _repr_failure_py(
        self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None
    ) -> Any:
        """Setup errors too: the reason, never a traceback of the bench (pytest uses this,
        not repr_failure, for an error raised in setup)."""
        from hilbench.runner import execute

        if isinstance(excinfo.value, execute.TestCaseError):
            return f"ERROR: {excinfo.value}"
        return super()._repr_failure_py(excinfo, style)

    def reportinfo(self) -> tuple[Path, int, str]:
        return self.path, 0, f"{self.case.category}: {self.name}"


def _check_program(path: str | None) -> None:
    """A bad program file stops the run before it starts, at its line (plain pytest too)."""
    if path:
        from hilbench.runner.program import load_program
        from hilbench.yamlload import InputError

        try:
            load_program(path)
        except InputError as exc:
            raise pytest.UsageError(str(exc)) from None


class RecordCollector:
    """On the controller: gathers item records (they travel with xdist's reports), then
    writes record.json, the report and the summary table."""

    def __init__(self, config: pytest.Config) -> None:
        self.config = config
        self.records: dict[str, ItemRecord] = {}
        self.started = results.now_utc()

    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        for name, value in report.user_properties:
            if name == "hilbench_record":
                rec = ItemRecord.model_validate_json(str(value))
                self.records[rec.id] = rec

    @pytest.hookimpl(trylast=True)
    def pytest_sessionfinish(self, session: pytest.Session, exitstatus: int) -> None:
        if not self.records:
            return
        run_dir = self.config.stash[_out_key]
        program = self.config.getoption("--hilbench-program")
        results.write_run_record(
            run_dir, list(self.records.values()), started=self.started, program=program
        )
        if not self.config.getoption("--hilbench-no-report"):
            results.write_report_quietly(run_dir, self._worksheet())

    def _worksheet(self) -> str | None:
        """--hilbench-report-fmea, else the project's fixtures/fmea/ when there is one."""
        given = self.config.getoption("--hilbench-report-fmea")
        if given:
            return str(given)
        default = self.config.rootpath / "fixtures" / "fmea"
        return str(default) if default.is_dir() else None

    def pytest_terminal_summary(self, terminalreporter: Any) -> None:
        if not self.records:
            return
        tr = terminalreporter
        tr.section("hilbench summary")
        for line in results.summary_lines(sorted(self.records.values(), key=lambda r: r.id)):
            tr.write_line(line)
        tr.write_line(f"run directory: {self.config.stash[_out_key]}")
