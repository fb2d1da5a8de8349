"""The bench side of a separate-process control system: `RemoteControlSystem`.

It meets the ControlSystem contract (reset/step) by talking to a peer over the operator
channel and a data link (docs/protocol.md):

  bench listens on host:port (operator channel); the control system connects and says
    {"type":"hello","protocol":1}
  bench answers {"type":"link","kind":"tcp","host":H,"port":P,"resume":false}
    (or "kind":"serial": use your own serial device); the control system opens the data link
  bench {"type":"reset","config":{...}}          -> control system {"type":"ready"}
  per step: measurement frames on the data link, then
  bench {"type":"tick","step":k,"t":t,"frames":n,"commands":[...]}
                                                 -> telegram with sequence k mod 65536 on the
                                                    data link, {"type":"status","step":k,...}
  bench {"type":"bye"} at the end.

Lockstep: step() waits for the telegram and status of tick k until `step_timeout` (the
simulation loop may take the status later, with settle(), and step its plant meanwhile);
real time: step() sends and takes whatever telegram has arrived, without waiting. A peer that
stays silent past `silent_timeout`, closes, floods or sends garbage raises LinkError. The
control system's own failures raise ControlSystemError, worded as in-process: an `error`
message, a status the contract refuses, or the end of the process the bench started for it
(its exit status and last stderr; one that ends before connecting is seen at once).
"""

from __future__ import annotations

import contextlib
import os
import select
import socket
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

from hilbench.control.contract import (
    MAX_MESSAGE,
    ContractError,
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
    ControlSystemError,
)
from hilbench.protocol.child import ControlProcess
from hilbench.protocol.config import LinkConfig
from hilbench.protocol.errors import LinkError, ProtocolError
from hilbench.protocol.framing import encode_line
from hilbench.protocol.measurement_frames import encode_measurement
from hilbench.protocol.operator import (
    PROTOCOL_VERSION,
    command_to_json,
    config_to_json,
    status_from_json,
)
from hilbench.protocol.session import Session
from hilbench.protocol.streams import SerialStream, SocketStream, Stream, listen
from hilbench.protocol.telegram import commands_from_telegram, decode_telegram

CHILD_POLL = 0.05  # s between looks at a started control process while waiting for it
MAX_REMOTE_TRACEBACK = 16_384  # characters of a remote system's traceback kept


class RemoteTraceback(Exception):  # noqa: N818 (a traceback's text, not an error of its own)
    """The traceback a control system in its own process sent with its error: the cause
    of the ControlSystemError, so the item's traceback shows the system's own frames."""

    def __str__(self) -> str:
        return "\n" + str(self.args[0] if self.args else "")


