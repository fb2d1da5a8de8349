"""Checks across the fields of a validated test case, each positioned in the YAML.

Names must be unique; criteria may only refer to events the test case has; a marginal band
needs a criterion that measures a value against a limit, on the passing side of it; signals
must be known when the caller knows them (`validate_signals`).
"""

from __future__ import annotations

from collections.abc import Iterable

from hilbench.scenario.bounds import check_timing
from hilbench.scenario.expression import parse_expression
from hilbench.scenario.fields import TIME_REF_WORDS, time_ref_events
from hilbench.scenario.functions import measures_time, walk_names
from hilbench.scenario.suggest import did_you_mean
from hilbench.scenario.testcase import TestCase
from hilbench.scenario.units import UNITS, quantity_unit
from hilbench.scenario.verdict import limit_of
from hilbench.yamlload import Loc, Problem


def check_case(case: TestCase) -> list[Problem]:
    problems: list[Problem] = check_timing(case)
    problems += _unique(case, "events", [ev.name for ev in case.events], "event")
    problems += _unique(case, "criteria", [c.name for c in case.criteria], "criterion")
    events = set(case.event_names)
    for i, ev in enumerate(case.events):
        if ev.name in TIME_REF_WORDS or ev.name == "t":
            problems.append(case.problem(("events", i, "name"), f"{ev.name!r} is a reserved word"))
        if ev.at is not None and ev.at + ev.delay > case.duration:
            message = f"at {ev.at + ev.delay:g} s, after the end of the test ({case.duration:g} s)"
            problems.append(case.problem(("events", i, "at"), message))
    for i, crit in enumerate(case.criteria):
        problems += _event_refs(case, i, events)
        start = crit.during[0] if crit.during is not None else None
        if isinstance(start, float) and start > case.duration:
            message = f"the window starts after the end of the test ({case.duration:g} s)"
            problems.append(case.problem(("criteria", i, "during", 0), message))
        unit_problems = _units(case, i)
        problems += unit_problems
        if not any(p.path.endswith(".marginal") for p in unit_problems):
            problems += _marginal(case, i)
    return problems


def _unique(case: TestCase, key: str, names: list[str | None], what: str) -> list[Problem]:
    seen: set[str] = set()
    out = []
    for i, name in enumerate(names):
        if name is None:
            continue
        if name in seen:
            out.append(case.problem((key, i, "name"), f"a second {what} named {name!r}"))
        seen.add(name)
    return out


def _event_refs(case: TestCase, i: int, events: set[str]) -> list[Problem]:
    crit = case.criteria[i]
    out: list[Problem] = []
    refs: list[tuple[Loc, float | str]] = []
    if crit.during is not None:
        refs += [(("criteria", i, "during", j), r) for j, r in enumerate(crit.during)]
    refs += [(("criteria", i, k), getattr(crit, k)) for k in ("after", "until")]
    for loc, ref in refs:
        if ref is None:
            continue
        for name in sorted(time_ref_events(ref) - events):
            offset = ref.find(name) if isinstance(ref, str) else None
            out.append(case.problem(loc, _unknown_event(name, events), offset))
    expr = parse_expression(crit.expect)
    for node, is_event in walk_names(expr.node):
        if is_event and node.name not in events:
            loc = ("criteria", i, "expect")
            out.append(case.problem(loc, _unknown_event(node.name, events), node.pos))
    return out


def _unknown_event(name: str, events: set[str]) -> str:
    known = ", ".join(sorted(events)) if events else "none"
    return f"unknown event {name!r}; the test case's events are {known}" + (
        did_you_mean(name, events) if events else ""
    )


