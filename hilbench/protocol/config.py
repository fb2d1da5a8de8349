"""The `link:` block of a test case: which transport, where, how paced, and its faults.

Plain data with a schema (pydantic); the scenario room embeds LinkConfig and LinkFaultSpec.
Times are simulated seconds unless the field says wall-clock.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, PositiveInt, model_validator

# The names of the test-case language (hilbench.scenario.events.LinkFaultKind).
FaultKind = Literal[
    "latency", "jitter", "packet_loss", "corrupt", "disconnect", "silent", "overrun"
]
FAULT_PARAMETERS: dict[str, tuple[str, ...]] = {
    "latency": ("extra",),
    "jitter": ("std",),
    "packet_loss": ("probability",),
    "corrupt": ("probability",),
    "disconnect": (),
    "silent": (),
    "overrun": ("extra",),
}


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class LinkFaultSpec(_Strict):
    """A fault on the link itself, active in [start, end) (docs/protocol.md, 'Link faults')."""

    kind: FaultKind = Field(
        description="latency: every message delayed by `extra`; jitter: each message delayed "
        "by a further |N(0, std)|; packet_loss: each message dropped with `probability`; "
        "corrupt: one byte of each telegram flipped with `probability` (the CRC rejects it); "
        "disconnect: connection closed, reopened at `end`; silent: the control system's "
        "telegrams never arrive; overrun: the control system's period stretched by `extra` "
        "(an overloaded control computer: it is stepped only once period + extra has passed)"
    )
    start: float = Field(0.0, ge=0, description="s, simulated time the fault begins")
    end: float | None = Field(None, description="s, when it clears; none = until cleared")
    extra: float = Field(0.0, ge=0, le=60, description="s, latency or overrun (those kinds)")
    std: float = Field(0.0, ge=0, le=60, description="s, jitter standard deviation (jitter)")
    probability: float = Field(0.0, ge=0, le=1, description="packet_loss and corrupt")

    @model_validator(mode="after")
    def _parameters(self) -> LinkFaultSpec:
        for name in FAULT_PARAMETERS[self.kind]:
            if getattr(self, name) <= 0:
                raise ValueError(f"a {self.kind} fault needs a positive '{name}'")
        unused = [n for n in ("extra", "std", "probability") if getattr(self, n) and
                  n not in FAULT_PARAMETERS[self.kind]]  # fmt: skip
        if unused:
            raise ValueError(f"a {self.kind} fault takes no {', '.join(unused)}")
        if self.end is not None and self.end <= self.start:
            raise ValueError("'end' must be after 'start'")
        return self


class LinkConfig(_Strict):
    """`link:` in a test case. `kind` is the thesis's switch between SIL and HIL (4.4.2)."""

    kind: Literal["inprocess", "tcp", "serial"] = Field(
        "inprocess", description="inprocess: direct calls; tcp: SIL; serial: HIL (pyserial)"
    )
    wire_formats: bool = Field(
        False,
        description="inprocess only: pass every message through the wire formats, so the "
        "control system gets exactly the numbers a remote one would",
    )
    pacing: Literal["lockstep", "realtime"] = Field(
        "lockstep", description="lockstep: a step waits for its telegram; realtime: wall clock"
    )
    realtime_priority: bool = Field(
        False,
        description="pacing realtime: run the paced loop under the SCHED_FIFO real-time "
        "scheduler (Linux, root or CAP_SYS_NICE; without them the ordinary one, noted in the "
        "event log)",
    )
    host: str = Field("127.0.0.1", description="address the bench listens on")
    port: int = Field(0, ge=0, le=65535, description="operator channel port; 0 = any free")
    data_port: int = Field(0, ge=0, le=65535, description="TCP data link port; 0 = any free")
    udp_targets: list[str] = Field(
        default_factory=list, description="HOST:PORT receivers of the raw NMEA streams"
    )
    serial_device: str | None = Field(
        None,
        description="bench side serial port, kind serial; 'pty' makes a pseudo-terminal pair "
        "and gives its other end to control_command as '{serial}' (HIL without hardware)",
    )
    baud: PositiveInt = Field(115200, description="serial line speed, 8N1")
    control_command: list[str] | None = Field(
        None,
        description="argv the bench starts as the control system, '{host}', '{port}' and "
        "'{serial}' replaced, e.g. [hilbench, control, --connect, '{host}:{port}', --system, "
        "m:C, --serial, '{serial}']",
    )
    utc_epoch: float = Field(
        0.0,
        ge=0,
        description="s since 1970-01-01T00:00:00Z at simulated t = 0 (the sensor suite's "
        "utc_epoch): the NMEA sentences carry this date and time plus utc_seconds",
    )
    watchdog_timeout: PositiveFloat = Field(
        1.0, description="s simulated without a valid telegram before the thrusters stop"
    )
    step_timeout: PositiveFloat = Field(2.0, description="s wall-clock a lockstep step waits")
    silent_timeout: PositiveFloat = Field(
        10.0, description="s wall-clock without any valid telegram before a LinkError"
    )
    connect_timeout: PositiveFloat = Field(
        10.0,
        description="s wall-clock to connect, say hello and answer reset; for a process the "
        "bench starts, counted from its connection",
    )
    start_timeout: PositiveFloat = Field(
        120.0,
        description="s wall-clock a control process the bench starts (control_command) has "
        "to connect while it runs (imports and compilation are slow under load); one that "
        "exits first is reported at once",
    )
    write_timeout: PositiveFloat = Field(5.0, description="s wall-clock a send may block")
    max_frames_per_step: PositiveInt = Field(64, description="more in one step is a flood")
    max_bad_telegrams: PositiveInt = Field(8, description="malformed telegrams in a row = garbage")
    simulation_period: PositiveFloat = Field(0.150, description="s, real-time simulation loop")
    communication_period: PositiveFloat = Field(0.010, description="s, real-time comm loop")
    faults: list[LinkFaultSpec] = Field(default_factory=list)

    @model_validator(mode="after")
    def _consistent(self) -> LinkConfig:
        if self.wire_formats and self.kind != "inprocess":
            raise ValueError("wire_formats applies to link kind inprocess (the wire has them)")
        if self.kind == "serial" and not self.serial_device:
            raise ValueError("link kind serial needs 'serial_device'")
        for target in self.udp_targets:
            host, sep, port = target.rpartition(":")
            if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
                raise ValueError(f"udp target {target!r} is not HOST:PORT")
        ratio = self.simulation_period / self.communication_period
        if abs(ratio - round(ratio)) > 1e-9:
            raise ValueError("simulation_period must be a whole multiple of communication_period")
        return self
