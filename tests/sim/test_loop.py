import numpy as np
import pandas as pd
import pytest
from sim_fakes import ConstantSurge, parts

from hilbench.control.contract import ControlOutput, ControlStatus, OperatorCommand
from hilbench.sim.events import ScheduledEvent, Trigger
from hilbench.sim.loop import Simulation, Timing


def simulation(control=None, events=None, duration=10.0) -> Simulation:  # type: ignore[no-untyped-def]
    timing = Timing(step=0.05, control_period=0.1, log_period=0.5, duration=duration)
    return Simulation(parts(control), timing, np.zeros(12), events or [])


def test_constant_thrust_integrates_to_the_kinematic_answer() -> None:
    # thrust 0.5 * 100 N on 100 kg: a = 0.5 m/s^2, x(10) = a t^2 / 2 = 25 m
    result = simulation().run()
    assert result.error is None and result.ended_by == "duration"
    assert result.log["t"].iloc[-1] == pytest.approx(10.0)
    assert result.log["truth.north"].iloc[-1] == pytest.approx(25.0, abs=1e-9)
    assert len(result.log) == 21  # rows at 0, 0.5, ..., 10


def test_measurements_arrive_after_their_latency_and_commands_reach_the_control_system() -> None:
    cs = ConstantSurge()
    cmd = OperatorCommand("setpoint", {"north": 5.0})
    ev = ScheduledEvent(
        "go", "command", Trigger(at=1.0), lambda sim, t: sim.send_command(cmd) or ""
    )
    result = simulation(cs, [ev]).run()
    arrivals = [(inp.t, m.t) for inp in cs.seen for m in inp.measurements]
    assert arrivals[0] == pytest.approx((0.5, 0.0))  # taken at 0, 0.5 s latency
    assert all(t_in - t_meas == pytest.approx(0.5) for t_in, t_meas in arrivals)
    got = [inp for inp in cs.seen if inp.commands]
    assert len(got) == 1 and got[0].t == pytest.approx(1.0) and got[0].commands[0] is cmd
    assert result.log.loc[result.log["t"] >= 1.0, "cmd.setpoint.north"].eq(5.0).all()
    assert [(e.name, e.t) for e in result.events] == [("go", 1.0)]


def test_alarm_raise_time_is_recorded_at_control_rate() -> None:
    result = simulation().run()
    (alarm,) = result.alarms
    assert alarm.name == "late" and alarm.raised == pytest.approx(2.0) and alarm.cleared is None


def test_condition_event_ends_the_run() -> None:
    ev = ScheduledEvent(
        "far",
        "end",
        Trigger(when=lambda v, t: v["truth.north"] > 4.0),
        lambda sim, t: sim.request_end("far") or "",
    )
    result = simulation(events=[ev]).run()
    # x = t^2 / 4 > 4 first at t = 4.0 + (log rows every 0.5 s): 4.5 s
    assert result.ended_by == "event:far" and result.end_time == pytest.approx(4.5)


def test_a_crashing_control_system_is_an_error_with_its_reason() -> None:
    result = simulation(ConstantSurge(crash_at=3.0)).run()
    assert result.error is not None and result.error.kind == "control"
    assert "ZeroDivisionError" in str(result.error) and result.error.t == pytest.approx(3.0)
    assert result.log["t"].iloc[-1] == pytest.approx(2.5)  # the log up to the crash is kept


def test_unknown_thruster_and_nan_commands_are_contract_errors() -> None:
    class Bad(ConstantSurge):
        def step(self, inp):  # type: ignore[no-untyped-def]
            out = super().step(inp)
            out.thruster_commands = {"9": 0.1} if inp.t < 1 else {"1": float("nan")}
            return out

    result = simulation(Bad()).run()
    assert str(result.error) == (
        "control error at t=0.000 s: control system sent commands for unknown thrusters '9' "
        "(the vessel's thrusters are '1')"
    )
    assert result.error is not None and result.error.kind == "control"


def test_a_broken_output_keeps_the_log_up_to_its_step() -> None:
    class NanAt1(ConstantSurge):
        def step(self, inp):  # type: ignore[no-untyped-def]
            out = super().step(inp)
            if inp.t >= 1.0 - 1e-9:
                out.thruster_commands = {"1": float("nan")}
            return out

    result = simulation(NanAt1()).run()
    assert result.error is not None and result.error.t == pytest.approx(1.0)
    assert str(result.error).endswith("thruster '1' command nan (float), not a finite number")
    assert result.log["t"].tolist() == [0.0, 0.5]  # the rows before it are kept


def test_system_exit_in_step_is_the_systems_error_keyboard_interrupt_is_not() -> None:
    class Exits(ConstantSurge):
        def step(self, inp):  # type: ignore[no-untyped-def]
            if inp.t >= 0.5:
                raise SystemExit(4)
            return super().step(inp)

    result = simulation(Exits()).run()
    assert str(result.error) == "control error at t=0.500 s: control system raised SystemExit: 4"
    assert isinstance(result.error.__cause__, SystemExit)  # its traceback goes to the record

    class Interrupted(ConstantSurge):
        def step(self, inp):  # type: ignore[no-untyped-def]
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        simulation(Interrupted()).run()


def test_same_parts_give_the_same_log() -> None:
    a, b = simulation().run().log, simulation().run().log
    assert a.equals(b)


