"""A control system's own process, started by the bench (`control_command`).

Its stderr is passed on to the bench's own, as an inherited one would be, and the last of it
is kept (bounded) so that a process that dies can be reported with its exit status and its
last words, at once, rather than as a silence after the connect timeout.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import threading
from collections.abc import Sequence

TAIL_BYTES = 4096  # of stderr kept for the report
TAIL_LINES = 12  # of those, the lines a reason quotes


class ControlProcess:
    def __init__(self, argv: Sequence[str], pass_fds: Sequence[int] = ()) -> None:
        self.argv = list(argv)
        self._tail = b""
        self._lock = threading.Lock()
        self.process = subprocess.Popen(
            self.argv, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, pass_fds=tuple(pass_fds)
        )
        assert self.process.stderr is not None
        self._drain = threading.Thread(
            target=self._pass_on, args=(self.process.stderr.fileno(),), daemon=True
        )
        self._drain.start()

    def _pass_on(self, fd: int) -> None:
        """Copy the child's stderr to ours as it comes, keeping its last TAIL_BYTES."""
        while True:
            try:
                chunk = os.read(fd, 65536)
            except OSError:
                return
            if not chunk:
                return
            with self._lock:
                self._tail = (self._tail + chunk)[-TAIL_BYTES:]
            with contextlib.suppress(OSError):
                os.write(2, chunk)

    def exit_status(self, wait: float = 0.0) -> int | None:
        """The exit status once it has ended (waiting up to `wait` s), else None."""
        if wait > 0:
            with contextlib.suppress(subprocess.TimeoutExpired):
                self.process.wait(timeout=wait)
        return self.process.poll()

    def stderr_tail(self) -> str:
        """Its last lines of stderr (at most TAIL_LINES), after the pipe has been read out."""
        self._drain.join(timeout=0.5)  # to its end, unless a grandchild holds the pipe
        with self._lock:
            text = self._tail.decode("utf-8", errors="replace")
        lines = [_printable(line.rstrip()) for line in text.splitlines() if line.strip()]
        return "\n".join(lines[-TAIL_LINES:])

    def failure(self, when: str) -> str:
        """'control system process exited with status 3 before it connected; ...'."""
        status = self.process.returncode
        if status is not None and status < 0:
            try:
                name = signal.Signals(-status).name
            except ValueError:
                name = f"signal {-status}"
            ended = f"was killed by {name}"
        else:
            ended = f"exited with status {status}"
        tail = self.stderr_tail()
        said = f"; the last lines of its stderr:\n{tail}" if tail else "; its stderr was empty"
        program = os.path.basename(self.argv[0]) if self.argv else "?"
        return f"control system process ({program}) {ended} {when}{said}"

    def stop(self, timeout: float = 5.0) -> None:
        """Wait for it to end (it was told bye), then kill it."""
        try:
            self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self._drain.join(timeout=1.0)
        if self.process.stderr is not None and not self._drain.is_alive():
            self.process.stderr.close()  # (while a grandchild holds the pipe it stays open)


def _printable(line: str) -> str:
    """A line of a process's stderr as a reason may quote it: control characters (colour
    escapes, NUL, a right-to-left override) shown as escapes, not passed on raw."""
    return line if line.isprintable() else "".join(map(_escaped, line))


def _escaped(c: str) -> str:
    if c.isprintable():
        return c
    code = ord(c)
    return f"\\x{code:02x}" if code < 256 else f"\\u{code:04x}"
