"""A control system delivered as an FMI 2.0 co-simulation FMU (`control: {fmu: ...}`).

Every control period the bench sets the FMU's inputs from the measurements that arrived and
the operator's commands (hilbench.fmi.variables names them), calls doStep(t, control_period)
and reads its outputs as this period's thruster commands, estimates and alarms: the outputs
of the step from t are applied at t, as every system's answer is (the contract's zero
computing time). The FMU is stepped through fmpy, in the bench's process (`process: bench`)
or in a worker process of its own (`process: own`, the default), so that a native FMU that
crashes ends its item as an ERROR and not the bench.
"""

from __future__ import annotations

import ctypes
import hashlib
import math
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
    ControlSystemError,
)
from hilbench.fmi.variables import (
    ESTIMATES,
    MAX_VARIABLES,
    MODES,
    SENSOR_FIELDS,
    Binding,
    FmuVariable,
    bind,
    convert,
)

Values = dict[str, list[Any]]  # type -> values, in the order of the stepper's references


class FmuError(Exception):
    """The FMU file cannot be used (not found, not an FMU, no co-simulation): the user's."""


def read_variables(path: Path) -> tuple[list[FmuVariable], dict[str, Any]]:
    """The FMU's scalar variables and what it says of itself, from its modelDescription.xml."""
    from fmpy import read_model_description

    try:
        md = read_model_description(str(path), validate=False)
    except Exception as exc:  # fmpy raises what zipfile and lxml raise
        raise FmuError(f"{path}: not a readable FMU ({type(exc).__name__}: {exc})") from None
    if md.fmiVersion != "2.0":
        raise FmuError(f"{path}: FMI {md.fmiVersion}; the bench steps FMI 2.0 FMUs")
    if md.coSimulation is None:
        raise FmuError(f"{path}: not a co-simulation FMU (model exchange only)")
    if len(md.modelVariables) > MAX_VARIABLES:
        raise FmuError(f"{path}: {len(md.modelVariables)} variables, more than {MAX_VARIABLES}")
    variables = [
        FmuVariable(
            name=v.name,
            value_reference=int(v.valueReference),
            type=v.type,
            causality=v.causality,
            variability=v.variability or "continuous",
            start=v.start,
        )
        for v in md.modelVariables
    ]
    about = {
        "name": md.modelName,
        "guid": md.guid,
        "version": md.version or "",
        "generation_tool": md.generationTool or "",
        "model_identifier": md.coSimulation.modelIdentifier,
    }
    return variables, about


LOG_TAIL, LOG_CHARS = 8, 500  # the FMU's last messages kept, each cut to this length
FMI2_WARNING = 1  # fmi2Status: OK 0, Warning 1, Discard 2, Error 3, Fatal 4, Pending 5


class Stepper(Protocol):
    """Steps one FMU instance; references and values grouped by type (Real, Integer,
    Boolean), in the order given at start."""

    def start(
        self,
        inputs: dict[str, list[int]],
        outputs: dict[str, list[int]],
        parameters: list[tuple[str, int, Any]],
        t0: float,
    ) -> Values: ...  # fmt: skip  (the outputs after initialization)

    def step(self, t: float, h: float, values: Values) -> Values: ...

    def set(self, type_: str, vr: int, value: Any) -> None: ...

    def close(self) -> None: ...


@dataclass
class _Sensor:
    """What the bench holds of one sensor between its messages."""

    name: str
    kind: str
    values: dict[str, Any]
    t: float = math.nan  # measurement time of the latest message
    valid: bool = False
    new: bool = False


