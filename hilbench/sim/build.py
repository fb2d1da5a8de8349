"""From a validated test case to a ready-to-run Simulation.

This is where the test-case language (hilbench.scenario) meets the models of the rooms:
fixtures are resolved, seeds are split, the control system is instantiated behind its link,
and every event becomes a ScheduledEvent. Problems a user can fix are InputErrors that name
the test case's file, line and field.
"""

from __future__ import annotations

import importlib
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hilbench.control.contract import ControlConfig, ControlSystem
from hilbench.environment.current import CurrentModel
from hilbench.environment.ship import ShipModel
from hilbench.project import FixtureError, project_for, resolve_fixture
from hilbench.protocol.config import LinkConfig
from hilbench.protocol.link import make_link
from hilbench.protocol.pacing import REALTIME_PRIORITY, RealTimePacer
from hilbench.scenario import TestCase
from hilbench.sensors.config import load_sensor_suite
from hilbench.sensors.suite import SensorSuite
from hilbench.sim.environment_setup import current_config, make_waves, seabed_config, ship_config
from hilbench.sim.loop import Parts, Simulation, Timing
from hilbench.sim.scheduled import check_events, check_manual, scheduled_event
from hilbench.vessel.params import load_vessel
from hilbench.vessel.plant import Plant, nominal_model
from hilbench.vessel.power import PowerSupply
from hilbench.vessel.thrusters import ThrusterBank, load_propulsion
from hilbench.vessel.uncertainty import UncertaintyFactors
from hilbench.yamlload import InputError, read_yaml

DEFAULT_CONTROL_PERIOD = 0.1  # s

UNCERTAIN_TERMS = {
    "added_mass": "M_A",
    "damping_linear": "D_L",
    "damping_nonlinear": "D_NL",
    "mass": "mass",
    "buoyancy": "buoyancy",
}


class BuildSkipped(Exception):  # noqa: N818 (a skip, not an error)
    """The test case cannot run here (e.g. an external binary is not configured)."""


@dataclass
class Built:
    simulation: Simulation
    setup: dict[str, Any]


