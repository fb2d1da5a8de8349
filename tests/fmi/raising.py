"""An FMU whose Python code raises at t = 1 s (pythonfmu then answers fmi2Fatal), for the
FMI tests: the item's ERROR must carry what the FMU logged, not only the status."""

from __future__ import annotations

from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class Raising(Fmi2Slave):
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
            raise RuntimeError("thruster allocation matrix is singular")
        return True