class BenchView:
    """What the bench gives a control system, as values of bench names (hilbench.fmi.
    variables): each sensor's latest message held, the operator's mode and setpoint. The
    controller FMU's inputs and the vessel FMU's outputs are both read from one of these,
    so that the two forms see the same numbers."""

    def __init__(self, config: ControlConfig) -> None:
        self.sensors = {
            s.name: _Sensor(s.name, s.kind, dict.fromkeys(SENSOR_FIELDS.get(s.kind, {}), math.nan))
            for s in config.sensors
        }
        self.mode = 0
        self.failed = {t.id: False for t in config.thrusters}
        self.setpoint = dict.fromkeys(("north", "east", "depth", "heading"), math.nan)

    def take(self, inp: ControlInput) -> list[tuple[str, dict[str, Any]]]:
        """The period's messages and commands taken in; the commands it does not hold
        (parameter changes) returned for the caller."""
        for held in self.sensors.values():
            held.new = False
        for m in inp.measurements:
            s = self.sensors.get(m.sensor)
            if s is None:
                continue
            fields = SENSOR_FIELDS.get(s.kind, {})
            s.values = {f: getattr(m, attr) for f, attr in fields.items()}
            s.t, s.valid, s.new = m.t, bool(m.valid), True
        rest = []
        for command in inp.commands:
            kind, payload = command.kind, command.payload
            if kind == "mode" and payload.get("mode") in MODES:
                self.mode = MODES.index(payload["mode"])
            elif kind == "setpoint":
                for key in self.setpoint:
                    if key in payload:
                        self.setpoint[key] = float(payload[key])
            elif kind == "thruster_failed" and payload.get("id") in self.failed:
                self.failed[payload["id"]] = bool(payload.get("failed", True))
            else:
                rest.append((kind, payload))
        return rest

    def value(self, name: str, t: float) -> Any:
        """The value of a bench input name (bench_inputs) at time t."""
        head, _, rest = name.partition(".")
        if head == "sensor":
            sensor, _, field = rest.partition(".")
            s = self.sensors[sensor]
            if field == "valid":
                return s.valid
            if field == "new":
                return s.new
            if field == "age":
                return t - s.t
            return s.values[field]
        if name == "cmd.mode":
            return self.mode
        if name.startswith("cmd.setpoint."):
            return self.setpoint[name.removeprefix("cmd.setpoint.")]
        return self.failed[name.removeprefix("cmd.thruster.").removesuffix(".failed")]


class FmuControlSystem:
    """The ControlSystem contract met by an FMU behind a Stepper (fmpy, or a worker)."""

    def __init__(
        self,
        variables: Sequence[FmuVariable],
        stepper: Callable[[], Stepper],
        mapping: dict[str, str] | None = None,
        parameters: dict[str, Any] | None = None,
        timing: str = "immediate",
    ) -> None:
        self.variables = list(variables)
        self._cosim = timing == "cosim"
        self.mapping = dict(mapping or {})
        self.parameters = dict(parameters or {})
        self._new_stepper = stepper
        self._stepper: Stepper | None = None

    def binding(self, config: ControlConfig) -> Binding:
        return bind(self.variables, config, self.mapping, self.parameters)

    def reset(self, config: ControlConfig) -> None:
        self.close()
        b = self.binding(config)
        if b.problems:  # hilbench validate reports these at their lines before a run
            raise ControlSystemError("FMU mapping: " + "; ".join(m for _, m in b.problems))
        self._b, self._h = b, config.control_period
        self._view = BenchView(config)
        self._in = _grouped(c.variable for c in b.inputs)
        self._out = _grouped(c.variable for c in b.outputs)
        self._in_order = {t: [c for c in b.inputs if c.variable.type == t] for t in self._in}
        self._out_order = {t: [c for c in b.outputs if c.variable.type == t] for t in self._out}
        params = [(v.type, v.value_reference, value) for v, value in b.parameters]
        self._stepper = self._new_stepper()
        self._held = self._stepper.start(self._in, self._out, params, 0.0)

    def step(self, inp: ControlInput) -> ControlOutput:
        assert self._stepper is not None, "reset() first"
        view = self._view
        for kind, payload in view.take(inp):
            if kind == "parameter" and payload.get("name") in self._b.tunable:
                v = self._b.tunable[payload["name"]]
                value = convert(payload.get("value"), v.type)
                if value is not None:
                    self._stepper.set(v.type, v.value_reference, value)
        values = {
            t: [convert(view.value(c.bench, inp.t), t) for c in conns]
            for t, conns in self._in_order.items()
        }
        out = self._stepper.step(inp.t, self._h, values)
        if self._cosim:  # applied a period later, as a co-simulation's connections do
            out, self._held = self._held, out
        return self._output(out)

    def _output(self, out: Values) -> ControlOutput:
        commands: dict[str, float] = {}
        status = ControlStatus(mode=MODES[self._view.mode])
        estimate = [math.nan] * 12
        for t, conns in self._out_order.items():
            for c, value in zip(conns, out[t], strict=True):
                bench = c.bench
                if bench.startswith("cmd.thruster."):
                    commands[bench.removeprefix("cmd.thruster.")] = float(value)
                elif bench.startswith("cs.estimate."):
                    estimate[ESTIMATES.index(bench.removeprefix("cs.estimate."))] = float(value)
                elif bench.startswith("cs.alarm."):
                    status.alarms[bench.removeprefix("cs.alarm.")] = bool(value)
                elif bench.startswith("cs.signal."):
                    status.signals[bench.removeprefix("cs.signal.")] = float(value)
                elif bench == "cs.mode":
                    code = int(value)
                    status.mode = MODES[code] if 0 <= code < len(MODES) else f"mode {code}"
        status.eta_hat, status.nu_hat = _array(estimate[:6]), _array(estimate[6:])
        return ControlOutput(commands, status)

    def close(self) -> None:
        if self._stepper is not None:
            stepper, self._stepper = self._stepper, None
            stepper.close()


