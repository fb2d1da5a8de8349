"""Where samples run: local worker processes (default) or a Dask distributed cluster.

Both take payloads (hilbench.campaign.space.Sample.payload) and give back `Done`: the
worker's result, how many times the sample was started, and why the earlier starts were
lost. A worker lost mid-sample (killed, crashed, its machine gone) is retried up to the
campaign's `attempts`; the retry is in the sample's row. A sample that ran to its end is
never re-run, whatever its verdict: the same case and seed give the same log.

Local: one forked child per sample, at most `workers` at once, from the coordinator's main
thread (the child inherits every import and compiled kernel: a fork costs milliseconds).
The parent polls the children; SIGKILL at the wall-clock limit (plus the runner's grace)
is the one stop a hung control system cannot refuse (as hilbench.runner.isolate does for
`hilbench run`).

Dask: the coordinator is a client of a scheduler (`--scheduler tcp://HOST:8786`); each
sample is a task running hilbench.campaign.worker.run_sample. The scheduler reschedules the
task of a worker that died; each start is logged to the scheduler as an event
(hilbench-start-<key>), and the events of a finished sample count its starts. A task the
scheduler gave up on (KilledWorker) is resubmitted by the coordinator.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import signal
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from hilbench.runner import isolate
from hilbench.runner.limits import GRACE_S

POLL_S = 0.01


@dataclass
class Done:
    key: str
    result: dict[str, Any] | None  # None: no attempt finished (see `lost`)
    attempts: int = 1
    lost: list[str] = field(default_factory=list)  # why each lost attempt ended
    error: str = ""  # the sample could not run: an error row with this reason


class Executor(Protocol):
    def submit(self, payload: dict[str, Any], first: bool = False) -> None: ...
    def wait(self) -> list[Done]: ...
    def running(self) -> int: ...
    def close(self) -> None: ...


@dataclass
class _Child:
    pid: int
    payload: dict[str, Any]
    result: Path
    started: float
    attempt: int
    lost: list[str]


class LocalExecutor:
    """Forked worker processes on this machine."""

    def __init__(self, workers: int, attempts: int, scratch: Path | None = None) -> None:
        self.workers = max(1, workers)
        self.attempts = attempts
        self._tmp = tempfile.TemporaryDirectory(prefix="hilbench-campaign-", dir=scratch)
        self.scratch = Path(self._tmp.name)
        self.queue: list[tuple[dict[str, Any], int, list[str]]] = []
        self.children: dict[int, _Child] = {}
        _warm_imports()

    def submit(self, payload: dict[str, Any], first: bool = False) -> None:
        """first: ahead of the queue (a search's next probe: searches end one by one)."""
        if first:
            self.queue.insert(0, (payload, 1, []))
        else:
            self.queue.append((payload, 1, []))

    def running(self) -> int:
        return len(self.children) + len(self.queue)

    def _start(self) -> None:
        while self.queue and len(self.children) < self.workers:
            payload, attempt, lost = self.queue.pop(0)
            result = self.scratch / f"{payload['key']}.{attempt}.pickle"
            for stream in (sys.stdout, sys.stderr):
                with contextlib.suppress(Exception):
                    stream.flush()
            parent = os.getpid()
            pid = os.fork()
            if pid == 0:  # pragma: no cover (the child never returns)
                _child(payload, result, parent, str(self.scratch))
            self.children[pid] = _Child(pid, payload, result, time.monotonic(), attempt, lost)

    def wait(self) -> list[Done]:
        """Blocks until at least one sample ended (or nothing is left to run)."""
        while True:
            self._start()
            if not self.children:
                return []
            done = self._reap()
            if done:
                return done
            time.sleep(POLL_S)

    def _reap(self) -> list[Done]:
        out: list[Done] = []
        now = time.monotonic()
        for pid, child in list(self.children.items()):
            ended, status = os.waitpid(pid, os.WNOHANG)
            limit = child.payload["timeout"] + GRACE_S
            if not ended and now - child.started > limit:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                del self.children[pid]
                reason = (
                    f"timeout: wall-clock limit of {child.payload['timeout']:g} s exceeded "
                    "and the sample did not stop; its process was killed"
                )
                out.append(Done(child.payload["key"], None, child.attempt, child.lost, reason))
                continue
            if not ended:
                continue
            del self.children[pid]
            result = _read_result(child.result)
            if result is not None:
                out.append(Done(child.payload["key"], result, child.attempt, child.lost))
                continue
            why = isolate.exit_reason(os.waitstatus_to_exitcode(status))
            lost = [*child.lost, why]
            if child.attempt < self.attempts:
                self.queue.insert(0, (child.payload, child.attempt + 1, lost))
            else:
                error = f"worker lost {len(lost)} time(s); last: {why}"
                out.append(Done(child.payload["key"], None, child.attempt, lost, error))
        return out

    def close(self) -> None:
        for pid in list(self.children):
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
        self.children.clear()
        self._tmp.cleanup()


def _warm_imports() -> None:
    """What every sample needs, imported (and compiled) once, before the first fork."""
    import hilbench.runner.execute
    import hilbench.sim.build  # noqa: F401
    from hilbench.control.reference import observer_kernels  # noqa: F401


def _child(payload: dict[str, Any], result: Path, parent: int, scratch: str) -> None:
    code = 1
    try:
        isolate._die_with(parent)  # the coordinator killed: no orphan goes on simulating
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the coordinator's
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)  # a control system's prints would garble the progress lines
        os.dup2(devnull, 2)
        from hilbench.campaign.worker import run_sample

        try:
            out = run_sample(payload, scratch=scratch)
        except Exception as exc:  # the bench's own fault: an error row, not a lost worker
            from hilbench.runner.execute import traceback_text

            reason = f"bench error: {type(exc).__name__}: {exc}"[:2000]
            row = {"status": "error", "reason": reason, "traceback": traceback_text(exc)}
            out = {"key": payload["key"], "row": row, "log": b"", "pid": os.getpid()}
        tmp = result.with_suffix(".tmp")
        tmp.write_bytes(pickle.dumps(out, protocol=pickle.HIGHEST_PROTOCOL))
        tmp.rename(result)  # whole or absent: a child killed while writing left no result
        code = 0
    finally:
        os._exit(code)


