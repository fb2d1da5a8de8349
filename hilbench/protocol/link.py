"""The link between the plant and the control system, the same for every transport.

`make_link(config, cs, rng)` returns a `Link`; the simulation loop calls reset(config) once
and step(inp) -> ControlOutput every control period, whatever `config.kind` is:
  inprocess  cs.step is called directly
  tcp        RemoteControlSystem over TCP (SIL)
  serial     RemoteControlSystem with a serial data link (HIL)

The Link adds what a real link does to the messages (the faults of LinkFaultSpec, drawn from
the generator it is given) and the plant's watchdog: when no valid telegram has arrived for
`watchdog_timeout` simulated seconds (counted from the first step when none has arrived
yet), every thruster is commanded to zero until one does. Before the first telegram the
plant holds zero as well, without the watchdog counting as tripped. `log_row()` gives the
values the loop logs as `link.*` (link.watchdog is 1.0 while tripped).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Protocol

import numpy as np

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
    ControlSystem,
    OperatorCommand,
    checked_output,
)
from hilbench.protocol.config import FaultKind, LinkConfig, LinkFaultSpec
from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.remote import RemoteControlSystem
from hilbench.protocol.telegram import (
    commands_from_telegram,
    decode_telegram,
    telegram_from_commands,
)
from hilbench.protocol.udp import NmeaUdpSender
from hilbench.protocol.wire_peer import WireFormatPeer
from hilbench.sensors.messages import AnyMeasurement

COUNTS = (
    "measurements_lost",  # packet_loss on the way to the control system
    "telegrams_lost",  # packet_loss on the way back
    "corrupted",  # telegrams the CRC rejected
    "discarded",  # telegrams of a silent control system
    "received",  # telegrams that reached the thrusters
    "reconnects",
)
TIME_EPSILON = 1e-9  # s; k * dt in floating point must not trip the watchdog a step early


class Peer(Protocol):
    """What the Link talks to: a control system in this process or at the far end of a wire."""

    def reset(self, config: ControlConfig) -> None: ...

    def exchange(self, inp: ControlInput) -> ControlOutput | None: ...

    def disconnect(self) -> None: ...

    def reconnect(self) -> None: ...

    def close(self) -> None: ...


class InProcessPeer:
    def __init__(self, cs: ControlSystem) -> None:
        self.cs = cs
        self.ids: dict[str, int] = {}

    def reset(self, config: ControlConfig) -> None:
        self.ids = {t.id: i for i, t in enumerate(config.thrusters)}
        self.cs.reset(config)

    def exchange(self, inp: ControlInput) -> ControlOutput | None:
        # the contract's boundary, checked as the far end of a wire checks it: refuse, never
        # guess (an unknown id dropped here would leave the thrusters at 0 and the item pass)
        return checked_output(self.cs.step(inp), self.ids)

    def disconnect(self) -> None:
        """Nothing to close: while dropped the Link simply stops calling."""

    def reconnect(self) -> None:
        """The control system object kept its state, as a reconnecting process does."""

    def close(self) -> None:
        """The caller owns the control system object."""


@dataclasses.dataclass(order=True)
class _Delayed:
    release: float
    order: int
    item: object = dataclasses.field(compare=False)


class Link:
    def __init__(
        self,
        peer: Peer,
        config: LinkConfig,
        rng: np.random.Generator,
        udp: NmeaUdpSender | None = None,
    ) -> None:
        self.peer, self.cfg, self.rng, self.udp = peer, config, rng, udp
        self.faults: list[LinkFaultSpec] = list(config.faults)
        self._ids: list[str] = []
        self._inbound: list[_Delayed] = []  # measurements on their way to the control system
        self._outbound: list[_Delayed] = []  # outputs on their way to the plant
        self._order = 0
        self._held = ControlOutput({}, ControlStatus())
        self._status = ControlStatus()
        self._last_valid: float | None = None
        self._t0: float | None = None
        self._dropped = False
        self._t_last = 0.0
        self._period = 0.0  # s, the control period the bench steps the system at
        self._t_stepped: float | None = None  # when the control system last ran
        self._deferred: list[OperatorCommand] = []  # operator commands held through an overrun
        self.watchdog_tripped = False
        self.counts = dict.fromkeys(COUNTS, 0)
        self._columns: dict[str, str] = {}  # signal -> "link.<signal>", built once
        self._meanwhile: Callable[[], None] | None = None  # the caller's work of this step

    # --- faults ---------------------------------------------------------------------------

    def inject(
        self, fault: LinkFaultSpec | FaultKind, params: dict[str, float] | None = None
    ) -> None:
        """Add a fault: a LinkFaultSpec (its start/end apply), or a kind and its parameters
        as the test-case language names them ({"extra": 0.5}), active from the current step."""
        if not isinstance(fault, LinkFaultSpec):
            fault = LinkFaultSpec(kind=fault, start=self._t_last, **(params or {}))
        self.faults.append(fault)

    def clear(self, kind: FaultKind | None = None) -> None:
        """End the active faults of `kind` (every kind: None) now."""
        t = self._t_last
        self.faults = [
            f for f in self.faults if not (self._active(f, t) and kind in (None, f.kind))
        ]

    @staticmethod
    def _active(f: LinkFaultSpec, t: float) -> bool:
        return f.start <= t + TIME_EPSILON and (f.end is None or t < f.end - TIME_EPSILON)

    def _now(self, kind: FaultKind, t: float) -> list[LinkFaultSpec]:
        return [f for f in self.faults if f.kind == kind and self._active(f, t)]

    def _delay(self, t: float) -> float:
        delay = sum(f.extra for f in self._now("latency", t))
        for f in self._now("jitter", t):
            delay += abs(f.std * float(self.rng.standard_normal()))
        return delay

    def _lost(self, t: float) -> bool:
        return any(self.rng.random() < f.probability for f in self._now("packet_loss", t))

    # --- the loop's interface -------------------------------------------------------------

    def reset(self, config: ControlConfig) -> None:
        self._ids = [t.id for t in config.thrusters]
        self._held = ControlOutput(dict.fromkeys(self._ids, 0.0), ControlStatus())
        self._inbound, self._outbound, self._last_valid, self._t0 = [], [], None, None
        self._period, self._t_stepped, self._deferred = config.control_period, None, []
        self.peer.reset(config)

    @property
    def overlaps(self) -> bool:
        """The control system steps in its own process, in lockstep: the bench can do its own
        work while it computes (step's `meanwhile`) and take its status after its telegram
        (`status_later`, then settle()). Neither changes a value: only the wall time."""
        return isinstance(self.peer, RemoteControlSystem) and self.cfg.pacing == "lockstep"

    def step(
        self,
        inp: ControlInput,
        meanwhile: Callable[[], None] | None = None,
        status_later: bool = False,
    ) -> ControlOutput:
        """The output the plant applies at inp.t. `meanwhile` (called once) is the caller's
        work that needs no answer; with `status_later` the output's status is the last one,
        and settle() gives this step's (only where `overlaps`)."""
        t = inp.t
        self._t0 = t if self._t0 is None else self._t0
        self._t_last = t
        if self.udp is not None:
            for m in inp.measurements:
                self.udp.send(m)
        self._meanwhile = meanwhile
        dropped = bool(self._now("disconnect", t))
        if dropped and not self._dropped:
            self._run_meanwhile()  # it reads the last step's status: before the line goes
            self.peer.disconnect()
        elif self._dropped and not dropped:
            self._run_meanwhile()  # before the reconnect, which may fail
            self.peer.reconnect()
            self.counts["reconnects"] += 1
        self._dropped = dropped
        if not dropped:
            self._send(inp, status_later and self.overlaps)
        self._run_meanwhile()  # not sent (dropped, overrunning): the caller's work all the same
        self._deliver_outputs(t)
        return self._apply_watchdog(t)

    def _run_meanwhile(self) -> None:
        meanwhile, self._meanwhile = self._meanwhile, None
        if meanwhile is not None:
            meanwhile()

    def settle(self) -> ControlStatus:
        """The status of the last step (waited for, if step left it to come later)."""
        if isinstance(self.peer, RemoteControlSystem):
            self._status = self.peer.settle()
        return self._status

    def _send(self, inp: ControlInput, status_later: bool) -> None:
        t = inp.t
        for m in inp.measurements:
            if self._lost(t):
                self.counts["measurements_lost"] += 1
                continue
            delay = self._release(self._inbound, t + self._delay(t)) - t
            item = dataclasses.replace(m, t_arrival=m.t_arrival + delay) if delay > 0 else m
            self._push(self._inbound, t + delay, item)
        if self._overrunning(t):
            self._deferred += inp.commands  # they wait, as the measurements do, for its step
            return
        self._t_stepped = t
        ready = self._pop(self._inbound, t)
        measurements: tuple[AnyMeasurement, ...] = tuple(ready)  # type: ignore[arg-type]
        commands, self._deferred = (*self._deferred, *inp.commands), []
        inp = dataclasses.replace(inp, measurements=measurements, commands=commands)
        if isinstance(self.peer, RemoteControlSystem):
            out = self.peer.exchange(inp, self._run_meanwhile, status_later)
        else:
            out = self.peer.exchange(inp)
        if out is not None:
            self._receive(out, t)

    def _overrunning(self, t: float) -> bool:
        """An overloaded control computer: its period stretched by the overrun's `extra`, it
        runs at the first tick at least period + extra after its last step, and the
        thrusters keep its last telegram meanwhile (as a real one's would)."""
        extra = max((f.extra for f in self._now("overrun", t)), default=0.0)
        if extra == 0.0 or self._t_stepped is None:
            return False
        return t - self._t_stepped < self._period + extra - TIME_EPSILON

    def poll(self, t: float) -> ControlOutput:
        """The communication loop between two steps (real time): take a telegram that has
        arrived since, so the plant gets it at the 0.010 s tick rather than the next step."""
        poll = getattr(self.peer, "poll", None)
        if poll is not None and not self._dropped:
            out = poll()
            if out is not None:
                self._receive(out, t)
        self._deliver_outputs(t)
        return self._apply_watchdog(t)

    def _receive(self, out: ControlOutput, t: float) -> None:
        """An answer of the control system, through the faults that act on the way back."""
        self._status = out.status  # status comes on the operator channel, not in the telegram
        if self._now("silent", t):
            self.counts["discarded"] += 1
        elif self._lost(t):
            self.counts["telegrams_lost"] += 1
        elif not self._survives_corruption(out, t):
            self.counts["corrupted"] += 1
        else:
            self._push(self._outbound, t + self._delay(t), out)

    def _survives_corruption(self, out: ControlOutput, t: float) -> bool:
        """Flip one byte of the telegram with the fault's probability and decode it again."""
        for f in self._now("corrupt", t):
            if self.rng.random() >= f.probability:
                continue
            data = bytearray(telegram_from_commands(0, self._ids, out.thruster_commands))
            data[int(self.rng.integers(len(data)))] ^= int(self.rng.integers(1, 256))
            try:
                commands_from_telegram(decode_telegram(bytes(data)), self._ids)
            except ProtocolError:
                return False
        return True

    def _deliver_outputs(self, t: float) -> None:
        for out in self._pop(self._outbound, t):
            assert isinstance(out, ControlOutput)
            self._held = out
            self._last_valid = t
            self.counts["received"] += 1

    def _apply_watchdog(self, t: float) -> ControlOutput:
        start = self._last_valid if self._last_valid is not None else self._t0
        silent_for = t - (start if start is not None else t)
        self.watchdog_tripped = silent_for > self.cfg.watchdog_timeout + TIME_EPSILON
        if self._last_valid is None or self.watchdog_tripped:
            return ControlOutput(dict.fromkeys(self._ids, 0.0), self._status)
        commands = {i: self._held.thruster_commands.get(i, 0.0) for i in self._ids}
        return ControlOutput(commands, self._status)

    @staticmethod
    def _release(queue: list[_Delayed], release: float) -> float:
        """A stream (TCP, serial) delays messages but keeps their order: no overtaking."""
        return max(release, queue[-1].release) if queue else release

    def _push(self, queue: list[_Delayed], release: float, item: object) -> None:
        release = self._release(queue, release)
        self._order += 1
        queue.append(_Delayed(release, self._order, item))

    @staticmethod
    def _pop(queue: list[_Delayed], t: float) -> list[object]:
        ready = sorted(d for d in queue if d.release <= t + 1e-12)
        queue[:] = [d for d in queue if d.release > t + 1e-12]
        return [d.item for d in ready]

    def signals(self) -> dict[str, float]:
        """watchdog (1 while tripped), disconnected (1 while dropped), dropped (telegrams that
        never reached the thrusters), the counts above, and a remote peer's counters."""
        lost = self.counts["telegrams_lost"] + self.counts["corrupted"] + self.counts["discarded"]
        values = {
            "watchdog": float(self.watchdog_tripped),
            "disconnected": float(self._dropped),
            "dropped": float(lost),
            "faults": float(sum(self._active(f, self._t_last) for f in self.faults)),
        }
        values.update({k: float(v) for k, v in self.counts.items()})
        if isinstance(self.peer, RemoteControlSystem):
            values.update({k: float(v) for k, v in self.peer.counters.items()})
        return values

    def log_row(self) -> dict[str, float]:
        """signals() as the loop logs them: link.watchdog, link.dropped, ..."""
        columns = self._columns
        row: dict[str, float] = {}
        for k, v in self.signals().items():
            column = columns.get(k)
            if column is None:
                column = columns[k] = f"link.{k}"
            row[column] = v
        return row

    def close(self) -> None:
        self.peer.close()
        if self.udp is not None:
            self.udp.close()


def make_link(config: LinkConfig, cs: ControlSystem | None, rng: np.random.Generator) -> Link:
    """The link `config.kind` names; `cs` is required for inprocess and ignored otherwise
    (a remote control system is the process at the far end: config.control_command or one
    started by the caller, which connects to `link.peer.address`)."""
    udp = NmeaUdpSender(config.udp_targets, config.utc_epoch) if config.udp_targets else None
    if config.kind == "inprocess":
        if cs is None:
            raise ValueError("link kind inprocess needs a control system object")
        peer = WireFormatPeer(cs, config.utc_epoch) if config.wire_formats else InProcessPeer(cs)
        return Link(peer, config, rng, udp)
    return Link(RemoteControlSystem(config), config, rng, udp)
