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

import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from hilbench.runner import interrupt, isolate, journal, results
from hilbench.runner.collector import RecordCollector
from hilbench.runner.console import ItemLines
from hilbench.runner.limits import (
    DEFAULT_MEMORY_LIMIT,
    DEFAULT_OUTPUT_CAP,
    DEFAULT_TIMEOUT,
    Limits,
    parse_size,
    size_text,
)
from hilbench.runner.overseeds import OverSeedsJudge
from hilbench.runner.provenance import pin_item
from hilbench.runner.record import ItemRecord
from hilbench.runner.substitute import (
    Substitution,
    SubstitutionError,
    check_substitution,
    substitute_case,
    substitution_from_options,
)

OUT_KEY = "hilbench_out"
PATH_KEY = "hilbench_sys_path"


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
        "--hilbench-seed-index",
        type=int,
        default=None,
        help="run every item at the K-th of its --seeds seeds only (K = 0: its own), ids "
        "unchanged (hilbench qualify --seeds)",
    )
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
    group.addoption(
        "--hilbench-phase", default=None, help="the run's test phase (FAT, onboard, retest...)"
    )
    group.addoption(
        "--hilbench-control",
        default=None,
        help="run every case against this system: package.module:Class or path/file.py:Class",
    )
    group.addoption(
        "--hilbench-control-command",
        default=None,
        help="run every case against this process (one string, split as a shell would)",
    )
    group.addoption(
        "--hilbench-link", default=None, help="tcp | serial | inprocess: every case's link"
    )
    group.addoption(
        "--hilbench-vessel",
        default=None,
        help="run every case on this vessel fixture, its propulsion and its sensor pack",
    )
    group.addoption(
        "--hilbench-sensors", default=None, help="run every case with this sensor pack fixture"
    )
    group.addoption("--hilbench-verbose", action="store_true", help="one line per item as it ends")
    group.addoption(
        "--hilbench-live", default=None, help="watch the item live: hilbench.live options (JSON)"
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
    config.stash[_substitution_key] = _substitution(config)
    if workerinput is None:
        _check_program(config.getoption("--hilbench-program"))
        if config.getoption("--hilbench-out"):  # a default run directory is a new one
            try:
                results.claim_run_dir(Path(out), config.getoption("--hilbench-overwrite"))
            except results.RunDirInUse as exc:
                raise pytest.UsageError(str(exc)) from None
        config.pluginmanager.register(RecordCollector(config, Path(out)), "hilbench-records")
        config.pluginmanager.register(OverSeedsJudge(config), "hilbench-over-seeds")
        if config.getoption("--hilbench-verbose"):
            config.pluginmanager.register(ItemLines(config), "hilbench-lines")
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
_substitution_key = pytest.StashKey[Substitution]()


def _substitution(config: pytest.Config) -> Substitution:
    """--hilbench-control/-command/-link, checked (a bad one stops the run before it starts)."""
    try:
        sub = substitution_from_options(config.getoption)
    except SubstitutionError as exc:
        raise pytest.UsageError(str(exc)) from None
    problems = check_substitution(sub)
    if problems:
        raise pytest.UsageError("\n".join(problems))
    return sub


def _is_testcase_file(path: Path, config: pytest.Config) -> bool:
    if path.suffix not in (".yaml", ".yml") or path.name.startswith("_"):
        return False
    if not config.getoption("--hilbench-collect-all") and "testcases" not in path.parts:
        return False
    from hilbench.project import is_testcase_yaml  # fixtures beside the cases are not cases

    return is_testcase_yaml(path)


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

        here = self.config.invocation_params.dir  # the folders named: extends' project
        named = [here / str(a).split("::")[0] for a in self.config.args]
        try:
            given = self.config.stash[_substitution_key]
            cases = load_testcases(self.path, named, vessel=given.vessel, sensors=given.sensors)
        except InputError as exc:
            yield InvalidTestCase.from_parent(self, name=self.path.stem, problems=str(exc))
            return
        substitution = self.config.stash[_substitution_key]
        for seeded, seed in _seeded(cases, self.config):
            case, note, skip = substitute_case(seeded, substitution)
            if skip:
                item: TestCaseItem = NotSubstitutable.from_parent(
                    self, name=case.id, case=case, reason=skip, seed=seed
                )
            else:
                item = TestCaseItem.from_parent(self, name=case.id, case=case, seed=seed)
            item.substitution = note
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
    from hilbench.runner.seeds import derived_seed, derived_seeds, seeded_id

    n = int(config.getoption("--hilbench-seeds"))
    if n < 1:
        raise pytest.UsageError(f"--seeds needs a count of at least 1, got {n}")
    given = config.getoption("--hilbench-seed")
    index = config.getoption("--hilbench-seed-index")
    for case in cases:
        if index is not None:  # one pass of hilbench qualify --seeds: the same k-th seed
            seed = derived_seed(case.seed if given is None else int(given), int(index))
            yield case.model_copy(update={"seed": seed}), seed
            continue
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


def _save(run_dir: Path, record: ItemRecord) -> None:
    results.save_item(run_dir, record)


class TestCaseItem(pytest.Item):
    def __init__(self, *, case: Any, seed: int | None = None, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.case = case
        self.seed = seed  # None: the case's own, or --hilbench-seed
        self.outcome: Any = None
        self.record: ItemRecord | None = None
        self.substitution: dict[str, Any] | None = None  # hilbench run --control, for the record

    def identity(self) -> journal.CollectedItem:
        return journal.CollectedItem.of(self.case, self._seed(), self.nodeid)

    def _seed(self) -> int:
        """The seed the item runs at: --hilbench-seeds' own, else --hilbench-seed, else the
        case's."""
        if self.seed is not None:
            return int(self.seed)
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
        record = self._finish(record)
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
            seed=self.seed if self.seed is not None else config.getoption("--hilbench-seed"),
            timeout=config.getoption("--hilbench-timeout"),
            mutant=config.getoption("--hilbench-mutant"),
            live=config.getoption("--hilbench-live"),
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
        from hilbench.sim.logfile import find_log

        log = f"logs/{results.safe_name(self.case.id)}.parquet"
        outcome = execute.Outcome("error", reason, seed=self._seed(), wall_time=wall_time)
        outcome.log_file = find_log(run_dir, log)  # the parts it streamed, if it never finished
        return execute.judge(self.case, outcome)

    def _finish(self, record: ItemRecord) -> ItemRecord:
        from hilbench.runner import seeds

        pooled = int(self.config.getoption("--hilbench-seeds")) > 1  # judged over seeds
        record = seeds.pooled(record) if pooled else seeds.single_seed(record)
        record = pin_item(record, self.case, self.substitution)  # digests, overrides
        self.record = record
        self.user_properties.append(("hilbench_record", record.model_dump_json()))
        run_dir = self.config.stash[_out_key]
        results.save_item(run_dir, record)
        journal.finished(run_dir, record.id, record.status)
        return record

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


class NotSubstitutable(TestCaseItem):
    """A case whose system --control/--link cannot replace, or whose `requires:` its vehicle
    does not meet: SKIPPED with the reason (hilbench.runner.substitute), recorded like any
    other item."""

    def __init__(self, *, reason: str, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.skip_reason = reason

    def setup(self) -> None:
        from hilbench.runner import execute

        journal.started(self.config.stash[_out_key], self.case.id, self.nodeid)
        outcome = execute.Outcome("skipped", self.skip_reason, seed=self._seed())
        self._finish(execute.judge(self.case, outcome))
        pytest.skip(self.skip_reason)


def _check_program(path: str | None) -> None:
    """A bad program file stops the run before it starts, at its line (plain pytest too)."""
    if path:
        from hilbench.runner.program import load_program
        from hilbench.yamlload import InputError

        try:
            load_program(path)
        except InputError as exc:
            raise pytest.UsageError(str(exc)) from None
