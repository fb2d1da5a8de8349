"""Running one test item: simulate (setup phase), then judge the log (call phase)."""

from __future__ import annotations

import contextlib
import re
import signal
import threading
import time
import traceback
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from hilbench.runner import interrupt
from hilbench.runner.journal import CollectedItem
from hilbench.runner.record import CriterionResult, EventRecord, ItemRecord, Status
from hilbench.runner.results import safe_name
from hilbench.yamlload import InputError

if TYPE_CHECKING:
    from hilbench.sim.recorder import Recorder


class TestCaseError(Exception):
    """The item could not be judged: the system under test or the bench failed."""


class WallClockTimeout(Exception):  # noqa: N818 (a timeout, named as users know it)
    pass


@dataclass
class Outcome:
    status: Status | None  # None: simulated, to be judged
    reason: str = ""
    log: pd.DataFrame | None = None
    events: list[EventRecord] = field(default_factory=list)
    alarms: list[Any] = field(default_factory=list)
    setup: dict[str, Any] = field(default_factory=dict)
    seed: int = 0
    sim_time: float = 0.0
    wall_time: float = 0.0
    log_file: str | None = None
    traceback: str = ""
    output_discarded: int = 0


MAX_TRACEBACK = 16_384  # characters kept, from the end (the raise is at the bottom)


def traceback_text(exc: BaseException | None) -> str:
    """The exception's traceback as Python prints it, bounded: "" for none."""
    if exc is None:
        return ""
    text = "".join(traceback.format_exception(exc))
    return text if len(text) <= MAX_TRACEBACK else "...\n" + text[-MAX_TRACEBACK:]


