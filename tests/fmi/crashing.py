"""An FMU that dies at t = 1 s as a native FMU might (abort: SIGABRT), for the FMI tests:
the bench must end the item as an ERROR and live on. Its input `x_meas` follows no
convention (the validation test leaves it unconnected)."""

from __future__ import annotations

import os

from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class Crashing(Fmi2Slave):
    def __init__(self, **kwargs: object) -> None:
        super().__init__(**kwargs)
        self.x_meas = 0.0
        self.thrust = 0.0
        self.register_variable(Real("x_meas", causality=Fmi2Causality.input))
        self.register_variable(
            Real("thrust", causality=Fmi2Causality.output, getter=lambda: self.thrust),
            nested=False,
        )

    def do_step(self, current_time: float, step_size: float) -> bool:
        if current_time >= 1.0:
            print("Crashing: giving up at t =", current_time, flush=True)  # its last words
            os.abort()
        return True
