"""An in-process control system behind the wire formats, without the wire.

`link: inprocess` with `wire_formats: true`: every measurement, the configuration, each
telegram and each status pass through the same encoders and decoders as on TCP or serial, so
the control system sees exactly the numbers a remote one would. A lockstep TCP run gives the
same log as this, bit for bit (tests/protocol/test_sil_equivalence.py): what differs from a
plain in-process run is the formats' round-off, not the transport.
"""

from __future__ import annotations

import dataclasses
import json

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlSystem,
    checked_output,
)
from hilbench.protocol.measurement_frames import decode_measurement, encode_measurement
from hilbench.protocol.operator import (
    config_from_json,
    config_to_json,
    status_from_json,
    status_to_json,
)
from hilbench.protocol.telegram import (
    commands_from_telegram,
    decode_telegram,
    telegram_from_commands,
)


class WireFormatPeer:
    def __init__(self, cs: ControlSystem, utc_epoch: float = 0.0) -> None:
        self.cs, self.utc_epoch = cs, utc_epoch
        self.ids: list[str] = []
        self.step_number = 0

    def reset(self, config: ControlConfig) -> None:
        self.ids = [t.id for t in config.thrusters]
        self.step_number = 0
        self.cs.reset(config_from_json(json.loads(json.dumps(config_to_json(config)))))

    def exchange(self, inp: ControlInput) -> ControlOutput | None:
        e = self.utc_epoch
        measurements = tuple(
            decode_measurement(encode_measurement(m, e), e) for m in inp.measurements
        )
        out = checked_output(
            self.cs.step(dataclasses.replace(inp, measurements=measurements)), self.ids
        )
        k = self.step_number % 65536
        self.step_number += 1
        telegram = decode_telegram(telegram_from_commands(k, self.ids, out.thruster_commands))
        status = status_from_json(json.loads(json.dumps(status_to_json(k, out.status))))
        return ControlOutput(commands_from_telegram(telegram, self.ids), status)

    def disconnect(self) -> None:
        """As InProcessPeer: while dropped the Link stops calling."""

    def reconnect(self) -> None:
        """The control system object kept its state."""

    def close(self) -> None:
        """The caller owns the control system object."""