@contextlib.contextmanager
def wall_clock_limit(seconds: float) -> Iterator[None]:
    """Interrupt a hung in-process control system (SIGALRM; main thread only)."""
    usable = (
        seconds > 0
        and hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return

    def _raise(signum: int, frame: object) -> None:
        raise WallClockTimeout(f"wall-clock limit of {seconds:g} s exceeded")

    previous = signal.signal(signal.SIGALRM, _raise)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def simulate(
    case: Any,
    run_dir: Path,
    seed: int | None,
    timeout: float,
    mutant: str | None = None,
    live: str | None = None,
) -> Outcome:
    """Build and run the item's simulation; SIGALRM ends it politely past `timeout` (the
    hard limits are the parent process's, hilbench.runner.isolate). `live`: the options
    (JSON) of the live console watching it (hilbench.live)."""
    seed = case.seed if seed is None else seed
    wall0 = time.perf_counter()
    outcome = _simulate(case, run_dir, seed, timeout, mutant, live)
    outcome.wall_time = time.perf_counter() - wall0
    return outcome


def _simulate(
    case: Any, run_dir: Path, seed: int, timeout: float, mutant: str | None, live: str | None
) -> Outcome:
    from hilbench.sim.build import BuildSkipped, build_simulation

    recorder: Recorder | None = None
    try:
        with wall_clock_limit(timeout):
            if live is None:
                built = build_simulation(case, seed, mutant)
                recorder = _stream_log(built.simulation, case, run_dir)
                result = built.simulation.run()
            else:
                built, recorder, result = _simulate_live(case, run_dir, seed, mutant, live)
    except BuildSkipped as exc:
        return Outcome("skipped", str(exc), seed=seed)
    except InputError as exc:
        return Outcome("error", f"invalid setup: {exc}", seed=seed)
    except WallClockTimeout as exc:
        hung = Outcome("error", f"timeout: {exc} (control system hung?)", seed=seed)
        return _keep_log(hung, recorder, run_dir, case.id)
    except Exception as exc:  # a bench fault: ERROR with the reason and where it arose
        error = Outcome("error", f"bench error: {_where(exc)}", seed=seed)
        error.traceback = traceback_text(exc)
        return _keep_log(error, recorder, run_dir, case.id)
    except BaseException as exc:  # SystemExit, KeyboardInterrupt... from the system under test
        if isinstance(exc, KeyboardInterrupt) and _user_interrupted():
            if recorder is not None:  # the run stops: the rows so far stay on disk
                recorder.close()
            raise
        error = Outcome("error", _process_exit_reason(exc), seed=seed)
        error.traceback = traceback_text(exc)
        return _keep_log(error, recorder, run_dir, case.id)
    outcome = Outcome(
        None,
        log=result.log,
        events=result.events,
        alarms=result.alarms,
        setup=built.setup,
        seed=seed,
        sim_time=result.end_time,
    )
    outcome.log_file = _log_rel(case.id)  # written as the item ran
    if result.error is not None:
        outcome.status = "error"
        outcome.reason = str(result.error)
        outcome.traceback = traceback_text(result.error.__cause__)  # what the system raised
    return outcome


def _simulate_live(case: Any, run_dir: Path, seed: int, mutant: str | None, live: str) -> Any:
    """The run with the live console watching (hilbench.live): the same simulation, its
    observer set; the session ends (and is recorded) when the run ends, however it ends."""
    from hilbench.live import run as live_run
    from hilbench.sim.build import build_simulation

    options = live_run.LiveOptions.from_json(live)
    if options.open_ended:
        case = live_run.open_ended(case)
    built = build_simulation(case, seed, mutant)
    recorder = _stream_log(built.simulation, case, run_dir)
    watching = live_run.start(case, built.simulation, options, seed, run_dir)
    ended_by = "error"
    try:
        result = built.simulation.run()
        ended_by = f"error: {result.error}" if result.error else result.ended_by
    finally:
        watching.finish(ended_by)
    return built, recorder, result


_FRAME = re.compile(r'^  File "(?P<file>[^"]+)", line \d+')


def user_frames(text: str) -> str:
    """A traceback with the bench's own frames left out: what the control system's developer
    reads, as pytest shows a test's; "" when no frame is outside the bench."""
    bench = str(Path(__file__).resolve().parents[1])
    kept: list[str] = []
    user = False
    skipping = False
    for line in text.splitlines():
        m = _FRAME.match(line)
        if m:
            skipping = str(Path(m.group("file")).resolve()).startswith(bench)
            user = user or not skipping
            if skipping:
                continue
        elif skipping and line.startswith("    "):
            continue  # the source line (and carets) of a bench frame
        else:
            skipping = False
        kept.append(line)
    return "\n".join(kept) if user else ""


def _user_interrupted() -> bool:
    """A KeyboardInterrupt is the user's only if the run's handler saw Ctrl-C twice."""
    return interrupt.ACTIVE is not None and interrupt.ACTIVE.at_once


def _process_exit_reason(exc: BaseException) -> str:
    """SystemExit and the like end a program, not a test item: the item's ERROR, blamed on
    the code that raised it."""
    what = "sys.exit()" if isinstance(exc, SystemExit) else type(exc).__name__
    who = "the bench" if _raised_in_bench(exc) else "the control system"
    return f"{who} tried to end the process: {_where(exc)} ({what} is an ERROR of the item)"


def _raised_in_bench(exc: BaseException) -> bool:
    frames = traceback.extract_tb(exc.__traceback__)
    bench = str(Path(__file__).resolve().parents[1])
    return bool(frames) and str(Path(frames[-1].filename).resolve()).startswith(bench)


def _where(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    at = f" (at {Path(frames[-1].filename).name}:{frames[-1].lineno})" if frames else ""
    return f"{type(exc).__name__}: {exc}{at}"


def _log_rel(item_id: str) -> str:
    return f"logs/{safe_name(item_id)}.parquet"


def _stream_log(simulation: Any, case: Any, run_dir: Path) -> Recorder:
    """The item's log goes to disk while it runs (hilbench.sim.logfile); what comes back
    for judging is `t` and the columns the criteria read."""
    from hilbench.scenario import parse_expression
    from hilbench.sim.logfile import LogStream, flush_rows
    from hilbench.sim.recorder import Recorder

    keep = set().union(*(parse_expression(c.expect).signals() for c in case.criteria))
    stream = LogStream(run_dir / _log_rel(case.id))
    period = simulation.timing.log_period
    simulation.recorder = Recorder(stream=stream, flush_rows=flush_rows(period), keep=keep)
    return simulation.recorder  # type: ignore[no-any-return]


def _keep_log(outcome: Outcome, recorder: Recorder | None, run_dir: Path, item: str) -> Outcome:
    """An item that ended early keeps its log up to its last row."""
    from hilbench.sim.logfile import find_log

    if recorder is not None:
        with contextlib.suppress(Exception):  # the item's own error is the one to report
            recorder.finish()
    outcome.log_file = find_log(run_dir, _log_rel(item))
    return outcome


def _status(criteria: list[CriterionResult]) -> tuple[Status, str]:
    """failed when a verdict on the system failed; error when a bench self-check did (the
    bench, not the system, is then in doubt)."""
    bad = [c for c in criteria if c.verdict in ("fail", "error")]
    bench = [c for c in bad if c.kind == "bench"]
    if bench:
        return "error", "bench self-check failed: " + "; ".join(
            f"{c.name}: {c.verdict}" for c in bench
        )
    return ("failed" if bad else "passed"), "; ".join(f"{c.name}: {c.verdict}" for c in bad)


def expects_raised(expressions: list[str], alarm: str) -> bool:
    """Whether a criterion asserts that this alarm is raised: `raised(cs.alarm.<name>, ...)`
    not negated. An alarm that a criterion only names (`always(not cs.alarm.<name>)`, `max(...)
    < 0.5`, a clearing) stays unexpected-unknown, and the report cites those criteria with
    their verdicts instead of calling it "expected but not raised"."""
    call = re.compile(rf"(\bnot\s+)?\braised\(\s*cs\.alarm\.{re.escape(alarm)}\b")
    return any(m.group(1) is None for e in expressions for m in call.finditer(e))


def judge(case: Any, outcome: Outcome) -> ItemRecord:
    from hilbench.scenario import evaluate_criteria

    criteria: list[CriterionResult] = []
    status: Status
    reason = outcome.reason
    if outcome.status is None and outcome.log is not None:
        try:
            criteria = evaluate_criteria(case, outcome.log, outcome.events)
        except InputError as exc:
            status, reason = "error", f"criteria could not be evaluated: {exc}"
        else:
            status, reason = _status(criteria)
    else:
        status = outcome.status or "error"
    expressions = [c.expect for c in case.criteria]
    alarms = [  # expected: True where a criterion asserts that the alarm is raised
        a.model_copy(update={"expected": True}) if expects_raised(expressions, a.name) else a
        for a in outcome.alarms
    ]
    identity = CollectedItem.of(case, outcome.seed).model_dump(exclude={"nodeid"})
    return ItemRecord(
        **identity,
        status=status,
        reason=reason,
        traceback=outcome.traceback,
        setup=outcome.setup,
        events=outcome.events,
        criteria=criteria,
        alarms=alarms,
        sim_time=outcome.sim_time,
        wall_time=outcome.wall_time,
        log_file=outcome.log_file,
        output_discarded=outcome.output_discarded,
    )
