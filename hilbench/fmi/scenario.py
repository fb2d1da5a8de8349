"""`hilbench fmu scenario CASE.yaml`: a test case's timed faults as a libcosim scenario on
the exported vessel FMU's variables (OSP's scenario file: events of override, bias and
reset at their times; https://open-simulation-platform.github.io/libcosim/scenario).

What maps onto a variable:

    sensor_fault bias (value, field)   bias    on output sensor.<name>.<field> (SI units)
    sensor_fault stuck (value, field)  override on output sensor.<name>.<field>
    sensor_fault freeze, dropout, invalid_flag (no mean_interval: one episode)
                                       override on input fault.<name>.<kind> = true
    thruster_failure mode loss         override on input fault.thruster.<id>.loss = true
    clear_sensor_fault, restore_thruster, and a fault's `duration`: reset of the same

A bias or stuck value acts on the value the FMU holds from the fault's time on, where the
bench's own fault acts on measurements taken from then on (they differ by the sensor's
latency); the fault inputs act inside the FMU's bench, as the case's own events do. What
does not map (a `when:` trigger, drifts, noise, wild points, link faults, other thruster
modes) is listed with its reason, and the scenario holds the rest.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

SENSOR_INPUT_FAULTS = ("freeze", "dropout", "invalid_flag")
# hilbench's sensor fault fields (hilbench.sensors.*.FIELDS) -> the FMU's output fields
FIELD_NAMES = {"u_b": "u", "v_b": "v", "w_b": "w", "u_w": "u_water", "v_w": "v_water",
               "w_w": "w_water"}  # fmt: skip


@dataclass
class Scenario:
    events: list[dict[str, Any]] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)  # "events[3] (name): why"
    end: float = 0.0

    def document(self, case_id: str) -> dict[str, Any]:
        return {
            "description": f"hilbench test case {case_id}: its timed faults (hilbench fmu "
            "scenario)",
            "events": self.events,
            "end": self.end,
        }


def _sensor_classes() -> dict[str, Any]:
    from hilbench.sensors.dvl import Dvl
    from hilbench.sensors.gps import Gps
    from hilbench.sensors.hipap import Hipap
    from hilbench.sensors.imu import Imu
    from hilbench.sensors.pressure import PressureGauge

    return {c.kind: c for c in (Dvl, Gps, Hipap, Imu, PressureGauge)}


def case_scenario(case: Any, kinds: dict[str, str], model: str = "vessel") -> Scenario:
    """The scenario of `case`; `kinds`: sensor name -> kind (the case's sensor pack)."""
    classes = _sensor_classes()
    sc = Scenario(end=float(case.duration))
    active: dict[str, list[tuple[str, str]]] = {}  # sensor or thruster -> [(variable, kind)]

    def add(t: float, variable: str, action: str, value: Any = None) -> None:
        event: dict[str, Any] = {"time": t, "model": model, "variable": variable, "action": action}
        if value is not None:
            event["value"] = value
        sc.events.append(event)

    for i, ev in enumerate(case.events):
        label = f"events[{i}]" + (f" ({ev.name})" if ev.name else "")
        faulty = (ev.sensor_fault, ev.thruster_failure, ev.clear_sensor_fault,
                  ev.restore_thruster, ev.link_fault, ev.power, ev.environment)  # fmt: skip
        if all(x is None for x in faulty):
            continue  # operator commands and the end: inside the FMU's bench
        if ev.at is None:
            sc.skipped.append(f"{label}: a `when:` trigger has no time a scenario can hold")
            continue
        t = float(ev.at) + float(ev.delay)
        if ev.sensor_fault is not None:
            f = ev.sensor_fault
            kind = kinds.get(f.sensor)
            if kind is None:
                sc.skipped.append(f"{label}: no sensor {f.sensor!r} in the pack")
                continue
            cls = classes[kind]
            specs = {s.name: s for s in cls.FIELDS}
            if f.kind in ("bias", "stuck"):
                names = [f.field] if f.field else list(cls.MAIN)
                for name in names:
                    variable = f"sensor.{f.sensor}.{FIELD_NAMES.get(name, name)}"
                    value = float(f.value) * specs[name].scale  # YAML unit (deg) -> SI (rad)
                    add(t, variable, "bias" if f.kind == "bias" else "override", value)
                    if f.duration is not None:
                        add(t + f.duration, variable, "reset")
                    else:
                        active.setdefault(f.sensor, []).append((variable, f.kind))
            elif f.kind in SENSOR_INPUT_FAULTS and f.mean_interval is None and not f.field:
                variable = f"fault.{f.sensor}.{f.kind}"
                add(t, variable, "override", True)
                if f.duration is not None:
                    add(t + f.duration, variable, "reset")
                else:
                    active.setdefault(f.sensor, []).append((variable, f.kind))
            else:
                why = "on one field" if f.field else "with episodes (mean_interval)"
                if f.kind not in (*SENSOR_INPUT_FAULTS, "bias", "stuck"):
                    why = "has no variable of the FMU to act on"
                sc.skipped.append(f"{label}: sensor fault {f.kind} {why}")
        elif ev.clear_sensor_fault is not None:
            c = ev.clear_sensor_fault
            kept = []
            for variable, kind in active.get(c.sensor, []):
                if c.kind is None or c.kind == kind:
                    add(t, variable, "reset")
                else:
                    kept.append((variable, kind))
            active[c.sensor] = kept
        elif ev.thruster_failure is not None:
            tf = ev.thruster_failure
            if tf.mode != "loss":
                sc.skipped.append(f"{label}: thruster failure {tf.mode} has no variable "
                                  "(the FMU has fault.thruster.<id>.loss)")  # fmt: skip
                continue
            variable = f"fault.thruster.{tf.thruster}.loss"
            add(t, variable, "override", True)
            active[f"thruster {tf.thruster}"] = [(variable, "loss")]
        elif ev.restore_thruster is not None:
            for variable, _ in active.pop(f"thruster {ev.restore_thruster.thruster}", []):
                add(t, variable, "reset")
        else:
            what = "link fault" if ev.link_fault is not None else (
                "power" if ev.power is not None else "environment change")  # fmt: skip
            sc.skipped.append(f"{label}: a {what} has no variable of the FMU to act on")
    sc.events.sort(key=lambda e: e["time"])  # (stable: at one time, in the case's order)
    return sc


def scenario_for_file(case_file: Path, model: str = "vessel") -> tuple[Any, Scenario]:
    """The case at case_file and its scenario (the sensor pack read from its fixtures)."""
    from hilbench.fmi.export import _without_control, one_case
    from hilbench.sim.build import build_simulation

    case = one_case(case_file)
    config = build_simulation(
        _without_control(case, keep_events=True), case.seed
    ).simulation.parts.control_config
    kinds = {s.name: s.kind for s in config.sensors}
    return case, case_scenario(case, kinds, model)
