"""`hilbench fmu export`: the hilbench vessel as an FMI 2.0 co-simulation FMU (pythonfmu).

The FMU holds a test case (resources/case.yaml, its vessel, propulsion and sensor fixtures
beside it, flat), the variable list (resources/vessel.json), its OSP-IS description, and
the hilbench package that exported it; hilbench.fmi.vessel_fmu is its slave. The case's
operator commands (mode, setpoint) stay in it and come out as cmd.* outputs; its faults do
not (`hilbench fmu scenario` makes them a libcosim scenario on the FMU's variables), nor
its control system (that is what the FMU is connected to) or its criteria.
"""

from __future__ import annotations

import json
import math
import shutil
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlSystemError,
)
from hilbench.fmi.control import BenchView
from hilbench.fmi.variables import COMMON_FIELDS, SENSOR_FIELDS, SETPOINTS, convert
from hilbench.sensors.faults import SensorFaultSpec

BRIDGE = "hilbench.fmi.export:VesselBridge"
DEFAULT_STOP = 86_400.0  # s: a run without a stop time (the log keeps only its last row)
SENSOR_FAULT_INPUTS = ("freeze", "dropout", "invalid_flag")  # while the input is true
TRUTH = ("north", "east", "down", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r")
BOOLEAN_FIELDS = {"valid", "new", "bottom_lock"}
INTEGER_FIELDS = {"fix_quality", "satellites"}
UNITS = {  # of the outputs' fields, for the OSP-IS description
    "north": "m", "east": "m", "depth": "m", "down": "m", "altitude": "m", "accuracy": "m",
    "heading": "rad", "roll": "rad", "pitch": "rad", "yaw": "rad", "latitude": "rad",
    "longitude": "rad", "u": "m/s", "v": "m/s", "w": "m/s", "u_water": "m/s", "v_water": "m/s",
    "w_water": "m/s", "p": "rad/s", "q": "rad/s", "r": "rad/s", "age": "s", "pressure": "Pa",
}  # fmt: skip


class ExportError(Exception):
    """What the user asked cannot be exported (a message for the command line)."""


class _Stopped(BaseException):
    pass


# --- inside the FMU --------------------------------------------------------------------------


class VesselBridge:
    """The control system of the case inside the vessel FMU: the FMU's inputs. Each control
    period it puts the period's outputs (the measurements as the bench view holds them, the
    truth, the thrust) to the FMU and takes the FMU's inputs back as its commands."""

    sim: Any = None
    stopped = False

    def connect(self, to_loop: Any, from_loop: Any) -> None:
        self.to_loop, self.from_loop = to_loop, from_loop

    def reset(self, config: ControlConfig) -> None:
        self.view = BenchView(config)
        self.period = config.control_period
        self.ids = [t.id for t in config.thrusters]
        self.sensor_names = [s.name for s in config.sensors]
        self.active: dict[str, str | None] = {}  # fault input -> the handle while active
        self.outputs = sensor_outputs(config)

    def step(self, inp: ControlInput) -> ControlOutput:
        view, sim, t = self.view, self.sim, inp.t
        view.take(inp)
        out: dict[str, Any] = {}
        for name, type_ in self.outputs:
            out[name] = convert(view.value(name, t), type_)
        x = sim.x.tolist()
        for i, name in enumerate(TRUTH):
            out[f"truth.{name}"] = x[i]
        thrust = sim.parts.thrusters.thrust.tolist()
        for i, tid in enumerate(self.ids):
            out[f"thruster.{tid}.thrust"] = thrust[i]
        self.from_loop.put(out)
        values = self.to_loop.get()
        if not isinstance(values, dict):  # terminate(): the loop ends here
            self.stopped = True
            raise _Stopped()
        self._faults(values, t)
        commands = {tid: float(values[f"cmd.thruster.{tid}"]) for tid in self.ids}
        if not all(map(math.isfinite, commands.values())):
            raise ControlSystemError(f"thruster command inputs not finite: {commands}")
        return ControlOutput(commands)

    def _faults(self, values: Mapping[str, Any], t: float) -> None:
        sim = self.sim
        for name in self.sensor_names:
            for kind in SENSOR_FAULT_INPUTS:
                key = f"fault.{name}.{kind}"
                on, handle = bool(values.get(key, False)), self.active.get(key)
                if on and handle is None:
                    fault = SensorFaultSpec.model_validate({"kind": kind})
                    self.active[key] = sim.parts.sensors.inject(name, fault, t)
                elif not on and handle is not None:
                    sim.parts.sensors.clear(name, handle, t)
                    self.active[key] = None
        for tid in self.ids:
            key = f"fault.thruster.{tid}.loss"
            on, was = bool(values.get(key, False)), self.active.get(key)
            if on and was is None:
                sim.parts.thrusters.inject(tid, "loss", {}, t)
                self.active[key] = "loss"
            elif not on and was is not None:
                sim.parts.thrusters.clear(tid, t)
                self.active[key] = None


class _LastRow:
    """The recorder of a run inside the FMU: the last row only (for `when:` triggers); the
    FMU's outputs and the co-simulation's observers are its log."""

    def __init__(self) -> None:
        self.row: dict[str, float] = {}

    def record(self, values: Mapping[str, float], text: Mapping[str, str] | None = None) -> None:
        self.row = dict(values)

    def last(self) -> dict[str, float]:
        return dict(self.row)

    def frame(self) -> Any:
        import pandas as pd

        return pd.DataFrame([self.row])


def vessel_simulation(
    case_file: Path, values: Mapping[str, Any], spec: Mapping[str, Any], stop_time: float | None
) -> tuple[Any, VesselBridge]:
    """The case in the FMU's resources, with the FMU's parameters, ready to run."""
    from hilbench.scenario import load_testcases
    from hilbench.sim.build import build_simulation

    (case,) = load_testcases(case_file)
    initial = case.initial.model_copy(
        update={
            "north": float(values["initial.north"]),
            "east": float(values["initial.east"]),
            "depth": float(values["initial.depth"]),
            "heading": math.degrees(float(values["initial.heading"])),
        }
    )
    update: dict[str, Any] = {"initial": initial, "duration": stop_time or DEFAULT_STOP}

    if "env.current.speed" in values:
        from hilbench.scenario.environment import ConstantCurrent

        speed = float(values["env.current.speed"])
        direction = math.degrees(float(values["env.current.direction"]))
        current = ConstantCurrent(model="constant", speed=speed, direction=direction)
        env = case.environment.model_copy(update={"current": current if speed > 0 else None})
        update["environment"] = env
    case = case.model_copy(update=update)
    built = build_simulation(case, int(values["seed"]))
    sim = built.simulation
    sim.recorder = _LastRow()  # type: ignore[assignment]
    if all(ev.when is None for ev in case.events):
        # no `when:` trigger reads the rows: the FMU's outputs are its log, so the loop
        # builds a row once, at the start, not every period
        from hilbench.sim.loop import Timing

        tm = sim.timing
        once = tm.step * (round(tm.duration / tm.step) + 1)
        sim.timing = Timing(tm.step, tm.control_period, once, tm.duration)
    bridge = sim.parts.control.peer.cs  # type: ignore[attr-defined]
    assert isinstance(bridge, VesselBridge)
    bridge.sim = sim
    bridge.period = sim.timing.control_period
    return sim, bridge


def sensor_outputs(config: ControlConfig) -> list[tuple[str, str]]:
    """(name, FMI type) of the bench-view outputs: every sensor's fields, the commands."""
    out: list[tuple[str, str]] = []
    for s in config.sensors:
        for f in (*COMMON_FIELDS, *SENSOR_FIELDS.get(s.kind, {})):
            kind = (
                "Boolean" if f in BOOLEAN_FIELDS else "Integer" if f in INTEGER_FIELDS else "Real"
            )
            out.append((f"sensor.{s.name}.{f}", kind))
    out.append(("cmd.mode", "Integer"))
    out += [(f"cmd.setpoint.{k}", "Real") for k in SETPOINTS]
    return out


# --- the export ------------------------------------------------------------------------------


@dataclass
class Exported:
    fmu: Path
    osp_description: Path
    dropped_events: list[str]  # the case's events that are not operator commands


def one_case(path: Path) -> Any:
    """The one test item in the file at path (a matrix case: its first item, its seed)."""
    from hilbench.scenario import load_testcases

    if not path.is_file():
        raise ExportError(f"{path}: not a test-case file")
    items = load_testcases(path)
    if not items:
        raise ExportError(f"{path}: holds no test case (a base, named with _?)")
    return items[0]


def _fixture_file(kind: str, ref: str) -> Path:
    from hilbench.project import FixtureError, resolve_fixture

    if Path(ref).is_file():
        return Path(ref).resolve()
    try:
        return resolve_fixture(kind, ref, case_file=None, written_in=None)
    except FixtureError as exc:
        raise ExportError(f"--{kind}: {exc}") from None


def export_vessel(
    out: Path,
    case_file: Path | None = None,
    vessel: str | None = None,
    propulsion: str | None = None,
    sensors: str | None = None,
    seabed_depth: float | None = None,
) -> Exported:
    """Write the vessel FMU at `out` (and `<stem>_OspModelDescription.xml` beside it) for
    a test case, or for a vessel, propulsion and sensor pack (fixture names or files)."""
    try:
        import pythonfmu  # noqa: F401
    except ImportError:
        raise ExportError("the FMI extra is not installed: pip install 'hilbench[fmi]'") from None
    from hilbench.scenario import load_testcases
    from hilbench.sim.build import build_simulation

    dropped: list[str] = []
    if case_file is not None:
        case = one_case(case_file)
        data = case.model_dump(mode="json", exclude_none=True)
        files = build_simulation(_without_control(case), case.seed).setup["fixture_files"]
        events = []
        for i, ev in enumerate(case.events):
            if ev.command is not None:
                events.append(data["events"][i])
            else:
                dropped.append(ev.name or f"events[{i}]")
        data["events"] = events
    else:
        if vessel is None:
            raise ExportError("give --case, or --vessel (with --propulsion, --sensors)")
        vessel_file = _fixture_file("vessel", vessel)
        files = {"vessel": str(vessel_file)}
        doc = yaml.safe_load(vessel_file.read_text())
        base = vessel_file.parent
        for kind, given in (("propulsion", propulsion), ("sensors", sensors)):
            ref = given or doc.get(kind)
            if ref is None:
                raise ExportError(f"the vessel names no {kind}: give --{kind}")
            p = base / ref if given is None and (base / ref).is_file() else None
            files[kind] = str(p or _fixture_file(kind, ref))
        depth = 150.0 if seabed_depth is None else seabed_depth
        data = {"id": f"{vessel_file.stem}-fmu", "environment": {"seabed": {"depth": depth}},
                "initial": {"depth": 0.0}, "duration": 1.0, "seed": 1, "events": []}  # fmt: skip
    for key in ("extends", "criteria", "fmea", "matrix", "link"):
        data.pop(key, None)
    overrides = dict(data.get("vessel", {}).get("overrides", {}))
    overrides.update(propulsion="propulsion.yaml", sensors="sensors.yaml")
    data["vessel"] = {"fixture": "vessel.yaml", "overrides": overrides}
    sensor_overrides = data.get("sensors", {}).get("overrides", {})
    data["sensors"] = {"fixture": "sensors.yaml", "overrides": sensor_overrides}
    data["control"] = {"module": BRIDGE}
    with tempfile.TemporaryDirectory(prefix="hilbench-fmu-") as tmp:
        res = Path(tmp) / "resources"
        res.mkdir()
        shutil.copy(files["vessel"], res / "vessel.yaml")
        shutil.copy(files["propulsion"], res / "propulsion.yaml")
        shutil.copy(files["sensors"], res / "sensors.yaml")
        (res / "case.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
        # the resources are a project of their own: its fixtures beside the case
        (res / "hilbench.toml").write_text(
            '# the vessel FMU\'s case (hilbench fmu export)\nfixtures = ["."]\n'
        )
        (local,) = load_testcases(res / "case.yaml")
        sim = build_simulation(local, local.seed).simulation
        spec: dict[str, Any] = {
            "period": sim.timing.control_period,
            "variables": variables_of(local, sim.parts.control_config),
        }
        (res / "vessel.json").write_text(json.dumps(spec, indent=1))
        from hilbench.fmi.osp import osp_model_description

        description = osp_model_description(spec["variables"], sim.parts.control_config)
        (res / "OspModelDescription.xml").write_text(description)
        package = Path(tmp) / "hilbench"
        from hilbench.project.shipped import shipped_root

        copy_hilbench(Path(__file__).resolve().parents[1], shipped_root(), package)
        from pythonfmu import FmuBuilder

        out.parent.mkdir(parents=True, exist_ok=True)
        project = [*(res / n for n in sorted(p.name for p in res.iterdir())), package]
        built = Path(FmuBuilder.build_FMU(Path(__file__).with_name("vessel_fmu.py"), dest=out,
                                          project_files=project))  # fmt: skip
    osp = out.with_name(f"{out.stem}_OspModelDescription.xml")
    osp.write_text(description)
    return Exported(built, osp, dropped)


def copy_hilbench(here: Path, shipped: Path, package: Path) -> None:
    """This hilbench into package, with its fixtures and test cases as package data (data/).

    From a wheel the data is already inside the package folder (shipped is here/data); from
    a checkout it lies beside it and is added, as a wheel would hold it."""
    shutil.copytree(here, package, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    for folder in ("fixtures", "testcases"):
        target = package / "data" / folder
        if not target.exists():
            shutil.copytree(shipped / folder, target)


def _without_control(case: Any, keep_events: bool = False) -> Any:
    """The case with the vessel FMU's bridge as its control system (to build it, not run)."""
    from hilbench.scenario.setup import ControlSetup, LinkSetup

    update: dict[str, Any] = {"control": ControlSetup(module=BRIDGE), "link": LinkSetup()}
    if not keep_events:
        update["events"] = []
    return case.model_copy(update=update)


def variables_of(case: Any, config: ControlConfig) -> list[dict[str, Any]]:
    """The vessel FMU's variables (vessel.json): name, type, causality, start, description."""
    v: list[dict[str, Any]] = []

    def add(name: str, type_: str, causality: str, start: Any, description: str) -> None:
        v.append({"name": name, "type": type_, "causality": causality, "start": start,
                  "description": description})  # fmt: skip

    for t in config.thrusters:
        add(f"cmd.thruster.{t.id}", "Real", "input", 0.0, "thruster command in [-1, 1]")
    for s in config.sensors:
        for kind in SENSOR_FAULT_INPUTS:
            add(f"fault.{s.name}.{kind}", "Boolean", "input", False, f"{kind} while true")
    for t in config.thrusters:
        add(f"fault.thruster.{t.id}.loss", "Boolean", "input", False, "thruster lost while true")
    add("seed", "Integer", "parameter", int(case.seed), "the run's seed (noise, faults)")
    i = case.initial
    add("initial.north", "Real", "parameter", float(i.north), "m, NED")
    add("initial.east", "Real", "parameter", float(i.east), "m, NED")
    add("initial.depth", "Real", "parameter", float(i.depth), "m, positive down")
    add("initial.heading", "Real", "parameter", math.radians(i.heading), "rad from north")
    current = case.environment.current
    if current is None or getattr(current, "model", "") == "constant":
        speed = 0.0 if current is None else float(current.speed)
        direction = 0.0 if current is None else math.radians(current.direction)
        add("env.current.speed", "Real", "parameter", speed, "m/s, constant current")
        add("env.current.direction", "Real", "parameter", direction, "rad, toward which it flows")
    for name, type_ in sensor_outputs(config):
        start = False if type_ == "Boolean" else 0 if type_ == "Integer" else 0.0
        add(name, type_, "output", start, "as a controller FMU's input of this name")
    for name in TRUTH:
        add(f"truth.{name}", "Real", "output", 0.0, "the simulator's truth (eta, nu)")
    for t in config.thrusters:
        add(f"thruster.{t.id}.thrust", "Real", "output", 0.0, "N, delivered thrust")
    return v
