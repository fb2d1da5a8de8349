"""A test case's events as ScheduledEvents: each trigger and action, bound to the run.

Names (thrusters, sensors) are checked before the run so a mistake is an InputError at the
event's line, not a failure half way through.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from hilbench.control.contract import OperatorCommand
from hilbench.environment.current import CurrentModel
from hilbench.scenario import ExpressionError, TestCase, parse_expression
from hilbench.scenario.environment import Environment
from hilbench.scenario.events import Event
from hilbench.sensors.faults import SensorFaultSpec
from hilbench.sensors.suite import SensorSuite
from hilbench.sim.environment_setup import current_config, make_waves
from hilbench.sim.events import ScheduledEvent, Trigger
from hilbench.sim.loop import Simulation
from hilbench.vessel.thrusters import ThrusterBank
from hilbench.yamlload import InputError


def check_events(
    case: TestCase,
    thrusters: ThrusterBank,
    suite: SensorSuite,
    events: list[Event] | None = None,
    key: str = "events",
) -> None:
    """Refuse, before the run, an event naming a thruster or sensor the vessel lacks.
    `events`/`key`: other events than the case's, and where the case writes them."""
    problems = []
    for i, ev in enumerate(case.events if events is None else events):
        try:
            if ev.thruster_failure is not None:
                f = ev.thruster_failure
                thrusters.check_failure(f.thruster, f.mode, dict(f.params))
            if (
                ev.restore_thruster is not None
                and ev.restore_thruster.thruster not in thrusters.ids
            ):
                known = ", ".join(thrusters.ids)
                raise ValueError(
                    f"unknown thruster {ev.restore_thruster.thruster!r}; known: {known}"
                )
            if ev.sensor_fault is not None:
                f2 = ev.sensor_fault
                suite.check_fault(f2.sensor, SensorFaultSpec(**f2.spec()))
            for clear in (ev.clear_sensor_fault,):
                if clear is not None and clear.sensor not in suite.names:
                    known = ", ".join(suite.names)
                    raise ValueError(f"unknown sensor {clear.sensor!r}; known sensors are {known}")
        except (KeyError, ValueError) as exc:
            problems.append(case.problem((key, i, ev.action), str(exc).strip("'\"")))
    if problems:
        raise InputError(problems)


def check_manual(case: TestCase, thrusters: ThrusterBank, suite: SensorSuite) -> None:
    """The live console's buttons (`manual:`, hilbench.live), at their declared values,
    checked as events are: a mistake is found before anything runs, at its line."""
    if case.manual:
        events = [m.event_at(0.0, m.name) for m in case.manual]
        check_events(case, thrusters, suite, events, key="manual")


def scheduled_event(case: TestCase, index: int, sim: Simulation) -> ScheduledEvent:
    ev = case.events[index]
    if ev.when is not None:
        expr = parse_expression(ev.when)

        def condition(values: Mapping[str, float], t: float) -> bool:
            try:
                return expr.holds_row(values, t)  # undefined (NaN) is false
            except ExpressionError as exc:  # e.g. a signal the log does not have
                raise InputError([case.problem(("events", index, "when"), str(exc))]) from None

        trigger = Trigger(
            when=condition,
            delay=ev.delay,
            edge=ev.edge,
            once=ev.once,
        )
    else:
        trigger = Trigger(at=ev.at, delay=ev.delay)
    name = ev.name or f"{ev.action}_{index}"
    return ScheduledEvent(name, ev.action, trigger, _action(case, index))


def _action(case: TestCase, index: int) -> Any:
    ev = case.events[index]
    loc = ("events", index)

    def command(sim: Simulation, t: float) -> str:
        assert ev.command is not None
        sent = []
        for kind, payload in ev.command.payloads():
            if kind == "path":
                assert ev.command.path is not None
                n, e, d = (float(v) for v in sim.x[:3])
                points = ev.command.path.lawnmower_points(n, e, d)
                payload = {**payload, "points": points}
                kind_out = "waypoints"
                sim.send_command(
                    OperatorCommand(
                        kind_out,
                        {
                            "points": points,
                            "speed": payload["speed"],
                            "pattern": payload["pattern"],
                        },
                    )
                )
                sim.path.set(points)
            else:
                if kind == "waypoints":
                    sim.path.set(payload["points"])
                sim.send_command(OperatorCommand(kind, payload))
            sent.append(kind)
        return "sent " + ", ".join(sent)

    def environment(sim: Simulation, t: float) -> str:
        assert ev.environment is not None
        change = ev.environment
        parts = sim.parts
        rng = np.random.default_rng(np.random.SeedSequence([case.seed, 100 + index]))
        if "current" in change.model_fields_set:
            env = Environment(current=change.current)
            parts.current = CurrentModel(current_config(env), rng)
        if "waves" in change.model_fields_set:
            parts.waves = make_waves(Environment(waves=change.waves), rng)
        return "environment changed"

    def sensor_fault(sim: Simulation, t: float) -> str:
        f = ev.sensor_fault
        assert f is not None
        spec = f.spec()
        try:
            handle = sim.parts.sensors.inject(f.sensor, SensorFaultSpec(**spec), t)
        except (KeyError, ValueError) as exc:
            raise InputError([case.problem((*loc, "sensor_fault"), str(exc))]) from None
        return f"{f.kind} on {f.sensor} ({handle})"

    def clear_sensor_fault(sim: Simulation, t: float) -> str:
        f = ev.clear_sensor_fault
        assert f is not None
        sim.parts.sensors.clear(f.sensor, f.kind, t)
        return f"cleared {f.kind or 'all faults'} on {f.sensor}"

    def thruster_failure(sim: Simulation, t: float) -> str:
        f = ev.thruster_failure
        assert f is not None
        sim.parts.thrusters.inject(f.thruster, f.mode, dict(f.params), t)
        return f"thruster {f.thruster}: {f.mode}"

    def restore_thruster(sim: Simulation, t: float) -> str:
        f = ev.restore_thruster
        assert f is not None
        sim.parts.thrusters.clear(f.thruster, t)
        return f"thruster {f.thruster} restored"

    def link_fault(sim: Simulation, t: float) -> str:
        f = ev.link_fault
        assert f is not None
        sim.parts.link.inject(f.kind, dict(f.params))
        return f"link {f.kind}"

    def clear_link_fault(sim: Simulation, t: float) -> str:
        f = ev.clear_link_fault
        assert f is not None
        sim.parts.link.clear(f.kind)
        return f"link {f.kind or 'all faults'} cleared"

    def power(sim: Simulation, t: float) -> str:
        if ev.power == "trip":
            sim.parts.supply.trip(t)
        else:
            sim.parts.supply.restore(t)
        return f"power {ev.power}"

    def end(sim: Simulation, t: float) -> str:
        reason = ev.end if isinstance(ev.end, str) else ev.name or "end"
        sim.request_end(str(reason))
        return f"end: {reason}"

    actions = {
        "command": command,
        "environment": environment,
        "sensor_fault": sensor_fault,
        "clear_sensor_fault": clear_sensor_fault,
        "thruster_failure": thruster_failure,
        "restore_thruster": restore_thruster,
        "link_fault": link_fault,
        "clear_link_fault": clear_link_fault,
        "power": power,
        "end": end,
    }
    return actions[ev.action]
