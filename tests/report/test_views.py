"""View helpers: alarm assessment, setup flattening, anchors, seeds."""

from __future__ import annotations

from hilbench.report import views
from hilbench.runner.record import AlarmRecord, CriterionResult


def test_an_alarm_left_open_by_the_record_cites_the_criteria_that_assert_it() -> None:
    raised = AlarmRecord(name="sensor_frozen_imu", raised=31.9, cleared=None, expected=None)
    c = CriterionResult(
        name="frozen alarm within 10 s",
        expression="raised(cs.alarm.sensor_frozen_imu, within=10 s, after=imu_freeze)",
        verdict="pass",
    )
    other = CriterionResult(
        name="x", expression="raised(cs.alarm.sensor_frozen_imu_2)", verdict="fail"
    )
    row = views.alarm_row(raised, [c, other])
    assert row.assessment == "raised; asserted by frozen alarm within 10 s (pass)" and row.ok
    missing = AlarmRecord(name="hipap_lost", raised=None, cleared=None, expected=True)
    assert views.alarm_row(missing).assessment == "expected but not raised"
    assert not views.alarm_row(missing).ok


def test_setup_is_flattened_into_sections_with_bounded_rows() -> None:
    setup = {
        "link": "inprocess",
        "vessel": {"name": "minerva", "uncertainty": {"M_A": 1.07}},
        "environment": {"waves": None, "ship": {"path": []}},
    }
    sections = dict(views.setup_sections(setup))
    assert list(sections) == ["vessel", "environment", "link"]  # the usual order
    assert sections["vessel"] == [("name", "minerva"), ("uncertainty.M_A", "1.07")]
    assert sections["environment"] == [("waves", "—"), ("ship.path", "—")]
    assert sections["link"] == [("link", "inprocess")]
    assert len(views.flatten({str(i): i for i in range(500)})) == views.MAX_ROWS


def test_anchors_are_unique_and_html_safe() -> None:
    a = views.Anchors()
    first, second = a("item", 'x "y" <z>'), a("item", "x-y-z")
    assert first == "item-x-y-z" and second == "item-x-y-z-2"
    assert a("item", 'x "y" <z>') == first  # stable for the same key


def test_seeds_are_shown_as_ranges() -> None:
    assert views.seed_text([3, 1, 2, 7, 9, 8]) == "1-3, 7-9"
    assert views.seed_text([]) == "—"