class RemoteControlSystem:
    def __init__(self, config: LinkConfig) -> None:
        if config.kind not in ("tcp", "serial"):
            raise ValueError(f"RemoteControlSystem serves links tcp and serial, not {config.kind}")
        self.cfg = config
        self._servers: tuple[socket.socket, socket.socket | None] | None = None
        self._listening = threading.Lock()  # a peer thread may ask the address meanwhile
        self._serial: Stream | None = None
        self._pty_master: int | None = None  # the control system's end of a bench-made pty
        if config.kind == "serial":
            assert config.serial_device is not None  # LinkConfig checks this
            device = config.serial_device
            if device == "pty":  # HIL without hardware: a pseudo-terminal pair
                self._pty_master, slave = os.openpty()
                device = os.ttyname(slave)
                os.close(slave)  # pyserial opens it again by name
            self._serial = SerialStream(device, config.baud)
        self._session: Session | None = None
        self._process: ControlProcess | None = None
        self._connected_once = False  # a started process that never connected is killed at close
        self._config: ControlConfig | None = None
        self._ids: list[str] = []
        self._step = 0
        self._bad_run = 0
        self._last_valid_wall = time.monotonic()
        self._status = ControlStatus()
        self._held: ControlOutput | None = None
        self._owed: tuple[int, float] | None = None  # (tick, deadline) whose status is unread
        self.counters = {"telegrams": 0, "bad_telegrams": 0, "stale_telegrams": 0, "timeouts": 0}

    @property
    def pty_master(self) -> int | None:
        """With serial_device 'pty': the file descriptor of the control system's end."""
        return self._pty_master

    def _listen(self) -> tuple[socket.socket, socket.socket | None]:
        """The operator channel's and the data link's listening sockets, opened when first
        needed: `hilbench validate` builds every item, and must not take anybody's port."""
        with self._listening:
            if self._servers is None:
                cfg = self.cfg
                data = listen(cfg.host, cfg.data_port) if cfg.kind == "tcp" else None
                self._servers = listen(cfg.host, cfg.port), data
            return self._servers

    @property
    def address(self) -> tuple[str, int]:
        """Where the control system connects its operator channel (port 0 resolved)."""
        host, port = self._listen()[0].getsockname()[:2]
        return str(host), int(port)

    def _spawn(self, command: list[str]) -> None:
        """Start the control system; '{host}', '{port}' and '{serial}' (a serial argument for
        `hilbench control`: `--serial fd:N` for a bench-made pty) are filled in."""
        host, port = self.address
        serial = f"fd:{self._pty_master}" if self._pty_master is not None else ""
        argv = [
            a.replace("{host}", host).replace("{port}", str(port)).replace("{serial}", serial)
            for a in command
        ]
        fds = (self._pty_master,) if self._pty_master is not None else ()
        try:
            self._process = ControlProcess(argv, pass_fds=fds)
        except OSError as exc:  # no such program, not executable
            raise ControlSystemError(f"control system process could not start: {exc}") from None

    # --- connection ---------------------------------------------------------------------

    def connect(self, resume: bool = False) -> None:
        with self._watching("before it connected"):
            self._connect(resume)

    def _connect(self, resume: bool) -> None:
        starting = bool(self.cfg.control_command) and self._process is None
        if starting:
            # started on the first connect, not when built: `hilbench validate` builds every
            # item without running it, and must not start anybody's control system
            self._spawn(self.cfg.control_command or [])
        server, data_server = self._listen()
        # a process of ours has start_timeout to get going (imports, compilation: slow under
        # load, and no failure of the system); connect_timeout counts from its connection
        timeout = self.cfg.start_timeout if starting else self.cfg.connect_timeout
        sock = self._accept(server, timeout, "operator channel", starting)
        self._connected_once = True
        deadline = time.monotonic() + self.cfg.connect_timeout
        operator = SocketStream(sock, "operator channel", self.cfg.write_timeout)
        session = Session(operator)
        hello = self._first_message(session, deadline)
        if hello.get("type") != "hello" or hello.get("protocol") != PROTOCOL_VERSION:
            operator.close()
            raise LinkError(
                "garbage", f"expected hello with protocol {PROTOCOL_VERSION}, got {str(hello)[:80]}"
            )
        link: dict[str, Any] = {"type": "link", "kind": self.cfg.kind, "resume": resume}
        if data_server is not None:
            link["host"], link["port"] = data_server.getsockname()[:2]
        operator.write(encode_line(link))
        if data_server is not None:
            data: Stream = SocketStream(
                self._accept(data_server, max(0.0, deadline - time.monotonic()), "data link"),
                "data link",
                self.cfg.write_timeout,
            )
        else:
            assert self._serial is not None
            data = self._serial
        session.attach(data)
        self._session = session
        self._last_valid_wall = time.monotonic()

    def _accept(
        self, server: socket.socket, timeout: float, what: str, starting: bool = False
    ) -> socket.socket:
        """The next connection to `server` within `timeout` s (`starting`: of the start of
        a process of ours). A process of ours that ends meanwhile is reported at once."""
        deadline = time.monotonic() + timeout
        child = self._process
        while True:
            wait = max(0.0, deadline - time.monotonic())
            ready, _, _ = select.select([server], [], [], min(wait, CHILD_POLL) if child else wait)
            if ready:
                conn, _ = server.accept()
                return conn
            if child is not None and child.exit_status() is not None:
                raise ControlSystemError(child.failure("before it connected"))
            if time.monotonic() >= deadline:
                break
        if starting and child is not None:
            raise ControlSystemError(
                f"control system process did not connect within {timeout:.1f} s of its start "
                "(link option start_timeout) and is still running"
            )
        raise LinkError("silent", f"{what}: no control system connected within {timeout:.1f} s")

    @contextlib.contextmanager
    def _watching(self, when: str) -> Iterator[None]:
        """A link that failed because the control process died is that process's failure:
        its exit status and its last stderr say why, in the item's reason."""
        try:
            yield
        except LinkError as exc:
            child = self._process
            wait = 0.5 if exc.reason == "closed" else 0.0  # a closed socket comes before the exit
            if child is None or child.exit_status(wait) is None:
                raise
            raise ControlSystemError(child.failure(when)) from None

    def _first_message(self, session: Session, deadline: float) -> dict[str, Any]:
        while time.monotonic() < deadline:
            messages, _ = session.poll(deadline)
            if messages:
                session.unread(messages[1:])
                return messages[0]
        session.close()
        raise LinkError(
            "silent",
            f"the control system connected but said nothing within "
            f"{self.cfg.connect_timeout:.1f} s",
        )

    def disconnect(self) -> None:
        """Drop the connection (the link fault 'drop'); the peer is expected to reconnect."""
        if self._session is not None:
            self._session.close(data_too=self._serial is None)
            self._session = None
        self._owed = None  # lost with the connection

    def reconnect(self) -> None:
        self.connect(resume=True)

    def _require(self) -> Session:
        if self._session is None:
            raise LinkError("closed", "no control system connected")
        return self._session

    # --- the contract --------------------------------------------------------------------

    def reset(self, config: ControlConfig) -> None:
        if self._session is None:
            self.connect()
        with self._watching("before it answered reset"):
            self._reset(config)

    def _reset(self, config: ControlConfig) -> None:
        session = self._require()
        self._config, self._ids = config, [t.id for t in config.thrusters]
        self._step, self._held, self._owed = 0, None, None
        reset = {"type": "reset", "config": config_to_json(config), "utc_epoch": self.cfg.utc_epoch}
        session.send_json(reset)
        deadline = time.monotonic() + self.cfg.connect_timeout
        while time.monotonic() < deadline:
            messages, frames = session.poll(deadline)
            if frames:
                raise LinkError("garbage", "data arrived on the data link before any tick")
            for m in messages:
                if m["type"] == "ready":
                    return
                self._unexpected(m)
        raise LinkError("silent", f"no 'ready' within {self.cfg.connect_timeout:.1f} s of reset")

    def step(self, inp: ControlInput) -> ControlOutput:
        """The contract's step: the new output, or the last one held when none arrived."""
        out = self.exchange(inp)
        if out is not None:
            self._held = out
        return self._held if self._held is not None else ControlOutput({}, ControlStatus())

    def exchange(
        self,
        inp: ControlInput,
        meanwhile: Callable[[], None] | None = None,
        status_later: bool = False,
    ) -> ControlOutput | None:
        """Send tick k with its measurements; the output for tick k (lockstep), the newest
        that has arrived (real time), or None.

        `meanwhile` runs once tick k is on its way, while the control system steps (the
        bench's own work that does not need the answer). With `status_later` (lockstep) the
        telegram alone is awaited: the output carries the last status, and settle() collects
        tick k's, which the control system sends after its telegram."""
        with self._watching("during the run"):
            return self._exchange(inp, meanwhile, status_later)

    def _exchange(
        self,
        inp: ControlInput,
        meanwhile: Callable[[], None] | None,
        status_later: bool,
    ) -> ControlOutput | None:
        session = self._require()
        k = self._step
        self._step += 1
        epoch = self.cfg.utc_epoch
        tick = {"type": "tick", "step": k, "t": inp.t, "frames": len(inp.measurements)}
        tick["commands"] = [command_to_json(c) for c in inp.commands]
        try:
            session.send_frames([encode_measurement(m, epoch) for m in inp.measurements])
            session.send_json(tick)
        except LinkError:
            with contextlib.suppress(LinkError):
                self.settle()  # what the last tick's status left in the buffer, if it came
            raise
        if meanwhile is not None:
            meanwhile()  # may settle() the last tick's status, arrived while the plant stepped
        self.settle()  # else now: tick k's answer is looked for only after that one
        lockstep = self.cfg.pacing == "lockstep"
        deadline = time.monotonic() + (self.cfg.step_timeout if lockstep else 0.0)
        wait_status = lockstep and not status_later
        commands, have_status = self._collect(session, k, deadline, lockstep, wait_status)
        if status_later and lockstep and commands is not None and not have_status:
            self._owed = (k, deadline)  # (a tick timed out is answered by neither, as before)
        if commands is None:
            self.counters["timeouts"] += lockstep
            silent = time.monotonic() - self._last_valid_wall
            if silent > self.cfg.silent_timeout:
                raise LinkError(
                    "silent",
                    f"no valid telegram for {silent:.1f} s "
                    f"(silent_timeout {self.cfg.silent_timeout} s)",
                )
            return None
        self._last_valid_wall = time.monotonic()
        return ControlOutput(thruster_commands=commands, status=self._status)

    def settle(self) -> ControlStatus:
        """The last tick's status: waited for, until that tick's step_timeout, when exchange()
        left it owed (status_later). Without it by then the last status stands, as a lockstep
        step without one does."""
        with self._watching("during the run"):
            self._settle_owed()
        return self._status

    def _settle_owed(self) -> None:
        if self._owed is not None:
            k, deadline = self._owed
            self._owed = None
            session = self._require()
            self._collect(session, k, deadline, lockstep=True, wait_status=True, telegram=False)

    def poll(self) -> ControlOutput | None:
        """Real time: the newest telegram that arrived since the last call, without waiting."""
        session = self._require()
        with self._watching("during the run"):
            commands, _ = self._collect(session, self._step - 1, time.monotonic(), lockstep=False)
        if commands is None:
            return None
        self._last_valid_wall = time.monotonic()
        return ControlOutput(thruster_commands=commands, status=self._status)

    def _collect(
        self,
        session: Session,
        k: int,
        deadline: float,
        lockstep: bool,
        wait_status: bool = True,
        telegram: bool = True,
    ) -> tuple[dict[str, float] | None, bool]:
        """Read telegrams and status until tick k's telegram (if `telegram`) and status (if
        `wait_status`) have arrived, or `deadline`: (commands or None, whether the status
        came). Frames read while only the status is awaited are left for the next tick."""
        commands: dict[str, float] | None = None
        have_status, received = False, 0
        ahead: list[bytes] = []  # frames of the next tick, read while settling this one's status
        later: list[dict[str, Any]] = []  # and its status
        while True:
            messages, frames = session.poll(deadline)
            if not telegram:  # settling: the next tick's telegram waits for it, and is counted then
                ahead += frames
                frames = []
            received += len(messages) + len(frames)
            if received + len(ahead) > self.cfg.max_frames_per_step:  # bounded, ahead too
                raise LinkError(
                    "flood",
                    f"more than {self.cfg.max_frames_per_step} messages "
                    f"from the control system in one step",
                )
            for frame in frames:
                got, sequence = self._telegram(frame)
                if got is None:
                    continue
                if lockstep and sequence != k % 65536:
                    self.counters["stale_telegrams"] += 1
                    continue
                commands = got
                self.counters["telegrams"] += 1
            for i, m in enumerate(messages):
                if not telegram and have_status:  # settled: the rest is the next tick's (an
                    later += messages[i:]  # error of that tick is raised at that tick's time)
                    received -= len(messages) - i
                    break
                if m["type"] != "status":
                    self._unexpected(m)
                elif not lockstep or m.get("step") == k:
                    self._status = status_from_json_or_link_error(m)
                    have_status = True
                elif not telegram and m.get("step") == k + 1 and not later:
                    later.append(m)  # settling: the tick sent since, answered already
                    received -= 1  # counted with that tick
            done = (commands is not None or not telegram) and (have_status or not wait_status)
            if done or time.monotonic() >= deadline:
                session.unread(later, ahead)
                return commands, have_status

    def _telegram(self, frame: bytes) -> tuple[dict[str, float] | None, int]:
        """A frame's commands and sequence; (None, -1) for a malformed one, which is counted,
        and raises LinkError after max_bad_telegrams in a row (across steps)."""
        try:
            telegram = decode_telegram(frame)
            got = commands_from_telegram(telegram, self._ids)
        except ProtocolError as exc:
            self.counters["bad_telegrams"] += 1
            self._bad_run += 1
            if self._bad_run >= self.cfg.max_bad_telegrams:
                raise LinkError(
                    "garbage", f"{self._bad_run} malformed telegrams in a row, last: {exc}"
                ) from None
            return None, -1
        self._bad_run = 0
        return got, telegram.sequence

    def _unexpected(self, m: dict[str, Any]) -> None:
        if m["type"] == "error":
            raise _reported_failure(m)
        raise LinkError("garbage", f"unexpected operator message type {m['type'][:40]!r}")

    def close(self) -> None:
        if self._session is not None:
            with contextlib.suppress(LinkError):
                self._session.send_json({"type": "bye"})
            self._session.close()
            self._session = None
        if self._serial is not None:
            self._serial.close()
        if self._pty_master is not None:
            with contextlib.suppress(OSError):
                os.close(self._pty_master)
        for server in self._servers or ():
            if server is not None:
                server.close()
        if self._process is not None:  # told bye: it ends by itself; one that never came, now
            self._process.stop(timeout=5.0 if self._connected_once else 0.0)


def _reported_failure(m: dict[str, Any]) -> ControlSystemError:
    """An `error` message: the control system's failure in its own words. `hilbench
    control` words it as the bench would in-process (`"fault": "control"`), with its
    traceback; any other system's message is quoted."""
    message = str(m.get("message"))[: 2 * MAX_MESSAGE]
    if m.get("fault") != "control":
        message = f"control system reported: {message}"
    error = ControlSystemError(message)
    trace = m.get("traceback")
    if isinstance(trace, str) and trace:
        error.__cause__ = RemoteTraceback(trace[-MAX_REMOTE_TRACEBACK:])
    return error


def status_from_json_or_link_error(m: dict[str, Any]) -> ControlStatus:
    """A status line; values the contract refuses are the control system's fault (as
    in-process), a malformed line the link's."""
    try:
        return status_from_json(m)
    except ContractError:
        raise
    except ProtocolError as exc:
        raise LinkError("garbage", f"malformed status: {exc}") from None
