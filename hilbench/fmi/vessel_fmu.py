"""The hilbench vessel as an FMI 2.0 co-simulation slave (pythonfmu): `hilbench fmu export`
packages this file with a test case (resources/case.yaml and its fixtures) and, beside it,
the hilbench that exported it.

Inside, the bench runs the case as it always does (plant, thrusters, environment, sensors
and their faults, the case's operator commands), with the FMU's inputs in the place of the
control system: at each control period the bench's loop hands over the measurements that
arrived, and the thruster commands on the FMU's inputs go back as that period's commands.
The loop runs in a thread of its own and hands over at each control period, so that it
is the bench's own loop, step for step, that an OSP co-simulation or fmpy steps.

Inputs:  cmd.thruster.<id> (command in [-1, 1]); fault.<sensor>.<kind> (Boolean: freeze,
         dropout, invalid_flag while true); fault.thruster.<id>.loss (Boolean)
Parameters: seed; initial.north/east/depth (m), initial.heading (rad);
         env.current.speed (m/s), env.current.direction (rad, toward which it flows)
Outputs: sensor.<name>.<field>, .valid, .new, .age (as a controller FMU's inputs);
         cmd.mode, cmd.setpoint.<key> (the case's operator commands);
         truth.<north|east|down|roll|pitch|yaw|u|v|w|p|q|r>; thruster.<id>.thrust (N)
"""

from __future__ import annotations

import json
import queue
import sys
import threading
from pathlib import Path
from typing import Any

from pythonfmu import (
    Boolean,
    DefaultExperiment,
    Fmi2Causality,
    Fmi2Slave,
    Fmi2Variability,
    Integer,
    Real,
)
from pythonfmu.enums import Fmi2Status

SPEC = "vessel.json"  # the variables, written by hilbench.fmi.export
TRUTH = ("north", "east", "down", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r")
_STOP = object()
SWITCH_INTERVAL = 2e-4  # s, while the loop runs (see exit_initialization_mode)
_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean}
_CAUSALITY = {
    "input": Fmi2Causality.input,
    "output": Fmi2Causality.output,
    "parameter": Fmi2Causality.parameter,
}


class HilbenchVessel(Fmi2Slave):
    author = "hilbench"
    description = "hilbench vessel, propulsion, environment and sensors (hilbench fmu export)"

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.folder = Path(str(self.resources))
        self.spec = json.loads((self.folder / SPEC).read_text())
        # tools that read the default experiment step at the control period
        self.default_experiment = DefaultExperiment(start_time=0.0, step_size=self.spec["period"])
        self.v: dict[str, Any] = {}
        for var in self.spec["variables"]:
            name = var["name"]
            self.v[name] = var["start"]
            extra = {}
            if var["causality"] == "parameter":
                extra["variability"] = Fmi2Variability.fixed
            elif var["type"] != "Real":  # FMI 2.0: only a Real may be continuous
                extra["variability"] = Fmi2Variability.discrete
            self.register_variable(
                _TYPES[var["type"]](
                    name,
                    causality=_CAUSALITY[var["causality"]],
                    description=var.get("description"),
                    getter=lambda n=name: self.v[n],
                    setter=lambda value, n=name: self.v.__setitem__(n, value),
                    **extra,
                ),
                nested=False,
            )
        self.stop_time: float | None = None
        self.thread: threading.Thread | None = None
        self.to_loop: queue.Queue[Any] = queue.Queue()
        self.from_loop: queue.Queue[Any] = queue.Queue()
        self.failure = ""

    # -- FMI ------------------------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time: float | None, tolerance: Any) -> None:
        self.stop_time = stop_time

    def exit_initialization_mode(self) -> None:
        from hilbench.fmi.export import vessel_simulation

        self.sim, self.bridge = vessel_simulation(
            self.folder / "case.yaml", self.v, self.spec, self.stop_time
        )
        self.bridge.connect(self.to_loop, self.from_loop)
        self.thread = threading.Thread(target=self._run, name="hilbench-vessel", daemon=True)
        # the loop hands over to the FMU's caller every control period: with Python's 5 ms
        # default switch interval, a co-simulation stepping other Python FMUs in threads of
        # its own waits up to that long at each handover (measured: 6 ms a period against
        # 2 ms at 0.2 ms); restored at terminate
        self.switch_interval = sys.getswitchinterval()
        sys.setswitchinterval(min(self.switch_interval, SWITCH_INTERVAL))
        self.thread.start()
        self._receive()  # the outputs at the start time (the first control period's)

    def do_step(self, current_time: float, step_size: float) -> bool:
        period = self.bridge.period
        n = round(step_size / period)
        if n < 1 or abs(n * period - step_size) > 1e-9 * max(1.0, step_size):
            self.log(f"step size {step_size} s is not a multiple of the control period "
                     f"{period} s", status=Fmi2Status.error)  # fmt: skip
            return False
        for _ in range(n):
            self.to_loop.put(dict(self.v))
            if not self._receive():
                self.log(self.failure or "the vessel's run has ended", status=Fmi2Status.error)
                return False
        return True

    def terminate(self) -> None:
        if self.thread is not None and self.thread.is_alive():
            self.to_loop.put(_STOP)
            self.thread.join(timeout=10.0)
        if self.thread is not None:
            sys.setswitchinterval(self.switch_interval)
            self.thread = None

    # -- the bench's loop ------------------------------------------------------------------
    def _run(self) -> None:
        try:
            result = self.sim.run()
            if result.error is not None and not self.bridge.stopped:
                self.failure = str(result.error)
        except Exception as exc:  # the bench's own failure, reported through the FMU's log
            self.failure = f"{type(exc).__name__}: {exc}"
        self.from_loop.put(_STOP)

    def _receive(self) -> bool:
        outputs = self.from_loop.get()
        if outputs is _STOP:
            return False
        self.v.update(outputs)
        return True