def build_simulation(case: TestCase, seed: int, mutant: str | None = None) -> Built:
    """Everything of one test item, ready to run. `mutant`: a hilbench.qualify mutant id
    that replaces the reference system (cases with another control system are unchanged)."""
    seeds = np.random.SeedSequence(seed).spawn(7)
    rng = [np.random.default_rng(s) for s in seeds]
    vessel_file = case_fixture(case, "vessel", case.vessel.fixture, ("vessel", "fixture"))
    vessel = load_vessel(vessel_file, case.vessel.overrides or None)
    factors = _uncertainty(case, seed)
    plant = Plant(vessel, factors)
    propulsion_file = vessel_fixture(case, vessel_file, "propulsion", vessel.propulsion)
    propulsion = load_propulsion(propulsion_file)
    thrusters = ThrusterBank(propulsion.thrusters, rng[1])
    supply = PowerSupply(propulsion.power)
    env = case.environment
    current = CurrentModel(current_config(env), rng[2])
    waves = make_waves(env, rng[3])
    sensor_fixture = case.sensors.fixture or vessel.sensors
    if case.sensors.fixture:
        sensor_file = case_fixture(case, "sensors", case.sensors.fixture, ("sensors", "fixture"))
    else:
        sensor_file = vessel_fixture(case, vessel_file, "sensors", vessel.sensors)
    overrides = {"sensors": dict(case.sensors.overrides)} if case.sensors.overrides else None
    suite = SensorSuite(load_sensor_suite(sensor_file, overrides), rng[4])
    step = case.step or plant.default_step
    control_period = case.control_period or DEFAULT_CONTROL_PERIOD
    # -- ArduSub in the loop (hilbench.sim.ardupilot_setup): its JSON interface is fed the
    # plant's state, read from the Simulation made below (late_sim); it paces the loop at
    # 1 / sim_rate_hz and is its own `link` (link faults cut its ground-station link).
    late_sim: list[Simulation] = []
    link: Any
    realtime_priority = False  # ArduSub's SITL paces itself
    if case.control.ardupilot is not None:
        from hilbench.sim.ardupilot_setup import make_ardupilot_system

        link, identity = make_ardupilot_system(case, lambda: late_sim[0]._truth())
        control_period = link.frame_period
        step = case.step or control_period
    else:
        control, identity = make_control_system(case, mutant)
        epoch = suite.utc_epoch.timestamp()
        link_cfg = link_config(case, mutant, utc_epoch=epoch)
        link = make_link(link_cfg, control, rng[5])
        realtime_priority = link_cfg.realtime_priority
    # -- end ArduSub
    config = ControlConfig(
        vessel=nominal_model(vessel),
        thrusters=thrusters.info(),
        sensors=suite.mountings(),
        control_period=control_period,
        origin_latitude=suite.config.origin.latitude,  # rad already (the sensor schema converts)
        origin_longitude=suite.config.origin.longitude,
        parameters=dict(identity.get("parameters", {})),
    )
    parts = Parts(
        plant=plant,
        thrusters=thrusters,
        supply=supply,
        current=current,
        ship=ShipModel(ship_config(env)),
        seabed=seabed_config(env),
        sensors=suite,
        control=link,
        control_config=config,
        waves=waves,
        link=link,
    )
    try:
        timing = Timing(step, control_period, case.log_period or control_period, case.duration)
    except ValueError as exc:
        raise InputError([case.problem(("control_period",), str(exc))]) from None
    x0 = plant.initial_state(np.array(case.initial.eta()), np.array(case.initial.nu()))
    sim = Simulation(parts, timing, x0)
    if case.link.pacing == "realtime":  # the wall clock paces every control period
        priority = REALTIME_PRIORITY if realtime_priority else None
        sim.pacer = RealTimePacer(control_period, priority=priority)
    late_sim.append(sim)  # ArduSub's truth (see above)
    check_events(case, thrusters, suite)
    check_manual(case, thrusters, suite)  # the live console's buttons, checked alike
    sim.events = [scheduled_event(case, i, sim) for i in range(len(case.events))]
    setup = {
        "vessel": {"fixture": case.vessel.fixture, "name": vessel.name},
        "uncertainty": factors.to_dict() if case.uncertainty.enabled else None,
        "sensors": {"fixture": sensor_fixture, "names": list(suite.names)},
        "environment": env.model_dump(mode="json"),
        "link": case.link.model_dump(mode="json"),
        "control_system": identity,
        "timing": {"step": step, "control_period": control_period, "duration": case.duration},
        "propulsion": vessel.propulsion,
        "thrusters": list(thrusters.ids),
        # the files the fixture references resolved to (hilbench.project), for the record
        "fixture_files": {
            "vessel": str(vessel_file),
            "propulsion": str(propulsion_file),
            "sensors": str(sensor_file),
        },
    }
    return Built(sim, setup)


def case_fixture(case: TestCase, kind: str, ref: str, loc: tuple[str, ...]) -> Path:
    """A fixture the test case names at loc, found as hilbench.project says (a path is
    relative to the file that loc is written in, an `extends` base maybe)."""
    written_in = case.where(loc)[0] or None
    try:
        return resolve_fixture(kind, ref, case_file=case.source or None, written_in=written_in)
    except FixtureError as exc:
        raise InputError([case.problem(loc, str(exc))]) from None


def vessel_fixture(case: TestCase, vessel_file: Path, key: str, ref: str) -> Path:
    """The vessel's `propulsion:` or `sensors:`: a path is relative to the vessel fixture,
    unless the case's overrides replace it (then to the case)."""
    if key in case.vessel.overrides:
        return case_fixture(case, key, ref, ("vessel", "overrides", key))
    try:
        return resolve_fixture(key, ref, case_file=case.source or None, written_in=vessel_file)
    except FixtureError as exc:
        raise InputError([read_yaml(vessel_file).problem((key,), str(exc))]) from None


def _uncertainty(case: TestCase, seed: int) -> UncertaintyFactors:
    u = case.uncertainty
    if not u.enabled:
        return UncertaintyFactors()
    rng = np.random.default_rng(np.random.SeedSequence([seed, 1 + u.seed_offset]))
    return UncertaintyFactors.draw(rng, u.spread, [UNCERTAIN_TERMS[t] for t in u.terms])


REFERENCE_CLASS = "hilbench.control.reference:ReferenceDP"


def _mutant_class_path(mutant: str | None) -> str | None:
    if mutant is None:
        return None
    from hilbench.qualify.mutants import mutant_by_id

    return mutant_by_id(mutant).class_path