def test_a_real_time_run_is_paced_by_the_wall_clock_and_logs_its_lateness() -> None:
    import time

    from hilbench.protocol.pacing import RealTimePacer

    sim = simulation(duration=1.0)
    sim.pacer = RealTimePacer(0.1)
    wall = time.perf_counter()
    result = sim.run()
    assert time.perf_counter() - wall >= 0.95  # 1 s of simulation took 1 s of wall time
    lateness = result.log["sim.lateness_ms"].to_numpy()[1:]
    assert (lateness >= 0).all() and np.isfinite(lateness).all()


def test_a_real_time_run_asked_for_priority_notes_its_scheduler_and_restores_it() -> None:
    import os

    from hilbench.protocol.pacing import RealTimePacer

    before = os.sched_getscheduler(0)
    sim = simulation(duration=0.3)
    sim.pacer = RealTimePacer(0.1, priority=5)
    result = sim.run()
    [note] = [e for e in result.events if e.kind == "pacing"]
    assert note.detail in ("SCHED_FIFO priority 5", "ordinary scheduler: SCHED_FIFO not permitted")
    assert os.sched_getscheduler(0) == before  # only the paced loop ran in the real-time class


class OverlappingControl:
    """A control system whose link `overlaps` (as a remote lockstep one's does): the loop
    hands it `meanwhile` and, without `when:` triggers, takes its status with settle(). Here
    in-process, recording what happened in which order."""

    overlaps = True

    def __init__(self, cs: ConstantSurge) -> None:
        self.cs, self.calls = cs, []  # type: list[tuple[str, float]]
        self._status, self._owed = None, None  # type: ignore[var-annotated]

    def reset(self, config) -> None:  # type: ignore[no-untyped-def]
        self.cs.reset(config)

    def step(self, inp, meanwhile=None, status_later=False):  # type: ignore[no-untyped-def]
        self.calls.append(("step", inp.t))
        if meanwhile is not None:
            meanwhile()
            self.calls.append(("meanwhile", inp.t))
        out = self.cs.step(inp)
        if status_later:
            self._owed = (inp.t, out.status)
            return ControlOutput(out.thruster_commands, self._status or ControlStatus())
        self._status = out.status
        return out

    def settle(self) -> ControlStatus:
        if self._owed is not None:
            self.calls.append(("settle", self._owed[0]))
            self._status, self._owed = self._owed[1], None
        return self._status or ControlStatus()


def _every_period(  # type: ignore[no-untyped-def]
    duration: float = 4.0, events=None, log_period: float = 0.05
) -> Simulation:
    timing = Timing(step=0.05, control_period=0.1, log_period=log_period, duration=duration)
    return Simulation(parts(), timing, np.zeros(12), events or [])


@pytest.mark.parametrize("log_period", [0.05, 0.1, 0.3])
def test_an_overlapping_control_system_gives_the_same_log_and_alarm_times(
    log_period: float,
) -> None:
    expected = _every_period(log_period=log_period).run()
    overlapped = _every_period(log_period=log_period)
    control = OverlappingControl(ConstantSurge())
    overlapped.parts.control = control
    got = overlapped.run()
    pd.testing.assert_frame_equal(got.log, expected.log, check_exact=True)
    assert got.alarms == expected.alarms and got.alarms[0].raised == pytest.approx(2.0)
    # each period's status is settled before the next period's step returns: in a log row
    # between them (0.05) or in that step's meanwhile (while the control system computes)
    order = [c for c in control.calls if c[0] != "meanwhile"]
    if log_period == 0.05:
        assert order[:4] == [("step", 0.0), ("settle", 0.0), ("step", 0.1), ("settle", 0.1)]
    else:
        assert order[:4] == [("step", 0.0), ("step", 0.1), ("settle", 0.0), ("step", 0.2)]
    assert ("meanwhile", 0.0) in control.calls and ("settle", 4.0) in control.calls


def test_a_bench_fault_while_the_control_system_steps_is_not_blamed_on_it() -> None:
    sim = _every_period(log_period=0.1)
    sim.parts.control = OverlappingControl(ConstantSurge())

    def broken_log_row() -> dict:  # type: ignore[type-arg]
        raise KeyError("sensor.pressure.depth")

    sim.parts.sensors.log_row = broken_log_row  # type: ignore[method-assign]
    with pytest.raises(KeyError, match=r"sensor\.pressure\.depth"):
        sim.run()


def test_after_an_error_the_pending_row_is_logged_with_the_last_status() -> None:
    class FailsToSettle(OverlappingControl):
        def settle(self) -> ControlStatus:
            if self._owed is not None and self._owed[0] >= 1.0:
                raise ConnectionResetError("peer gone")
            return super().settle()

    sim = _every_period(log_period=0.1)
    sim.parts.control = FailsToSettle(ConstantSurge())
    result = sim.run()
    assert result.error is not None and result.error.kind == "control"
    assert result.error.t == pytest.approx(1.0)  # the period whose status was lost
    assert result.log["t"].iloc[-1] == pytest.approx(1.0)  # its row logged all the same
    assert result.log["cs.alarm.late"].iloc[-1] == 0.0  # with the status of 0.9


def test_a_when_trigger_makes_the_status_come_with_its_telegram() -> None:
    ev = ScheduledEvent(
        "alarmed",
        "end",
        Trigger(when=lambda v, t: v["cs.alarm.late"] > 0.5),
        lambda sim, t: sim.request_end("alarmed") or "",
    )
    sim = _every_period(events=[ev])
    control = OverlappingControl(ConstantSurge())
    sim.parts.control = control
    result = sim.run()
    assert not any(kind == "settle" for kind, _ in control.calls)
    assert result.ended_by == "event:alarmed" and result.end_time == pytest.approx(2.0)
