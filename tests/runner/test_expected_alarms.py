"""Which alarms a record says were expected: only those a criterion asserts to be raised. An
alarm a criterion requires to stay off must not show as "expected but not raised"."""

from __future__ import annotations

from hilbench.report.views import alarm_row
from hilbench.runner.execute import expects_raised
from hilbench.runner.record import AlarmRecord, CriterionResult

KEPT_OFF = "always(not (cs.alarm.thruster_failure_1 or cs.alarm.thruster_failure_4))"


def test_raised_is_expected() -> None:
    assert expects_raised(
        ["raised(cs.alarm.hipap_lost, within=5 s, after=hipap_out)"], "hipap_lost"
    )
    assert expects_raised(["x < 1 m", "raised( cs.alarm.hipap_lost, within=5 s)"], "hipap_lost")


def test_named_but_not_asserted_raised_is_not_expected() -> None:
    assert not expects_raised([KEPT_OFF], "thruster_failure_1")
    assert not expects_raised(["max(cs.alarm.ekf_velocity_lost) < 0.5"], "ekf_velocity_lost")
    assert not expects_raised(["not raised(cs.alarm.hipap_lost, within=5 s)"], "hipap_lost")
    assert not expects_raised(["raised(cs.alarm.hipap_lost_2, within=5 s)"], "hipap_lost")


def test_an_alarm_kept_off_reads_as_asserted_by_its_passing_criterion() -> None:
    alarm = AlarmRecord(name="thruster_failure_1", expected=None)
    kept = CriterionResult(name="no false thruster alarm", expression=KEPT_OFF, verdict="pass")
    row = alarm_row(alarm, [kept])
    assert row.ok and "expected but not raised" not in row.assessment
    assert "no false thruster alarm (pass)" in row.assessment
