"""The live view changes nothing, and a recorded session replays bit for bit.

An `Operator` presses the page's buttons at set times from inside the run (as the server
thread would, between two control periods); its requests fire at the next control period.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

from hilbench.live.recording import write_recorded_case
from hilbench.live.session import LiveOptions, LiveSession, RequestError
from hilbench.scenario import TestCase, evaluate_criteria, load_testcases
from hilbench.sim.build import build_simulation
from hilbench.sim.loop import SimResult, Simulation

HERE = Path(__file__).parent
FAST = LiveOptions(rate=float("inf"), linger=0.0)


def _case(duration: float = 8.0) -> TestCase:
    case = load_testcases(HERE / "live-station.yaml")[0]
    return case.model_copy(update={"duration": duration})


class Operator(LiveSession):
    """Presses (t, action, values) once the row at t has been logged; "end" ends."""

    def __init__(self, case: TestCase, sim: Simulation, presses: list[tuple[float, str, Any]]):
        super().__init__(case, sim, FAST)
        self.presses = list(presses)

    def row(self, row: Any, text: Any) -> None:
        super().row(row, text)
        while self.presses and row["t"] >= self.presses[0][0] - 1e-9:
            _, name, values = self.presses.pop(0)
            if name == "end":
                self.control("end")
            else:
                self.submit(name, values)


def _run(
    case: TestCase, presses: list[tuple[float, str, Any]] | None = None
) -> tuple[SimResult, Any]:
    built = build_simulation(case, case.seed)
    sim = built.simulation
    observer = None
    if presses is not None:
        observer = Operator(case, sim, presses)
        sim.observer = observer
    return sim.run(), observer


def test_the_same_log_with_and_without_the_live_view() -> None:
    case = _case(6.0)
    plain, _ = _run(case)
    watched, session = _run(case, presses=[])
    assert session.rows == len(plain.log) > 50  # it saw every row
    pd.testing.assert_frame_equal(plain.log, watched.log, check_exact=True)
    assert plain.events == watched.events
    # the page's criteria preview, at the end, is the verdict on the whole log
    session.evaluate()
    (judged,) = evaluate_criteria(case, plain.log, plain.events)
    assert session.criteria[0]["verdict"] == judged.verdict == "pass"
    assert session.criteria[0]["measured"] == judged.measured


def test_a_recorded_session_replays_to_the_same_log(tmp_path: Path) -> None:
    case = _case(8.0)
    presses = [
        (1.0, "freeze_hipap", {}),
        (2.0, "move", {"setpoint.north": 3.0, "setpoint.east": -1.0}),
        (3.0, "more_current", {}),  # an environment change: its generator seeded by its place
        (4.0, "lose_thruster", {}),
        (4.0, "move", {}),  # a second use, in the same control period
        (6.0, "end", {}),
    ]
    live, session = _run(case, presses)
    assert live.ended_by == "event:operator_end"
    names = [(e.name, e.t) for e in live.events if e.name not in ("dp_on",)]
    # each applied at the control period after the press (the press comes after a row)
    assert names[:6] == [
        ("freeze_hipap", pytest.approx(1.1)),
        ("move", pytest.approx(2.1)),
        ("more_current", pytest.approx(3.1)),
        ("lose_thruster", pytest.approx(4.1)),
        ("move_2", pytest.approx(4.1)),
        ("operator_end", pytest.approx(6.1)),
    ]
    out = write_recorded_case(case, session.used, tmp_path / "session.yaml", case.seed)
    recorded = load_testcases(out)[0]
    assert recorded.seed == case.seed and recorded.id == "live-station-session"
    assert [e.name for e in recorded.events][-6:] == [
        "freeze_hipap", "move", "more_current", "lose_thruster", "move_2", "operator_end",
    ]  # fmt: skip
    replay, _ = _run(recorded)
    assert replay.ended_by == live.ended_by
    pd.testing.assert_frame_equal(live.log, replay.log, check_exact=True)
    assert replay.events == live.events
    # the actions did act: the setpoint moved, the thruster failed, the current changed
    last = live.log.iloc[-1]
    assert last["cmd.setpoint.north"] == 2.0  # the second move: declared values
    assert last["thruster.1.failed"] == 1.0
    assert last["env.current.speed"] == pytest.approx(0.3)


def test_requests_are_checked_before_they_are_queued() -> None:
    case = _case(1.0)
    sim = build_simulation(case, case.seed).simulation
    session = LiveSession(case, sim, FAST)
    with pytest.raises(RequestError, match="not a manual action"):
        session.submit("power_trip", {})
    with pytest.raises(RequestError, match="not an editable field"):
        session.submit("freeze_hipap", {"sensor": "gps"})
    with pytest.raises(RequestError, match=r"setpoint\.north"):
        session.submit("move", {"setpoint.north": "north"})
    with pytest.raises(RequestError, match="unknown control"):
        session.control("rm -rf")
    assert session.control_period(sim) == []  # nothing was queued


def test_pause_holds_a_lockstep_run_until_resume() -> None:
    case = _case(1.0)
    sim = build_simulation(case, case.seed).simulation
    session = LiveSession(case, sim, LiveOptions(rate=float("inf"), paused=True))
    sim.observer = session
    threading.Timer(0.5, session.control, ("resume",)).start()
    t0 = time.monotonic()
    sim.run()
    assert time.monotonic() - t0 >= 0.5
    assert session.rows == 11


def test_the_pace_holds_simulated_time_to_the_wall_clock() -> None:
    case = _case(1.0)
    sim = build_simulation(case, case.seed).simulation
    sim.observer = LiveSession(case, sim, LiveOptions(rate=2.0))
    t0 = time.monotonic()
    sim.run()
    assert time.monotonic() - t0 >= 0.45  # 1 s simulated at 2x real time: 0.5 s, less a period