def _marginal(case: TestCase, i: int) -> list[Problem]:
    crit = case.criteria[i]
    if crit.marginal is None:
        return []
    loc = ("criteria", i, "marginal")
    node = parse_expression(crit.expect).node
    found = limit_of(node)
    if found is None:
        return [
            case.problem(
                loc,
                "a marginal band needs a criterion that measures a value against a limit "
                "(x < limit, always(x < limit), settles, holds_for, "
                "eventually or raised with within=)",
            )
        ]
    sense, limit = found
    marginal = crit.marginal_si()
    if limit is None or marginal is None:
        return []
    inside = marginal < limit if sense in ("<", "<=") else marginal > limit
    if not inside:
        side = "below" if sense in ("<", "<=") else "above"
        unit = crit.report_unit()
        shown = f"{limit / UNITS[unit].factor:g} {unit}" if unit else f"{limit:g}"
        message = f"the marginal band starts on the passing side: {side} {shown}"
        return [case.problem(loc, message)]
    return []


def _units(case: TestCase, i: int) -> list[Problem]:
    """A criterion measuring a time reports in a time unit; a marginal's unit fits."""
    crit = case.criteria[i]
    out: list[Problem] = []
    time = measures_time(parse_expression(crit.expect).node)
    if time and crit.unit is not None and UNITS[crit.unit].dimension != "time":
        message = f"this criterion measures a time; {crit.unit!r} is not a unit of time"
        out.append(case.problem(("criteria", i, "unit"), message))
    if isinstance(crit.marginal, str):
        given = quantity_unit(crit.marginal)
        unit = crit.report_unit()
        wanted = "time" if time else (UNITS[unit].dimension if unit else None)
        if given is not None and wanted is not None and UNITS[given].dimension != wanted:
            message = f"{given!r} is not a unit of {wanted}"
            out.append(case.problem(("criteria", i, "marginal"), message))
    return out


def validate_signals(case: TestCase, known: set[str]) -> list[Problem]:
    """Problems for every signal a criterion or a when: condition reads that is not in known."""
    names = set(known) | {"t"}
    out: list[Problem] = []
    texts: list[tuple[Loc, str]] = [
        (("criteria", i, "expect"), c.expect) for i, c in enumerate(case.criteria)
    ]
    texts += [(("events", i, "when"), ev.when) for i, ev in enumerate(case.events) if ev.when]
    for loc, text in texts:
        for node, is_event in walk_names(parse_expression(text).node):
            if not is_event and node.name not in names:
                message = f"unknown signal {node.name!r}" + did_you_mean(node.name, names)
                out.append(case.problem(loc, message, node.pos))
    return out


__all__ = ["check_case", "validate_references", "validate_signals"]


def validate_references(
    case: TestCase,
    *,
    vessels: Iterable[str] | None = None,
    sensor_suites: Iterable[str] | None = None,
    sensors: Iterable[str] | None = None,
    thrusters: Iterable[str] | None = None,
) -> list[Problem]:
    """Problems for fixture, sensor and thruster names the bench does not know.

    Each list is optional (None: not checked); the simulator passes the names its fixtures
    define, so that `hilbench validate` reports e.g. an unknown thruster at its line.
    """
    out: list[Problem] = []

    def check(loc: Loc, name: str | None, known: Iterable[str] | None, what: str) -> None:
        if name is None or known is None:
            return
        names = sorted(set(known))
        if name not in names:
            listed = ", ".join(names) if names else "none"
            message = f"unknown {what} {name!r}; known {what}s are {listed}"
            out.append(case.problem(loc, message + did_you_mean(name, names)))

    check(("vessel", "fixture"), case.vessel.fixture, vessels, "vessel")
    check(("sensors", "fixture"), case.sensors.fixture, sensor_suites, "sensor suite")
    for name in case.sensors.overrides:
        check(("sensors", "overrides", name), name, sensors, "sensor")
    for i, ev in enumerate(case.events):
        spec = ev.action_spec
        if ev.action in ("sensor_fault", "clear_sensor_fault"):
            check(("events", i, ev.action, "sensor"), spec.sensor, sensors, "sensor")
        elif ev.action in ("thruster_failure", "restore_thruster"):
            check(("events", i, ev.action, "thruster"), spec.thruster, thrusters, "thruster")
    return out
