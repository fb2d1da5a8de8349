"""ArduSub's SITL as a child process of the run: its command line, start and end.

Only the process the bench started is ever ended, by its own handle (terminate, then kill).
"""

from __future__ import annotations

import subprocess
from collections.abc import Sequence
from pathlib import Path
from typing import IO


def sitl_command(
    binary: str | Path,
    home: tuple[float, float, float],
    *,
    instance: int = 0,
    speedup: float = 10.0,
    defaults: Sequence[str | Path] = (),
) -> tuple[str, ...]:
    """The ArduSub SITL command line for the JSON physics, home at the surface.

    home: (latitude deg, longitude deg, heading deg); the altitude is always 0, because
    ArduSub recalibrates its depth sensor whenever it reads a positive altitude.
    """
    lat, lon, heading = home
    cmd = [
        str(binary),
        "--model", "JSON:127.0.0.1",
        "--home", f"{lat:.7f},{lon:.7f},0,{heading:g}",
        "--speedup", f"{speedup:g}",
        "-I", str(instance),
        "-w",  # wipe stored parameters: every run starts from the same defaults
    ]  # fmt: skip
    if defaults:
        cmd += ["--defaults", ",".join(str(d) for d in defaults)]
    return tuple(cmd)


class SitlProcess:
    """One ArduSub SITL child: output to a log file (or nowhere), no standard input.

    It runs in `cwd`, by default the log's directory: the SITL writes its parameter store
    (eeprom.bin) and its dataflash logs (logs/*.BIN) into its working directory, which
    must not be wherever the user happens to run hilbench.
    """

    def __init__(
        self, command: Sequence[str], log: Path | None = None, cwd: Path | None = None
    ) -> None:
        if not command:
            raise ValueError("an empty SITL command line")
        workdir = cwd if cwd is not None else (Path(log).parent if log else None)
        self.cwd = workdir
        self._log: IO[bytes] | None = open(log, "wb") if log else None  # noqa: SIM115
        try:
            self.process: subprocess.Popen[bytes] | None = subprocess.Popen(
                list(command),
                cwd=workdir,
                stdin=subprocess.DEVNULL,
                stdout=self._log or subprocess.DEVNULL,
                stderr=subprocess.STDOUT,
            )
        except OSError as exc:
            self._close_log()
            raise OSError(f"cannot start the ArduSub SITL {command[0]!r}: {exc}") from exc

    @property
    def running(self) -> bool:
        return self.process is not None and self.process.poll() is None

    def stop(self, timeout: float = 5.0) -> int | None:
        """End the child (terminate, then kill after timeout); its exit code."""
        code = None
        if self.process is not None:
            self.process.terminate()
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout)
            code = self.process.returncode
            self.process = None
        self._close_log()
        return code

    def _close_log(self) -> None:
        if self._log is not None:
            self._log.close()
            self._log = None