def _read_result(path: Path) -> dict[str, Any] | None:
    try:
        data = path.read_bytes()
    except OSError:
        return None
    path.unlink()
    out: dict[str, Any] = pickle.loads(data)  # written by our own child, never by a user
    return out


class DaskExecutor:
    """Samples as tasks on a Dask distributed cluster."""

    def __init__(self, address: str, attempts: int, connect_timeout: float = 30) -> None:
        from distributed import Client, as_completed

        self.client = Client(address, timeout=connect_timeout, set_as_default=False)
        self.attempts = attempts
        self.pending = as_completed(loop=self.client.loop, with_results=False)
        self.meta: dict[Any, tuple[dict[str, Any], int, list[str]]] = {}

    def submit(
        self,
        payload: dict[str, Any],
        first: bool = False,
        attempt: int = 1,
        lost: list[str] | None = None,
    ) -> None:
        from hilbench.campaign.worker import run_sample

        key = f"hilbench-sample-{payload['key']}-{attempt}"
        priority = 1 if first else 0  # a search's next probe first: searches end one by one
        fut = self.client.submit(
            run_sample, payload, key=key, pure=False, retries=0, priority=priority
        )
        self.meta[fut.key] = (payload, attempt, list(lost or []))
        self.pending.add(fut)

    def running(self) -> int:
        return self.pending.count()

    def wait(self) -> list[Done]:
        if self.pending.is_empty():
            return []
        from distributed import KilledWorker

        futures = [next(self.pending)]
        futures += list(self.pending.next_batch(block=False)) if self.pending.has_ready() else []
        out: list[Done] = []
        for fut in futures:
            payload, attempt, lost = self.meta.pop(fut.key)
            key = payload["key"]
            if fut.status == "finished":
                result = fut.result()
                n = max(attempt, self._starts(key))  # the scheduler's own retries too
                lost = lost + ["worker lost; rescheduled by the scheduler"] * (n - 1 - len(lost))
                out.append(Done(key, result, n, lost))
                continue
            exc = fut.exception()
            if isinstance(exc, KilledWorker):
                lost = [*lost, f"worker lost: {exc}"]
                if attempt < self.attempts:
                    self.submit(payload, True, attempt + 1, lost)
                    continue
                out.append(Done(key, None, attempt, lost, f"worker lost {len(lost)} time(s)"))
            else:
                out.append(Done(key, None, attempt, lost, f"bench error: {exc!r}"[:2000]))
        return out

    def _starts(self, key: str) -> int:
        """How many times the sample started (each start logged by the worker before it
        ran; the scheduler has it before the task's result, which came later on the same
        worker's stream)."""
        try:
            return len(self.client.get_events(f"hilbench-start-{key}"))
        except Exception:  # an old scheduler without events: one start known
            return 1

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.client.close()
