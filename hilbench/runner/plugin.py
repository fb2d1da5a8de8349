"""pytest plugin: YAML test cases are pytest items (pytest's "non-python tests").

So -k, -m (tags and categories), -x, --lf, --junitxml and pytest-xdist's -n work unchanged.
A YAML file is collected when it lies in a folder named `testcases` (at any depth) or when
`--hilbench-collect-all` is given (as `hilbench run` does for the paths it is handed); file
names starting with `_` are bases for `extends:` and are never collected themselves.

Statuses: the simulation runs in the item's setup, so a control system that crashes, hangs
or breaks the protocol, or a diverging plant, is a pytest ERROR; a failed criterion is a
FAIL; the two never mix. Each item runs in a child process (hilbench.runner.isolate):
one that dies (os._exit, a native crash) or is killed at its wall-clock or memory limit is
an ERROR saying so; an xdist worker that dies is the ERROR of the item it ran, recorded by
the controller; an item an interruption kept from running is `not_run`. Every collected
item ends in the record.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from hilbench.runner import interrupt, isolate, journal, results
from hilbench.runner.limits import (
    DEFAULT_MEMORY_LIMIT,
    DEFAULT_OUTPUT_CAP,
    DEFAULT_TIMEOUT,
    Limits,
    parse_size,
    size_text,
)
from hilbench.runner.record import ItemRecord

OUT_KEY = "hilbench_out"
PATH_KEY = "hilbench_sys_path"


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("hilbench", "hilbench YAML test cases")
    group.addoption("--hilbench-out", default=None, help="run directory (default reports/<id>)")
    group.addoption("--hilbench-seed", type=int, default=None, help="override every seed")
    group.addoption(
        "--hilbench-collect-all",
        action="store_true",
        help="collect every *.yaml given, not only those under a 'testcases' folder",
    )
    group.addoption(
        "--hilbench-timeout",
        type=float,
        default=DEFAULT_TIMEOUT,
        help=f"wall-clock limit per test item, s (default {DEFAULT_TIMEOUT:g}; 0: none)",
    )
    group.addoption(
        "--hilbench-in-process",
        action="store_true",
        help="run each item in pytest's own process (for a debugger); without the child "
        "process, a crash of the system under test ends the run and only SIGALRM stops a hang",
    )
    group.addoption(
        "--hilbench-memory-limit",
        type=parse_size,
        default=DEFAULT_MEMORY_LIMIT,
        help="resident memory limit of the process running an item, e.g. 4G, 800M, none "
        f"(default {size_text(DEFAULT_MEMORY_LIMIT)})",
    )
    group.addoption(
        "--hilbench-output-cap",
        type=parse_size,
        default=DEFAULT_OUTPUT_CAP,
        help="stdout and stderr kept per item (its start and end), e.g. 1M, none "
        f"(default {size_text(DEFAULT_OUTPUT_CAP)})",
    )
    group.addoption(
        "--hilbench-overwrite",
        action="store_true",
        help="replace the run already in the run directory (else such a directory is refused)",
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
        if config.getoption("--hilbench-out"):  # a default run directory is a new one
            try:
                results.claim_run_dir(Path(out), config.getoption("--hilbench-overwrite"))
            except results.RunDirInUse as exc:
                raise pytest.UsageError(str(exc)) from None
        config.pluginmanager.register(RecordCollector(config), "hilbench-records")
    else:
        _take_controllers_path(workerinput)


@pytest.hookimpl(optionalhook=True)  # pytest-xdist's hook; without xdist it never fires
def pytest_configure_node(node: Any) -> None:  # every worker writes into one run dir
    node.workerinput[OUT_KEY] = str(node.config.stash[_out_key])
    node.workerinput[PATH_KEY] = list(sys.path)


def _take_controllers_path(workerinput: dict[str, Any]) -> None:
    """The modules a control system names import in a worker as in the `hilbench` process
    (xdist gives workers the interpreter's startup sys.path, not the current one)."""
    ours = [str(p) for p in workerinput.get(PATH_KEY, [])]
    sys.path[:] = ours + [p for p in sys.path if p not in ours]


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


def pytest_collection_finish(session: pytest.Session) -> None:
    """The journal's list of what this run is to run, for the items that never will."""
    items = [i for i in session.items if isinstance(i, TestCaseItem)]
    if not items:
        return
    journal.append(
        session.config.stash[_out_key],
        "collected",
        items=[i.identity().model_dump() for i in items],
        t=time.time(),
    )
    collector = session.config.pluginmanager.get_plugin("hilbench-records")
    if isinstance(collector, RecordCollector):  # no workers: this process runs them
        collector.start_watching()
    else:  # an xdist worker: Ctrl-C is the controller's to handle
        interrupt.ignore_in_worker()


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_protocol(item: pytest.Item, nextitem: pytest.Item | None) -> bool | None:
    """After a first Ctrl-C no item starts: the rest are recorded as not run."""
    if interrupt.stop_requested(item.config.stash[_out_key]):
        return True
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
        for case in cases:
            item = TestCaseItem.from_parent(self, name=case.id, case=case)
            item.add_marker("hilbench")
            item.add_marker(case.category)
            for tag in case.tags:
                marker = tag.replace("-", "_")
                self.config.addinivalue_line("markers", f"{marker}: test-case tag")
                item.add_marker(marker)
            yield item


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


def _save(run_dir: Path, record: ItemRecord) -> None:
    results.save_item(run_dir, record)


class TestCaseItem(pytest.Item):
    def __init__(self, *, case: Any, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.case = case
        self.outcome: Any = None
        self.record: ItemRecord | None = None

    def identity(self) -> journal.CollectedItem:
        c = self.case
        return journal.CollectedItem(
            nodeid=self.nodeid,
            id=c.id,
            title=c.title,
            category=c.category,
            tags=list(c.tags),
            fmea=list(c.fmea),
            requirements=list(c.requirements),
            purpose=c.purpose,
            preconditions=list(c.preconditions),
            source=str(getattr(c, "source", "")),
            seed=self._seed(),
        )

    def _seed(self) -> int:
        seed = self.config.getoption("--hilbench-seed")
        return int(self.case.seed if seed is None else seed)

    def setup(self) -> None:
        """Simulate and judge (in a child process where the system can be isolated); the
        record is saved now, and a failed criterion is raised in the call phase."""
        from hilbench.runner import execute

        run_dir = self.config.stash[_out_key]
        journal.started(run_dir, self.case.id, self.nodeid)
        if isolate.available() and not self.config.getoption("--hilbench-in-process"):
            record = self._run_in_child(run_dir)
        else:
            record = self._judge(run_dir)
        if interrupt.ACTIVE is not None and interrupt.ACTIVE.at_once:
            raise KeyboardInterrupt  # the user's second Ctrl-C, not the system's error
        self._finish(record)
        if record.status == "skipped":
            pytest.skip(record.reason)
        if record.status == "error":
            raise execute.TestCaseError(record.reason)

    def runtest(self) -> None:
        if self.record is not None and self.record.status == "failed":
            raise CriteriaFailedError(results.failure_text(self.record))

    def _judge(self, run_dir: Path) -> ItemRecord:
        from hilbench.runner import execute

        config = self.config
        outcome = execute.simulate(
            self.case,
            run_dir=run_dir,
            seed=config.getoption("--hilbench-seed"),
            timeout=config.getoption("--hilbench-timeout"),
            mutant=config.getoption("--hilbench-mutant"),
        )
        self.outcome = outcome
        return execute.judge(self.case, outcome)

    def _run_in_child(self, run_dir: Path) -> ItemRecord:
        config = self.config
        limits = Limits(
            timeout=config.getoption("--hilbench-timeout"),
            memory=config.getoption("--hilbench-memory-limit"),
            output=config.getoption("--hilbench-output-cap"),
        )
        path = results.item_path(run_dir, self.case.id)
        ended = isolate.run_in_child(lambda: _save(run_dir, self._judge(run_dir)), limits)
        sys.stdout.write(ended.output.text())  # where pytest captures it, now bounded
        record = None if ended.breach else results.load_item(path)
        if record is None:
            reason = ended.breach or isolate.exit_reason(ended.exit_code)
            record = self._error_record(run_dir, reason, ended.wall_time)
        return record.model_copy(update={"output_discarded": ended.output.discarded})

    def _error_record(self, run_dir: Path, reason: str, wall_time: float) -> ItemRecord:
        """The item's ERROR when its process ended without a record (its log, if any part of
        it reached the disk, is kept)."""
        from hilbench.runner import execute

        log = run_dir / "logs" / f"{results.safe_name(self.case.id)}.parquet"
        outcome = execute.Outcome("error", reason, seed=self._seed(), wall_time=wall_time)
        outcome.log_file = str(log.relative_to(run_dir)) if log.is_file() else None
        return execute.judge(self.case, outcome)

    def _finish(self, record: ItemRecord) -> None:
        self.record = record
        self.user_properties.append(("hilbench_record", record.model_dump_json()))
        run_dir = self.config.stash[_out_key]
        results.save_item(run_dir, record)
        journal.finished(run_dir, record.id, record.status)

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
        """Setup errors too: the reason, and the control system's own frames when it raised
        (never the bench's; pytest uses this, not repr_failure, for an error in setup)."""
        from hilbench.runner import execute

        if isinstance(excinfo.value, execute.TestCaseError):
            frames = execute.user_frames(self.record.traceback) if self.record else ""
            return f"ERROR: {excinfo.value}" + (f"\n{frames}" if frames else "")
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
    """On the controller: gathers item records (they travel with xdist's reports), records
    crashed workers' items, handles Ctrl-C, then writes record.json, the report and the
    summary table from the run directory: every collected item, with a status."""

    def __init__(self, config: pytest.Config) -> None:
        self.config = config
        self.run_dir: Path = config.stash[_out_key]
        self.records: dict[str, ItemRecord] = {}
        self.final: list[ItemRecord] = []
        self.started = results.now_utc()
        self.nodes: list[Any] = []
        self.interrupts = interrupt.Interrupts(self.run_dir, self._kill_workers)
        self._previous_active: interrupt.Interrupts | None = None
        self._watching = False
        if config.getoption("--hilbench-out"):  # `hilbench run`, or a user who asked for one
            self.start_watching()

    def start_watching(self) -> None:
        """Ctrl-C handling, once hilbench items are known to run in this session."""
        if self._watching:
            return
        self._watching = True
        self.interrupts.install()
        self._previous_active, interrupt.ACTIVE = interrupt.ACTIVE, self.interrupts

    @pytest.hookimpl(optionalhook=True)
    def pytest_testnodeready(self, node: Any) -> None:
        self.nodes.append(node)

    @pytest.hookimpl(optionalhook=True)
    def pytest_xdist_node_collection_finished(self, node: Any, ids: list[str]) -> None:
        if any(".yaml::" in i or ".yml::" in i for i in ids):
            self.start_watching()

    def _kill_workers(self) -> None:
        for node in self.nodes:
            popen = _popen_of(node)
            if popen is not None:
                with contextlib.suppress(OSError):
                    popen.kill()

    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        for name, value in report.user_properties:
            if name == "hilbench_record":
                rec = ItemRecord.model_validate_json(str(value))
                self.records[rec.id] = rec

    @pytest.hookimpl(optionalhook=True)
    def pytest_handlecrashitem(self, crashitem: str, report: Any, sched: Any) -> None:
        """xdist lost the worker running `crashitem` (killed from outside: each item's own
        crashes stay in its child process): the item is an ERROR with the reason, shown
        and recorded as such."""
        rec = self._crashed_record(crashitem, getattr(report, "node", None))
        if rec is None:
            return
        report.when = "setup"  # pytest's ERROR, as every other item that could not be judged
        report.longrepr = f"ERROR: {rec.reason}"
        report.user_properties = [("hilbench_record", rec.model_dump_json())]

    def _crashed_record(self, nodeid: str, node: Any) -> ItemRecord | None:
        j = journal.read(self.run_dir)
        meta = j.by_nodeid(nodeid)
        if meta is None:
            return None
        saved = results.load_item(results.item_path(self.run_dir, meta.id))
        if saved is not None:  # it finished just before its worker died
            return saved
        start = j.started.get(meta.id, {}).get("t")
        after = f" {time.time() - start:.1f} s after the item started" if start else ""
        rec = results.not_run_record(meta, "").model_copy(
            update={"status": "error", "reason": _crash_reason(node) + after}
        )
        results.save_item(self.run_dir, rec)
        journal.finished(self.run_dir, rec.id, rec.status)
        return rec

    @pytest.hookimpl(trylast=True)
    def pytest_sessionfinish(self, session: pytest.Session, exitstatus: int) -> None:
        try:
            self._finish_run(session)
        finally:
            self.pytest_unconfigure(self.config)

    def pytest_unconfigure(self, config: pytest.Config) -> None:  # sessionfinish never ran
        if self._watching:
            self.interrupts.restore()
            interrupt.ACTIVE = self._previous_active
            self._watching = False

    def _finish_run(self, session: pytest.Session) -> None:
        run_dir = self.run_dir
        if not self.records and not (run_dir / journal.JOURNAL_FILE).is_file():
            return  # no hilbench item in this session
        for rec in self.records.values():  # from workers whose disk is not this one
            if not results.item_path(run_dir, rec.id).is_file():
                results.save_item(run_dir, rec)
        self.final = results.collected_items(run_dir, self._stop_reason(session))
        program = self.config.getoption("--hilbench-program")
        results.write_run_record(
            run_dir, self.final, started=self.started, program=program, limits=self._limits()
        )
        session.exitstatus = self._exit_status(session)
        journal.append(run_dir, "end", exitstatus=int(session.exitstatus), t=time.time())
        if not self.config.getoption("--hilbench-no-report"):
            results.write_report_quietly(run_dir, self._worksheet())

    def _limits(self) -> dict[str, Any]:
        option = self.config.getoption
        isolated = isolate.available() and not option("--hilbench-in-process")
        return {
            "timeout_s": option("--hilbench-timeout"),
            "memory_bytes": option("--hilbench-memory-limit"),
            "output_cap_bytes": option("--hilbench-output-cap"),
            "isolation": "child process per item" if isolated else "in-process",
        }

    def _stop_reason(self, session: pytest.Session) -> str:
        if self.interrupts.at_once:
            return "interrupted: the run was stopped at once (Ctrl-C twice, or SIGTERM)"
        if self.interrupts.requested:
            return "interrupted: Ctrl-C stopped the run before this item"
        dsession = self.config.pluginmanager.getplugin("dsession")
        early = (
            getattr(dsession, "_summary_report", None)  # xdist: too many crashed workers
            or getattr(dsession, "shouldstop", None)  # xdist: -x / --maxfail
            or session.shouldfail
            or session.shouldstop
        )
        return f"the run stopped early ({early})" if early else ""

    def _exit_status(self, session: pytest.Session) -> int:
        """INTERRUPTED only for the user's interruption (xdist also says so for -x); and
        never OK while an item is not passed or skipped."""
        if self.interrupts.requested:
            return int(pytest.ExitCode.INTERRUPTED)
        status = int(session.exitstatus)
        bad = any(r.status in ("failed", "error", "not_run") for r in self.final)
        if status == pytest.ExitCode.INTERRUPTED or (bad and status == pytest.ExitCode.OK):
            return int(pytest.ExitCode.TESTS_FAILED)
        return status

    def _worksheet(self) -> str | None:
        """--hilbench-report-fmea, else the project's fixtures/fmea/ when there is one."""
        given = self.config.getoption("--hilbench-report-fmea")
        if given:
            return str(given)
        default = self.config.rootpath / "fixtures" / "fmea"
        return str(default) if default.is_dir() else None

    def pytest_terminal_summary(self, terminalreporter: Any) -> None:
        if not self.final:
            return
        tr = terminalreporter
        tr.section("hilbench summary")
        for line in results.summary_lines(self.final):
            tr.write_line(line)
        tr.write_line(f"run directory: {self.run_dir}")


def _popen_of(node: Any) -> Any:
    """The subprocess.Popen of an xdist worker started on this machine (execnet popen)."""
    return getattr(getattr(getattr(node, "gateway", None), "_io", None), "popen", None)


def _crash_reason(node: Any) -> str:
    how = "died"
    popen = _popen_of(node)
    code = None
    if popen is not None:
        with contextlib.suppress(Exception):
            code = popen.wait(timeout=2.0)
    if code is not None and code < 0:
        try:
            how = f"was killed by signal {-code} ({signal.Signals(-code).name})"
        except ValueError:
            how = f"was killed by signal {-code}"
    elif code is not None:
        how = f"exited with status {code}"
    return (
        f"worker crashed: the process running the item {how} before reporting a result "
        "(os._exit or a native crash in the control system, or a kill from outside the bench)"
    )
