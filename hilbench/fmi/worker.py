"""An FMU in a process of its own (`control: {fmu: ..., process: own}`).

The bench starts `python -m hilbench.fmi.worker FD_IN FD_OUT` (hilbench.protocol.child's
ControlProcess: its stderr passed on, its last words kept) and speaks one JSON object a
line over two pipes: start, step, set, close. A native FMU that crashes kills this process,
not the bench: the bench sees the pipe close and reports the exit status and stderr, an
ERROR like any control system's. JSON keeps NaN (a sensor without a message yet).
"""

from __future__ import annotations

import contextlib
import json
import os
import select
import sys
import weakref
from pathlib import Path
from typing import Any

from hilbench.control.contract import ControlSystemError

MAX_LINE = 16 * 1024 * 1024  # bytes of one answer: an FMU has at most MAX_VARIABLES values
ANSWER_TIMEOUT = 60.0  # s wall-clock for one call (instantiation loads a native library)


class WorkerStepper:
    """The bench's end: a Stepper whose FMU is in the worker process."""

    def __init__(self, path: Path, timeout: float = ANSWER_TIMEOUT) -> None:
        from hilbench.protocol.child import ControlProcess

        self.timeout = timeout
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()
        argv = [sys.executable, "-m", "hilbench.fmi.worker", str(to_child_r), str(from_child_w)]
        self._process = ControlProcess(argv, pass_fds=(to_child_r, from_child_w))
        os.close(to_child_r)
        os.close(from_child_w)
        self._buffer = b""
        self._path = path
        self._closed = False
        # the in-process link leaves the system to its owner: the worker ends with this object
        # at the latest (or at the bench's exit), never outlives the bench
        self._finalizer = weakref.finalize(
            self, _end, self._process, self._to_child, self._from_child
        )

    def _call(self, request: dict[str, Any], when: str) -> Any:
        try:
            os.write(self._to_child, (json.dumps(request) + "\n").encode())
        except OSError:
            raise self._died(when) from None
        while b"\n" not in self._buffer:
            ready, _, _ = select.select([self._from_child], [], [], self.timeout)
            if not ready:
                raise ControlSystemError(
                    f"control system FMU process did not answer {when} within {self.timeout:g} s"
                )
            chunk = os.read(self._from_child, 65536)
            if not chunk:
                raise self._died(when)
            self._buffer += chunk
            if len(self._buffer) > MAX_LINE:
                raise ControlSystemError(
                    f"control system FMU process sent more than {MAX_LINE} bytes"
                )
        line, _, self._buffer = self._buffer.partition(b"\n")
        answer = json.loads(line)
        if "error" in answer:
            raise ControlSystemError(str(answer["error"]))
        return answer.get("result")

    def _died(self, when: str) -> ControlSystemError:
        self._process.exit_status(wait=2.0)
        return ControlSystemError(self._process.failure(when).replace("process", "FMU process", 1))

    def start(
        self, inputs: dict[str, list[int]], outputs: dict[str, list[int]],
        parameters: list[tuple[str, int, Any]], t0: float,
    ) -> dict[str, list[Any]]:  # fmt: skip
        request = {"op": "start", "path": str(self._path), "inputs": inputs, "outputs": outputs,
                   "parameters": parameters, "t0": t0}  # fmt: skip
        return self._call(request, "while it instantiated the FMU")  # type: ignore[no-any-return]

    def step(self, t: float, h: float, values: dict[str, list[Any]]) -> dict[str, list[Any]]:
        return self._call({"op": "step", "t": t, "h": h, "values": values}, f"at doStep(t={t:g})")  # type: ignore[no-any-return]

    def set(self, type_: str, vr: int, value: Any) -> None:
        self._call(
            {"op": "set", "type": type_, "vr": vr, "value": value}, "while setting a parameter"
        )

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        try:
            if self._process.exit_status() is None:
                self._call({"op": "close"}, "at terminate")
        except ControlSystemError:
            pass  # it is ending anyway; a step's failure has been reported
        finally:
            self._finalizer()


def _end(process: Any, to_child: int, from_child: int) -> None:
    with contextlib.suppress(OSError):
        os.close(to_child)  # the worker reads EOF and ends
    process.stop(timeout=5.0)
    with contextlib.suppress(OSError):
        os.close(from_child)


def serve(fd_in: int, fd_out: int) -> int:
    """The worker's end: an FmpyStepper driven by the bench's requests."""
    from hilbench.fmi.control import FmpyStepper, failure_text

    stepper: FmpyStepper | None = None
    # what the FMU prints goes to stderr: the bench's tail of it explains a crash, and the
    # bench's own stdout (a report, JUnit on -) stays the bench's
    os.dup2(2, 1)
    with os.fdopen(fd_in, "rb") as requests, os.fdopen(fd_out, "wb", buffering=0) as answers:
        for line in iter(lambda: requests.readline(MAX_LINE), b""):
            request = json.loads(line)
            op = request.get("op")
            try:
                result: Any = None
                if op == "start":
                    stepper = FmpyStepper(Path(request["path"]))
                    result = stepper.start(request["inputs"], request["outputs"],
                                           request["parameters"], request["t0"])  # fmt: skip
                elif op == "step" and stepper is not None:
                    result = stepper.step(request["t"], request["h"], request["values"])
                elif op == "set" and stepper is not None:
                    stepper.set(request["type"], request["vr"], request["value"])
                elif op == "close":
                    if stepper is not None:
                        stepper.close()
                    answers.write(b'{"result": null}\n')
                    return 0
                answer = {"result": result}
            except Exception as exc:  # fmpy's FMICallException: the FMU said fmi2Error
                what = {"start": "instantiation", "step": "doStep"}.get(op, op)
                log = stepper.log if stepper is not None else ()
                answer = {"error": failure_text(str(what), exc, log)}
            answers.write((json.dumps(answer) + "\n").encode())
    return 0


if __name__ == "__main__":
    sys.exit(serve(int(sys.argv[1]), int(sys.argv[2])))