def _array(values: list[float]) -> Any:
    import numpy as np

    return np.array(values, dtype=float)


def _grouped(variables: Any) -> dict[str, list[int]]:
    grouped: dict[str, list[int]] = {}
    for v in variables:
        grouped.setdefault(v.type, []).append(v.value_reference)
    return grouped


# --- steppers ------------------------------------------------------------------------------


class FmpyStepper:
    """The FMU in this process, through fmpy's FMU2Slave."""

    def __init__(self, path: Path, instance_name: str = "control") -> None:
        self.path, self.instance_name = path, instance_name
        self._fmu: Any = None
        self._dir: str | None = None
        # the FMU's last log messages (fmi2CallbackLogger): an fmi2Error or fmi2Fatal says
        # only its status, the FMU says why (a pythonfmu slave logs its Python exception)
        self.log: deque[str] = deque(maxlen=LOG_TAIL)
        self._callbacks: Any = None

    def _logging_callbacks(self) -> Any:
        from fmpy import calloc, free
        from fmpy.fmi2 import (
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
        )

        def logger(env: Any, instance: Any, status: int, category: Any, message: Any) -> None:
            text = (message or b"").decode("utf-8", errors="replace").strip()
            if text and status >= FMI2_WARNING:
                self.log.append(text[:LOG_CHARS])

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        try:  # fmpy's C proxy formats the message's printf arguments
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(ctypes.byref(callbacks))
        except Exception:  # without it the format string is kept as it is
            pass
        return callbacks

    def start(
        self, inputs: dict[str, list[int]], outputs: dict[str, list[int]],
        parameters: list[tuple[str, int, Any]], t0: float,
    ) -> Values:  # fmt: skip
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        md = read_model_description(str(self.path), validate=False)
        self._dir = extract(str(self.path))
        self._fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=self._dir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=self.instance_name,
        )
        self._ins, self._outs = inputs, outputs
        self._callbacks = self._logging_callbacks()  # held: the FMU calls it until freed
        self._fmu.instantiate(callbacks=self._callbacks, loggingOn=True)
        self._fmu.setupExperiment(startTime=t0)
        self._fmu.enterInitializationMode()
        for type_, vr, value in parameters:
            self.set(type_, vr, value)
        self._fmu.exitInitializationMode()
        return self._get()

    def _get(self) -> Values:
        fmu = self._fmu
        return {type_: list(getattr(fmu, f"get{type_}")(vrs)) for type_, vrs in self._outs.items()}

    def set(self, type_: str, vr: int, value: Any) -> None:
        getattr(self._fmu, f"set{type_}")([vr], [value])

    def step(self, t: float, h: float, values: Values) -> Values:
        fmu = self._fmu
        for type_, vrs in self._ins.items():
            getattr(fmu, f"set{type_}")(vrs, values[type_])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        return self._get()

    def close(self) -> None:
        import shutil

        if self._fmu is not None:
            fmu, self._fmu = self._fmu, None
            try:
                fmu.terminate()
            finally:
                fmu.freeInstance()
        if self._dir is not None:
            shutil.rmtree(self._dir, ignore_errors=True)
            self._dir = None


def failure_text(what: str, exc: Exception, log: Iterable[str] = ()) -> str:
    """`control system FMU doStep failed: FMICallException: ...; the FMU logged: ...`."""
    text = f"control system FMU {what} failed: {type(exc).__name__}: {exc}"
    said = " | ".join(log)
    return f"{text.rstrip('.')}; the FMU logged: {said}" if said else text


class FmpyCallError(ControlSystemError):
    """An FMI call returned an error status: the system's ERROR."""


