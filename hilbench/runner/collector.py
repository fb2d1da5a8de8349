"""The controller's part of the plugin: every collected item ends in the record.

It gathers the item records (they travel with xdist's reports), records the item of a
crashed xdist worker as an ERROR, handles Ctrl-C (hilbench.runner.interrupt), and at the
end writes record.json, the report and the summary table from the run directory: every
item the journal lists as collected, with a status (`not_run` for those that never
finished).
"""

from __future__ import annotations

import contextlib
import signal
import time
from pathlib import Path
from typing import Any

import pytest

from hilbench.runner import interrupt, isolate, journal, results
from hilbench.runner.console import item_sort_key
from hilbench.runner.record import ItemRecord


class RecordCollector:
    """On the controller: gathers item records (they travel with xdist's reports), records
    crashed workers' items, handles Ctrl-C, then writes record.json, the report and the
    summary table from the run directory: every collected item, with a status."""

    def __init__(self, config: pytest.Config, run_dir: Path) -> None:
        self.config = config
        self.run_dir = run_dir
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
            run_dir,
            self.final,
            started=self.started,
            program=program,
            fmea=self._worksheet(),
            limits=self._limits(),
            phase=self.config.getoption("--hilbench-phase"),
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
        """--hilbench-report-fmea, else the project's worksheet (hilbench.project)."""
        given = self.config.getoption("--hilbench-report-fmea")
        if given:
            return str(given)
        from hilbench.project import default_worksheet

        default = default_worksheet(self.config.rootpath)
        return str(default) if default is not None else None

    def pytest_terminal_summary(self, terminalreporter: Any) -> None:
        if not self.final:
            return
        tr = terminalreporter
        tr.section("hilbench summary")
        records = sorted(self.final, key=lambda r: item_sort_key(r.id))
        for line in results.summary_lines(records):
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
