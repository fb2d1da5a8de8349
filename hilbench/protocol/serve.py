"""The control-system side of the link: run any ControlSystem as its own process.

  hilbench control --connect HOST:PORT --system package.module:ClassName [--serial DEVICE]
  python -m hilbench.protocol.serve --connect HOST:PORT --system package.module:ClassName

The control system connects to the bench (the bench listens; it starts first and may start
this process itself). It decodes the measurement frames back into hilbench.sensors.messages
objects, calls cs.step once per tick and answers with a telegram and a status line. After a
dropped connection it reconnects for up to `reconnect_timeout` and carries on with its state.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import re
import sys
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TextIO

from hilbench.control.contract import (
    ControlInput,
    ControlStatus,
    ControlSystem,
    ControlSystemError,
    checked_commands,
    checked_output,
    checked_status,
    passes_through,
    raised_text,
    two_phase,
)
from hilbench.protocol.errors import LinkError, ProtocolError
from hilbench.protocol.measurement_frames import decode_measurement
from hilbench.protocol.operator import (
    PROTOCOL_VERSION,
    command_from_json,
    config_from_json,
    integer,
    number,
    status_to_json,
)
from hilbench.protocol.session import Session
from hilbench.protocol.streams import (
    FdStream,
    SerialStream,
    SocketStream,
    Stream,
    connect,
    parse_address,
)
from hilbench.protocol.telegram import telegram_from_commands
from hilbench.sensors.messages import AnyMeasurement

FRAME_WAIT = 2.0  # s wall-clock a tick waits for the measurement frames it announces
MAX_TRACEBACK = 8192  # characters of the system's traceback sent to the bench, from the end
MAX_PENDING = 4096  # measurement frames or operator messages held before a tick takes them


class _BenchGoneError(Exception):
    """The bench said bye, or did not come back after a drop."""


def serve_control_system(
    cs: ControlSystem,
    host: str,
    port: int,
    *,
    serial_device: str | None = None,
    baud: int = 115200,
    data_stream: Stream | None = None,
    connect_timeout: float = 10.0,
    reconnect_timeout: float = 10.0,
    idle_timeout: float = 600.0,
    log: TextIO | None = None,
) -> int:
    """Serve `cs` to the bench at host:port until it says bye; 0 on a clean end, 1 otherwise.

    The operator channel is TCP to host:port. The data link is what the bench's link message
    names: a TCP port, or a serial line (`serial_device` at `baud`, or an already-open
    `data_stream`, e.g. the master side of a pseudo-terminal).
    """
    log = log if log is not None else sys.stderr  # looked up now: test runners swap it
    serial_stream = data_stream
    if serial_stream is None and serial_device:
        serial_stream = SerialStream(serial_device, baud)
    server = _Server(cs, idle_timeout, log)
    timeout = connect_timeout
    try:
        while True:
            try:
                session = _open(host, port, serial_stream, time.monotonic() + timeout)
            except LinkError as exc:
                print(f"hilbench control: {exc}", file=log)
                return 1
            try:
                server.run(session)
                return 0
            except LinkError as exc:
                if exc.reason != "closed":
                    print(f"hilbench control: {exc}", file=log)
                    return 1
                timeout = reconnect_timeout  # dropped: try to come back
            finally:
                session.close(data_too=serial_stream is None)
    except _BenchGoneError:
        return 0
    finally:
        if serial_stream is not None:
            serial_stream.close()


def _open(host: str, port: int, serial_stream: Stream | None, deadline: float) -> Session:
    operator = SocketStream(connect(host, port, deadline, "operator channel"), "operator channel")
    session = Session(operator)
    session.send_json({"type": "hello", "protocol": PROTOCOL_VERSION})
    while time.monotonic() < deadline:
        messages, _ = session.poll(deadline)
        if not messages:
            continue
        link = messages[0]
        session.unread(messages[1:])  # the reset may come in the same read as the link
        if link.get("type") != "link" or link.get("kind") not in ("tcp", "serial"):
            raise LinkError("garbage", f"expected a link message, got {str(link)[:80]}")
        if link["kind"] == "serial":
            if serial_stream is None:
                raise LinkError("closed", "the bench uses a serial data link: give --serial")
            session.attach(serial_stream)
            return session
        data_host, data_port = str(link.get("host")), link.get("port")
        if not isinstance(data_port, int):
            raise LinkError("garbage", "link message without an integer 'port'")
        session.attach(
            SocketStream(connect(data_host, data_port, deadline, "data link"), "data link")
        )
        return session
    raise LinkError("silent", "the bench did not answer hello")


class _Server:
    def __init__(self, cs: ControlSystem, idle_timeout: float, log: TextIO) -> None:
        self.cs, self.idle_timeout, self.log = cs, idle_timeout, log
        self.two_phase = two_phase(cs)  # checked once
        self.ids: list[str] | None = None
        self.utc_epoch = 0.0
        self.received: list[AnyMeasurement | None] = []  # None: a frame that did not decode

    def run(self, session: Session) -> None:
        self.received = []  # frames of a dropped connection are lost with it
        queue: list[dict[str, Any]] = []
        while True:
            if not queue:
                messages, frames = session.poll(time.monotonic() + self.idle_timeout)
                if not messages and not frames:
                    raise LinkError("silent", f"no word from the bench for {self.idle_timeout} s")
                self._take(frames)
                queue += messages
                if len(queue) > MAX_PENDING:
                    raise LinkError("flood", f"more than {MAX_PENDING} operator messages queued")
                continue
            message = queue.pop(0)
            kind = message["type"]
            if kind == "bye":
                raise _BenchGoneError
            if kind == "reset":
                self.reset(session, message)
            elif kind == "tick":
                self.tick(session, message, queue)
            else:
                raise LinkError("garbage", f"unexpected message type {kind[:40]!r}")

    def _take(self, frames: list[bytes]) -> None:
        if len(self.received) + len(frames) > MAX_PENDING:
            raise LinkError("flood", f"more than {MAX_PENDING} measurement frames without a tick")
        for frame in frames:
            try:
                self.received.append(decode_measurement(frame, self.utc_epoch))
            except ProtocolError as exc:
                print(f"hilbench control: measurement frame dropped: {exc}", file=self.log)
                self.received.append(None)

    def reset(self, session: Session, message: dict[str, Any]) -> None:
        try:
            config = config_from_json(message.get("config", {}))
        except ProtocolError as exc:
            session.send_json({"type": "error", "message": str(exc)})
            raise LinkError("garbage", str(exc)) from None
        epoch = message.get("utc_epoch", 0.0)
        if not isinstance(epoch, int | float) or isinstance(epoch, bool) or not epoch >= 0:
            raise LinkError("garbage", "reset.utc_epoch must be a non-negative number")
        self.utc_epoch = float(epoch)
        self.ids = [t.id for t in config.thrusters]
        with self._reporting_failure(session, "reset()"):
            self.cs.reset(config)
        session.send_json({"type": "ready"})

    def tick(self, session: Session, message: dict[str, Any], queue: list[dict[str, Any]]) -> None:
        try:
            step, t = integer(message, "step", "tick"), number(message, "t", "tick")
            n_frames = integer(message, "frames", "tick")
            commands = tuple(
                command_from_json(c, f"tick.commands[{i}]")
                for i, c in enumerate(message.get("commands", []))
            )
        except ProtocolError as exc:
            raise LinkError("garbage", str(exc)) from None
        if self.ids is None:
            raise LinkError("garbage", "tick before reset")
        deadline = time.monotonic() + FRAME_WAIT
        while len(self.received) < n_frames and time.monotonic() < deadline:
            messages, frames = session.poll(deadline)
            self._take(frames)
            queue += messages
        arrived = self.received[:n_frames]
        del self.received[:n_frames]
        inp = ControlInput(t, tuple(m for m in arrived if m is not None), commands)
        ids = self.ids
        with self._reporting_failure(session):
            # checked here, by the rules the bench applies in-process, before anything is
            # encoded: the same system gets the same verdict and text on every link
            finish: Callable[[], ControlStatus]
            if self.two_phase is not None:  # the telegram leaves before the bookkeeping
                second = self.two_phase
                thruster_commands = checked_commands(second.step_commands(inp), ids)

                def finish() -> ControlStatus:
                    return checked_status(second.step_status())
            else:
                out = checked_output(self.cs.step(inp), ids)
                thruster_commands, finish = out.thruster_commands, lambda: out.status
            session.send_frame(telegram_from_commands(step % 65536, ids, thruster_commands))
            session.send_json(status_to_json(step, finish()))

    @contextlib.contextmanager
    def _reporting_failure(self, session: Session, during: str = "") -> Iterator[None]:
        """The system under test failed (raised, SystemExit too, or broke the contract):
        tell the bench in the words it uses in-process, with the traceback, then stop."""
        try:
            yield
        except LinkError:
            raise
        except ControlSystemError as exc:
            session.send_json({"type": "error", "fault": "control", "message": str(exc)})
            raise LinkError("peer_error", str(exc)) from None
        except BaseException as exc:
            if passes_through(exc):
                raise
            text = raised_text(exc, during)
            trace = "".join(traceback.format_exception(exc))[-MAX_TRACEBACK:]
            message = {"type": "error", "fault": "control", "message": text, "traceback": trace}
            session.send_json(message)
            raise LinkError("peer_error", text) from exc


_SYSTEM = re.compile(r"[A-Za-z_][\w.]*:[A-Za-z_]\w*")


def load_system(spec: str, search_path: Sequence[str] = ()) -> ControlSystem:
    """'package.module:ClassName' -> an instance (importlib, never eval); the current folder
    is searched first, as `python -m` does, and the folders of search_path after what is
    installed (the bench passes the case's folder and its project's root)."""
    if not _SYSTEM.fullmatch(spec):
        raise ValueError(f"--system must be module:Class, got {spec!r}")
    module_name, class_name = spec.split(":")
    if os.getcwd() not in sys.path:  # as `python -m`: the user's own module in this folder
        sys.path.insert(0, os.getcwd())
    sys.path.extend(f for f in search_path if f not in sys.path)
    module = importlib.import_module(module_name)
    cls = getattr(module, class_name, None)
    if not isinstance(cls, type):
        raise ValueError(f"{module_name} has no class {class_name}")
    system = cls()
    if not isinstance(system, ControlSystem):
        raise ValueError(f"{spec} does not have reset(config) and step(inp)")
    return system


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="hilbench control", description=__doc__.split("\n")[0])
    p.add_argument("--connect", required=True, metavar="HOST:PORT", help="bench operator port")
    p.add_argument("--system", required=True, metavar="MODULE:CLASS", help="ControlSystem class")
    p.add_argument(
        "--serial", metavar="DEVICE", help="serial data link (kind serial): a device, or fd:N"
    )
    p.add_argument("--baud", type=int, default=115200)
    p.add_argument(
        "--search-path",
        action="append",
        default=[],
        metavar="DIR",
        help="a folder to find the system's module in, after installed modules (repeatable)",
    )
    p.add_argument("--connect-timeout", type=float, default=10.0, metavar="S")
    return p


def control_main(argv: list[str]) -> int:
    args = build_parser().parse_args(argv)
    try:
        host, port = parse_address(args.connect)
        system = load_system(args.system, args.search_path)
    except (ValueError, ImportError) as exc:
        print(f"hilbench control: {exc}", file=sys.stderr)
        return 2
    serial_device, stream = args.serial, None
    if serial_device and serial_device.startswith("fd:"):  # an inherited pty end
        if not serial_device[3:].isdigit():
            print("hilbench control: --serial fd:N needs a descriptor number", file=sys.stderr)
            return 2
        stream, serial_device = FdStream(int(serial_device[3:]), "serial (fd)"), None
    return serve_control_system(
        system,
        host,
        port,
        serial_device=serial_device,
        baud=args.baud,
        data_stream=stream,
        connect_timeout=args.connect_timeout,
    )


if __name__ == "__main__":
    sys.exit(control_main(sys.argv[1:]))
