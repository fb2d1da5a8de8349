"""The mapping between a controller FMU's variables and what the bench gives and takes.

A control system receives sensor messages and operator commands and returns thruster
commands, estimates and alarms (hilbench.control.contract). An FMU has scalar variables. The
bench names each thing it gives or takes with a *bench name*, spelled as the log column it
appears in (ARCHITECTURE.md), and an FMU variable is connected to a bench name either by
having that name itself (the convention) or by `control.variables` in the test case
(`{fmu variable: bench name}`). docs/fmi.md has the table.

FMU inputs (what the bench gives, held between messages):

    sensor.<name>.<field>   the latest message's field (table SENSOR_FIELDS, SI units, rad)
    sensor.<name>.valid     its validity flag (False before the first message)
    sensor.<name>.new       True in the period a message arrived
    sensor.<name>.age       s from its measurement time to now (NaN before the first)
    cmd.mode                operator mode: 0 idle, 1 dp, 2 path, 3 manual (MODES)
    cmd.setpoint.<key>      north, east, depth (m), heading (rad); NaN until commanded
    cmd.thruster.<id>.failed  True once the operator declares the thruster failed

FMU outputs (what the bench takes):

    cmd.thruster.<id>       thruster command in [-1, 1]
    cs.estimate.<x>         x of north, east, down, roll, pitch, yaw, u, v, w, p, q, r
    cs.alarm.<name>         alarm active (Boolean; a number is active when not 0)
    cs.signal.<name>        a free signal, logged
    cs.mode                 the mode the system is in (an Integer of MODES)

An FMU output no rule names is logged as `cs.signal.<its name>`; an FMU input no rule names
is a problem (the bench would leave it at its start value without saying so).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from hilbench.control.contract import ControlConfig

MODES = ("idle", "dp", "path", "manual")  # cmd.mode and cs.mode: the index is the code
ESTIMATES = ("north", "east", "down", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r")
SETPOINTS = ("north", "east", "depth", "heading")
COMMON_FIELDS = ("valid", "new", "age")
# per sensor kind: bench field -> the measurement message's attribute (sensors/messages.py)
SENSOR_FIELDS: dict[str, dict[str, str]] = {
    "hipap": {"north": "north", "east": "east", "depth": "depth", "accuracy": "expected_accuracy"},
    "gps": {
        "north": "north",
        "east": "east",
        "heading": "heading",
        "latitude": "latitude",
        "longitude": "longitude",
        "fix_quality": "fix_quality",
        "satellites": "satellites",
        "hdop": "hdop",
    },
    "pressure": {"depth": "depth", "pressure": "pressure"},
    "imu": {
        "heading": "heading",
        "roll": "roll",
        "pitch": "pitch",
        "p": "p",
        "q": "q",
        "r": "r",
    },
    "dvl": {
        "u": "u_b",
        "v": "v_b",
        "w": "w_b",
        "u_water": "u_w",
        "v_water": "v_w",
        "w_water": "w_w",
        "bottom_lock": "bottom_lock",
        "altitude": "altitude",
    },
}
TYPES = ("Real", "Integer", "Boolean")
MAX_VARIABLES = 100_000  # of one FMU: a bound on what a modelDescription.xml may make us hold


@dataclass(frozen=True)
class FmuVariable:
    """One scalar variable of an FMU (from its modelDescription.xml)."""

    name: str
    value_reference: int
    type: str  # "Real" | "Integer" | "Boolean" | "String" | "Enumeration"
    causality: str  # "input" | "output" | "parameter" | "local" | ...
    variability: str = "continuous"  # "tunable" parameters may change during a run
    start: Any = None


@dataclass(frozen=True)
class Connection:
    """An FMU variable and the bench name it is connected to."""

    variable: FmuVariable
    bench: str


@dataclass
class Binding:
    """The connections of one FMU in one test case, checked; `problems` as (loc, message)
    with loc a path in the test case (reported at its line)."""

    inputs: list[Connection] = field(default_factory=list)
    outputs: list[Connection] = field(default_factory=list)
    parameters: list[tuple[FmuVariable, Any]] = field(default_factory=list)
    tunable: dict[str, FmuVariable] = field(default_factory=dict)
    problems: list[tuple[tuple[str | int, ...], str]] = field(default_factory=list)


def bench_inputs(config: ControlConfig) -> set[str]:
    """Every bench name an FMU input may be connected to, for this vessel and sensor pack."""
    names = {"cmd.mode", *(f"cmd.setpoint.{k}" for k in SETPOINTS)}
    names |= {f"cmd.thruster.{t.id}.failed" for t in config.thrusters}
    for s in config.sensors:
        fields = (*COMMON_FIELDS, *SENSOR_FIELDS.get(s.kind, {}))
        names |= {f"sensor.{s.name}.{f}" for f in fields}
    return names


def output_known(name: str, config: ControlConfig) -> bool:
    """Whether `name` is a bench name an FMU output may be connected to."""
    if name.startswith("cmd.thruster."):
        return name.removeprefix("cmd.thruster.") in {t.id for t in config.thrusters}
    if name.startswith("cs.estimate."):
        return name.removeprefix("cs.estimate.") in ESTIMATES
    if name.startswith(("cs.alarm.", "cs.signal.")):
        return len(name.split(".", 2)[2]) > 0
    return name == "cs.mode"


def _convention_output(name: str) -> bool:
    return name == "cs.mode" or name.startswith(
        ("cmd.thruster.", "cs.estimate.", "cs.alarm.", "cs.signal.")
    )


def _suggest(name: str, known: Iterable[str]) -> str:
    import difflib

    close = difflib.get_close_matches(name, sorted(known), n=3)
    return f"; did you mean {', '.join(map(repr, close))}?" if close else ""


def bind(
    variables: Iterable[FmuVariable],
    config: ControlConfig,
    mapping: Mapping[str, str],
    parameters: Mapping[str, Any],
) -> Binding:
    """Connect the FMU's variables to the bench by convention and by `mapping` (the case's
    `control.variables`), and its parameters to `parameters`; every mismatch a problem."""
    by_name = {v.name: v for v in variables}
    b = Binding()
    inputs, mapped = bench_inputs(config), set(mapping)
    fmu_loc: tuple[str | int, ...] = ("control", "fmu")
    for fmu_name, bench in mapping.items():
        loc: tuple[str | int, ...] = ("control", "variables", fmu_name)
        v = by_name.get(fmu_name)
        if v is None:
            b.problems.append(
                (loc, f"the FMU has no variable {fmu_name!r}{_suggest(fmu_name, by_name)}")
            )
            continue
        if v.causality == "input":
            if bench not in inputs:
                b.problems.append((loc, f"FMU input {fmu_name!r}: {bench!r} is nothing the bench "
                                   f"gives{_suggest(bench, inputs)} (docs/fmi.md)"))  # fmt: skip
            else:
                b.inputs.append(Connection(v, bench))
        elif v.causality == "output":
            if not output_known(bench, config):
                b.problems.append((loc, f"FMU output {fmu_name!r}: {bench!r} is nothing the bench "
                                   "takes (cmd.thruster.<id>, cs.estimate.<x>, cs.alarm.<name>, "
                                   "cs.signal.<name>, cs.mode)"))  # fmt: skip
            else:
                b.outputs.append(Connection(v, bench))
        else:
            b.problems.append((loc, f"FMU variable {fmu_name!r} is a {v.causality}, not an input "
                               "or output (set a parameter under control.parameters)"))  # fmt: skip
    for v in by_name.values():
        if v.name in mapped or v.causality not in ("input", "output"):
            continue
        if v.type not in TYPES:
            b.problems.append((fmu_loc, f"FMU {v.causality} {v.name!r} is of type {v.type}; the "
                               "bench connects Real, Integer and Boolean"))  # fmt: skip
        elif v.causality == "input":
            if v.name in inputs:
                b.inputs.append(Connection(v, v.name))
            else:
                hint = _suggest(v.name, inputs)
                b.problems.append((fmu_loc, f"FMU input {v.name!r} is connected to nothing: name "
                                   "it after what the bench gives (sensor.<name>.<field>, cmd.*) "
                                   f"or map it under control.variables{hint}"))  # fmt: skip
        elif _convention_output(v.name):
            if output_known(v.name, config):
                b.outputs.append(Connection(v, v.name))
            else:
                ids = ", ".join(t.id for t in config.thrusters)
                b.problems.append((fmu_loc, f"FMU output {v.name!r} is nothing the bench takes "
                                   f"(the vessel's thrusters are {ids}; estimates "
                                   f"{', '.join(ESTIMATES)})"))  # fmt: skip
        else:
            b.outputs.append(Connection(v, f"cs.signal.{v.name}"))
    if not any(c.bench.startswith("cmd.thruster.") for c in b.outputs):
        b.problems.append((fmu_loc, "the FMU commands no thruster: it has no output connected "
                           "to cmd.thruster.<id>"))  # fmt: skip
    for name, value in parameters.items():
        loc = ("control", "parameters", name)
        v = by_name.get(name)
        params = [n for n, x in by_name.items() if x.causality == "parameter"]
        if v is None:
            hint = _suggest(name, params)
            b.problems.append((loc, f"the FMU has no parameter {name!r}{hint}"))
            continue
        if v.causality != "parameter":
            message = f"FMU variable {name!r} is a {v.causality}, not a parameter"
            b.problems.append((loc, message + ": it is set by its connection"))
            continue
        converted = convert(value, v.type)
        if converted is None:
            b.problems.append((loc, f"parameter {name!r} is {v.type}; {value!r} is not one"))
            continue
        b.parameters.append((v, converted))
    b.tunable = {
        v.name: v
        for v in by_name.values()
        if v.causality == "parameter" and v.variability == "tunable"
    }
    return b


def convert(value: Any, type_: str) -> float | int | bool | None:
    """value as an FMU variable of type_ takes it, or None if it cannot be one."""
    if hasattr(value, "item") and not isinstance(value, bool | int | float):
        value = value.item()  # numpy's scalars (a DVL's bottom_lock) as Python's
    if type_ == "Boolean":
        if isinstance(value, bool):
            return value
        if isinstance(value, int | float):
            return not (value == 0 or math.isnan(value))  # NaN: nothing to assert
        return None
    if isinstance(value, bool):
        return int(value) if type_ == "Integer" else float(value)
    if type_ == "Integer":
        if isinstance(value, int):
            return value
        if isinstance(value, float) and math.isfinite(value) and value == int(value):
            return int(value)
        if isinstance(value, float) and math.isnan(value):
            return 0
        return None
    if type_ == "Real" and isinstance(value, int | float):
        return float(value)
    return None