class CheckedStepper:
    """A stepper whose failures are the system's: fmpy's FMICallException (fmi2Error or
    fmi2Fatal) becomes a ControlSystemError naming the call."""

    def __init__(self, inner: Stepper) -> None:
        self.inner = inner

    def _call(self, what: str, fn: Callable[..., Any], *args: Any) -> Any:
        try:
            return fn(*args)
        except ControlSystemError:
            raise
        except Exception as exc:
            log = getattr(self.inner, "log", ())
            raise FmpyCallError(failure_text(what, exc, log)) from exc

    def start(self, *args: Any) -> Values:
        return self._call("instantiation", self.inner.start, *args)  # type: ignore[no-any-return]

    def step(self, t: float, h: float, values: Values) -> Values:
        return self._call("doStep", self.inner.step, t, h, values)  # type: ignore[no-any-return]

    def set(self, type_: str, vr: int, value: Any) -> None:
        self._call("set", self.inner.set, type_, vr, value)

    def close(self) -> None:
        self._call("terminate", self.inner.close)


def fmu_control_system(
    path: Path, mapping: dict[str, str], parameters: dict[str, Any], process: str,
    timing: str = "immediate",
) -> tuple[FmuControlSystem, dict[str, Any]]:  # fmt: skip
    """The FMU at path as a control system, and its identity for the record."""
    variables, about = read_variables(path)

    def stepper() -> Stepper:
        if process == "own":
            from hilbench.fmi.worker import WorkerStepper

            return WorkerStepper(path)
        return CheckedStepper(FmpyStepper(path))

    digest = hashlib.sha256()
    with path.open("rb") as f:  # the FMU as it ran, for the record
        for chunk in iter(lambda: f.read(1 << 20), b""):
            digest.update(chunk)
    identity = {
        "name": f"FMU {path.name}",
        "kind": "fmu",
        "version": str(about["version"]),
        "fmu": {
            **about,
            "path": str(path),
            "sha256": digest.hexdigest(),
            "process": process,
            "timing": timing,
        },
        "parameters": dict(parameters),
    }
    return FmuControlSystem(variables, stepper, mapping, parameters, timing), identity


class SlaveStepper:
    """A pythonfmu Fmi2Slave instance stepped directly, through the same calls its FMU's
    native wrapper makes, without FMI in between: the same controller in-process (for
    debugging a pythonfmu controller, and as the oracle of the FMU-driven run's log)."""

    def __init__(self, make_slave: Callable[[], Any]) -> None:
        self._make = make_slave
        self._slave: Any = None

    def start(
        self, inputs: dict[str, list[int]], outputs: dict[str, list[int]],
        parameters: list[tuple[str, int, Any]], t0: float,
    ) -> Values:  # fmt: skip
        self._slave = self._make()
        self._ins, self._outs = inputs, outputs
        self._slave.setup_experiment(t0, None, None)
        self._slave.enter_initialization_mode()
        for type_, vr, value in parameters:
            self.set(type_, vr, value)
        self._slave.exit_initialization_mode()
        return self._get()

    def _get(self) -> Values:
        slave = self._slave
        return {
            t_: list(getattr(slave, f"get_{t_.lower()}")(vrs)) for t_, vrs in self._outs.items()
        }

    def set(self, type_: str, vr: int, value: Any) -> None:
        getattr(self._slave, f"set_{type_.lower()}")([vr], [value])

    def step(self, t: float, h: float, values: Values) -> Values:
        slave = self._slave
        for type_, vrs in self._ins.items():
            getattr(slave, f"set_{type_.lower()}")(vrs, values[type_])
        slave.do_step(t, h)
        return {
            t_: list(getattr(slave, f"get_{t_.lower()}")(vrs)) for t_, vrs in self._outs.items()
        }

    def close(self) -> None:
        if self._slave is not None:
            self._slave.terminate()
            self._slave = None


def slave_variables(slave: Any) -> list[FmuVariable]:
    """A pythonfmu slave's variables, as its modelDescription.xml lists them."""
    out = []
    for v in slave.vars.values():
        variability = getattr(v.variability, "name", None) or "continuous"
        out.append(
            FmuVariable(
                name=v.name,
                value_reference=v.value_reference,
                type=type(v).__name__,
                causality=getattr(v.causality, "name", None) or "local",
                variability=variability,
                start=getattr(v, "start", None),
            )
        )
    return out
