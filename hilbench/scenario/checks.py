"""Checks across the fields of a validated test case, each positioned in the YAML.

Names must be unique; criteria may only refer to events the test case has; a marginal band
needs a criterion that measures a value against a limit, on the passing side of it; signals
must be known when the caller knows them (`validate_signals`).
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

from hilbench.scenario.expression import parse_expression
from hilbench.scenario.fields import TIME_REF_WORDS, time_ref_events
from hilbench.scenario.functions import walk_names
from hilbench.scenario.syntax import Call, Compare, Node
from hilbench.scenario.testcase import TestCase
from hilbench.scenario.verdict import limit_of
from hilbench.yamlload import Loc, Problem


def _suggest(name: str, known: Iterable[str]) -> str:
    close = difflib.get_close_matches(name, list(known), n=3)
    return f"; did you mean {', '.join(close)}?" if close else ""


def check_case(case: TestCase) -> list[Problem]:
    problems: list[Problem] = []
    problems += _unique(case, "events", [ev.name for ev in case.events], "event")
    problems += _unique(case, "criteria", [c.name for c in case.criteria], "criterion")
    events = set(case.event_names)
    for i, ev in enumerate(case.events):
        if ev.name in TIME_REF_WORDS or ev.name == "t":
            problems.append(case.problem(("events", i, "name"), f"{ev.name!r} is a reserved word"))
    for i in range(len(case.criteria)):
        problems += _event_refs(case, i, events)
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
    if crit.within is not None and time_ref_events(crit.within):
        out.append(case.problem(("criteria", i, "within"), "within: is a duration, like 30 s"))
    expr = parse_expression(crit.expect)
    for node, is_event in walk_names(expr.node):
        if is_event and node.name not in events:
            loc = ("criteria", i, "expect")
            out.append(case.problem(loc, _unknown_event(node.name, events), node.pos))
    return out


def _unknown_event(name: str, events: set[str]) -> str:
    known = ", ".join(sorted(events)) if events else "none"
    return f"unknown event {name!r}; the test case's events are {known}" + (
        _suggest(name, events) if events else ""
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
                "(x < limit, always(x < limit), settles, holds_for, raised with within=)",
            )
        ]
    sense, limit = found
    marginal = crit.marginal_si()
    if limit is None or marginal is None:
        return []
    inside = marginal < limit if sense in ("<", "<=") else marginal > limit
    if not inside:
        side = "below" if sense in ("<", "<=") else "above"
        message = f"the marginal band starts on the passing side: {side} {limit:g}"
        return [case.problem(loc, message)]
    return []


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
                message = f"unknown signal {node.name!r}" + _suggest(node.name, names)
                out.append(case.problem(loc, message, node.pos))
    return out


__all__ = ["Call", "Compare", "Node", "check_case", "validate_signals"]