def link_config(
    case: TestCase, mutant: str | None = None, utc_epoch: float | None = None
) -> LinkConfig:
    """The test case's `link:`; a remote control system is started as its own process."""
    link, c = case.link, case.control
    options: dict[str, Any] = dict(link.options)
    if utc_epoch is not None:
        options.setdefault("utc_epoch", utc_epoch)  # NMEA dates: the scenario's day, not 1970
    if c.command is not None and "control_command" in options:
        message = "the control process is given twice: keep control.command or this, not both"
        raise InputError([case.problem(("link", "options", "control_command"), message)])
    if c.external is not None:
        if "control_command" in options:
            message = "an external control system is started by you, not by control_command"
            raise InputError([case.problem(("link", "options", "control_command"), message)])
    elif link.kind != "inprocess" and "control_command" not in options:
        if c.command is not None:
            options["control_command"] = list(c.command)
        else:
            system = c.module or _mutant_class_path(mutant) or REFERENCE_CLASS
            connect = ["--connect", "{host}:{port}", "--system", system]
            if c.module is not None:  # found in its own process as in-process (docs/own-system.md)
                connect += [f"--search-path={f}" for f in _user_module_folders(case)]
            if link.kind == "serial":
                connect += ["--serial", "{serial}"]
            options["control_command"] = [sys.executable, "-m", "hilbench.cli", "control", *connect]
    try:
        return LinkConfig(kind=link.kind, pacing=link.pacing, **options)
    except (TypeError, ValueError) as exc:
        raise InputError([case.problem(("link", "options"), str(exc))]) from None


def _import_user_module(case: TestCase, module_name: str) -> Any:
    """The user's module: importable as installed, or from the current folder, the test
    case's own or its project's root (searched last, so that no file there shadows an
    installed module)."""
    sys.path.extend(f for f in _user_module_folders(case) if f not in sys.path)
    return importlib.import_module(module_name)


def _user_module_folders(case: TestCase) -> list[str]:
    """Where a user's control module may lie when it is not installed: the current folder,
    the test case's own and its project's root, in that order."""
    folders = [os.getcwd(), *([str(Path(case.source).resolve().parent)] if case.source else [])]
    folders.append(str(project_for(case.source or None).root))
    return list(dict.fromkeys(folders))


def make_control_system(
    case: TestCase, mutant: str | None = None
) -> tuple[ControlSystem | None, dict[str, Any]]:
    """The in-process control system (None when it runs at the far end of a link)."""
    c = case.control
    if case.link.kind != "inprocess":
        if c.external is not None:
            identity = {"name": c.external.name, "kind": "external", "link": case.link.kind}
            return None, {**identity, "version": c.external.version, "parameters": {}}
        name = c.module or (" ".join(c.command) if c.command else "hilbench reference DP")
        kind = "reference" if c.reference is not None else "module" if c.module else "command"
        if c.reference is not None:
            # a first import compiles its filter (~5 s, then cached): pay it here, not within
            # the connect_timeout of the process the link starts
            import hilbench.control.reference  # noqa: F401
        params = dict(c.reference) if c.reference is not None else dict(c.parameters)
        return None, {"name": name, "kind": kind, "link": case.link.kind, "parameters": params}
    if c.reference is not None and mutant is not None:
        from hilbench.qualify.mutants import mutant_by_id

        m = mutant_by_id(mutant)
        name = f"hilbench reference DP, mutant {m.id}"
        return m.build(), {"name": name, "kind": "mutant", "parameters": dict(c.reference)}
    if c.reference is not None:
        from hilbench.control.reference import ReferenceDP

        return ReferenceDP(), {
            "name": "hilbench reference DP",
            "kind": "reference",
            "parameters": dict(c.reference),
        }
    if c.module is not None:
        module_name, _, class_name = c.module.partition(":")
        try:
            cls = getattr(_import_user_module(case, module_name), class_name)
        except (ImportError, AttributeError) as exc:
            raise InputError(
                [case.problem(("control", "module"), f"cannot import: {exc}")]
            ) from None
        try:
            system = cls()
        except Exception as exc:
            message = f"{c.module}() raised {type(exc).__name__}: {exc}"
            raise InputError([case.problem(("control", "module"), message)]) from None
        if not isinstance(system, ControlSystem):
            message = f"{c.module} has no reset(config) and step(input) methods"
            raise InputError([case.problem(("control", "module"), message)])
        version = getattr(importlib.import_module(module_name), "__version__", "")
        return system, {
            "name": c.module,
            "kind": "module",
            "version": str(version),
            "parameters": dict(c.parameters),
        }
    kind = c.kind  # command or external: a process at the far end of a link
    message = f"an external control system ({kind}) needs link kind tcp or serial"
    raise InputError([case.problem(("control", kind), message)])
