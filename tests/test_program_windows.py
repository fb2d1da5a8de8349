"""No criterion of the shipped program reports a maximum its window brought in.

A window that opens while the signal is still falling (the start-up's 0.2 m of position
error at the instant a fault is injected into an unsettled system) reports as its maximum
its own first sample: a value the fault did not cause, which hides the fault's effect below
it. For every windowed `max(x) < L`, `min(x) > L` or `always(x < L)` of the functional and
FMEA programs this runs the case (at its own seed, against the reference system) and fails
when the reported extreme is the window's first sample, strictly beyond every later sample,
with the signal at least as extreme over the 2 s before the window: the window cut into a
stretch the signal was leaving. (A constant or a signal that starts at its extreme and only
moves the good way, e.g. thrust 0 after a watchdog, is not flagged: nothing came in.)

With HILBENCH_WINDOWS_RUN set to a run directory of the program (e.g. the 3-seed run of
scripts/check, `reports/seeds-3`), the logs of that run are read instead, at every seed it
holds, and nothing is simulated.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hilbench.runner.execute import judge, simulate
from hilbench.scenario import load_testcases
from hilbench.scenario.criteria import Criterion
from hilbench.scenario.evaluate import WindowContext, evaluate
from hilbench.scenario.expression import event_times, parse_expression
from hilbench.scenario.functions import limit_sides
from hilbench.scenario.syntax import Call, Compare, Node
from hilbench.scenario.testcase import TestCase
from hilbench.scenario.verdict import window_of

TESTCASES = Path(__file__).resolve().parents[1] / "testcases"
LOOK_BACK = 2.0  # s before the window compared with its first sample


def _cases() -> list[TestCase]:
    found: list[TestCase] = []
    for folder in ("functional", "fmea"):
        for path in sorted((TESTCASES / folder).glob("[!_]*.yaml")):
            found += [
                c for c in load_testcases(path) if any(_windowed_extremum(k) for k in c.criteria)
            ]
    return found


def _extremum(node: Node) -> tuple[Node, str] | None:
    """(x, "max" | "min") of `max(x) < L`, `min(x) > L` or `always(x < L)`, else None."""
    if isinstance(node, Compare):
        sides = limit_sides(node)
        measured = sides[0] if sides else None
        if (
            isinstance(measured, Call)
            and measured.func in ("max", "min")
            and len(measured.args) == 1
        ):
            return measured.args[0], measured.func
    if isinstance(node, Call) and node.func == "always" and isinstance(node.args[0], Compare):
        sides = limit_sides(node.args[0])
        if sides:
            return sides[0], "max" if sides[2] in ("<", "<=") else "min"
    return None


def _windowed_extremum(crit: Criterion) -> tuple[Node, str] | None:
    if crit.during is None and crit.after is None:
        return None
    return _extremum(parse_expression(crit.expect).node)


def _series(x: Node, ctx: WindowContext) -> np.ndarray:
    return np.broadcast_to(np.asarray(evaluate(x, ctx), dtype=float), ctx.t.shape)


def brought_in(crit: Criterion, log, events: dict[str, float]) -> str | None:
    """Why the criterion's reported extreme is its window's by construction, or None."""
    found = _windowed_extremum(crit)
    assert found is not None
    x_node, which = found
    t = log["t"].to_numpy(dtype=float)
    t0, t1 = window_of(crit, events, float(t[0]), float(t[-1]))
    ctx = WindowContext.of(log, events, t0, t1)
    sign = 1.0 if which == "max" else -1.0
    x = sign * _series(x_node, ctx)
    if len(x) < 2 or np.isnan(x[0]) or t0 - LOOK_BACK < t[0]:
        return None
    rest = np.nanmax(x[1:]) if np.isfinite(x[1:]).any() else -np.inf
    if not x[0] > rest + 1e-9:
        return None
    before = WindowContext.of(log, events, t0 - LOOK_BACK, t0 - 1e-3)
    earlier = sign * _series(x_node, before)
    if not (np.isfinite(earlier).any() and np.nanmean(earlier) >= x[0]):
        return None
    return (
        f"{crit.name}: {which} {sign * x[0]:.4g} at t = {ctx.t[0]:.2f} s, the window's first "
        f"sample (later at most {sign * rest:.4g}; {np.nanmean(earlier) * sign:.4g} over the "
        f"{LOOK_BACK:g} s before)"
    )


CASES = _cases()
RUN = os.environ.get("HILBENCH_WINDOWS_RUN")


def _logs(case: TestCase, tmp_path: Path) -> list[tuple[pd.DataFrame, dict[str, float]]]:
    """(log, event times) of the case: from the run in HILBENCH_WINDOWS_RUN, or simulated."""
    if RUN:
        from hilbench.runner.seeds import split_seeded_id

        items = json.loads((Path(RUN) / "record.json").read_text(encoding="utf-8"))["items"]
        mine = [i for i in items if split_seeded_id(i["id"])[0] == case.id and i["log_file"]]
        assert mine, f"{case.id}: not in the run {RUN}"
        return [
            (pd.read_parquet(Path(RUN) / i["log_file"]), {e["name"]: e["t"] for e in i["events"]})
            for i in mine
        ]
    outcome = simulate(case, tmp_path, seed=None, timeout=300.0)
    record = judge(case, outcome)
    assert record.status == "passed", record.reason
    assert outcome.log is not None
    return [(outcome.log, event_times(outcome.events))]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_no_extreme_sits_at_its_window_s_first_sample(case: TestCase, tmp_path: Path) -> None:
    problems = [
        why
        for log, events in _logs(case, tmp_path)
        for crit in case.criteria
        if _windowed_extremum(crit) and (why := brought_in(crit, log, events))
    ]
    assert not problems, problems


def test_the_check_sees_a_window_cut_into_a_falling_start_up() -> None:
    # the start-up's error falls from 0.25 m through the fault at 30 s; the fault adds
    # nothing: the maximum after it is its first sample, brought in, and flagged
    t = np.round(np.arange(0.0, 90.0 + 1e-9, 0.1), 10)
    e = 0.25 * np.exp(-t / 20.0)
    log = pd.DataFrame({"t": t, "truth.north": e, "truth.east": 0 * t})
    crit = Criterion(name="c", expect="max(hypot(truth.north, truth.east)) < 1 m", after="fault")
    assert brought_in(crit, log, {"fault": 30.0}) is not None
    # a settled start (the fault at 80 s, the signal flat) is not
    flat = log.assign(**{"truth.north": np.where(t < 80, 0.05, 0.05 + 0.01 * (t - 80))})
    assert brought_in(crit, flat, {"fault": 80.0}) is None
