"""Loading: every kind of mistake is reported at its file:line:column, all at once."""

from pathlib import Path

import pytest

from hilbench.scenario.loader import load_testcases, validate_paths
from hilbench.yamlload import InputError

GOOD = """\
vessel: minerva
duration: 60
events:
  - {name: fault, at: 10, power: trip}
criteria:
  - name: depth
    expect: max(abs(truth.down - 100)) < 1 m
"""


def problems(tmp_path: Path, text: str, name: str = "case.yaml") -> list[str]:
    f = tmp_path / name
    f.write_text(text)
    return [str(p).replace(str(tmp_path) + "/", "") for p in validate_paths([tmp_path])]


def test_a_good_case_loads(tmp_path: Path) -> None:
    (tmp_path / "sk.yaml").write_text(GOOD)
    [case] = load_testcases(tmp_path / "sk.yaml")
    assert case.id == "sk" and case.duration == 60 and case.source == str(tmp_path / "sk.yaml")
    assert case.events[0].action == "power" and case.events[0].action_spec == "trip"
    assert case.model_dump(mode="json")["criteria"][0]["expect"].startswith("max(")


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        # unknown key: at the key
        (("duration: 60", "duration: 60\nduraton: 5"), "case.yaml:3:1: duraton: unknown key"),
        # wrong type
        (("duration: 60", "duration: [60]"), "case.yaml:2:11: duration: "),
        # bad range
        (("duration: 60", "duration: -1"), "case.yaml:2:11: duration: Input should be greater"),
        # bad unit in a field
        (("duration: 60", "duration: 60 m"), "case.yaml:2:11: duration: unit 'm' is a length"),
        (("duration: 60", "duration: 1 fortnight"), "unknown unit 'fortnight'"),
        # bad unit in an expression: at its column
        (("< 1 m", "< 1 furlong"), "case.yaml:7:44: criteria[0].expect: unknown unit 'furlong'"),
        # bad syntax in an expression, at its column (12 + 1 + offset 28 of the second '<')
        (("< 1 m", "<< 1 m"), "case.yaml:7:41: criteria[0].expect: expected a number"),
        # unknown event in after:
        (
            ("< 1 m\n", "< 1 m\n    after: falut + 5 s\n"),
            "case.yaml:8:12: criteria[0].after: unknown event 'falut'; the test case's events "
            "are fault; did you mean fault?",
        ),
        # an unknown event in raised(after=...)
        (
            ("max(abs(truth.down - 100)) < 1 m", '"raised(cs.alarm.power, within=1 s, after=x)"'),
            "case.yaml:7:55: criteria[0].expect: unknown event 'x'",
        ),
        # a discriminated union: the wrong model
        (("duration: 60", "duration: 60\nenvironment: {current: {model: tidal}}"), "case.yaml:3:"),
        # an event with two actions
        (("power: trip}", "power: trip, end: true}"), "case.yaml:4:5: events[0]: give exactly one"),
        # a value that fits no member of a union: one problem, not one per member
        (
            ("< 1 m\n", "< 1 m\n    marginal: [1]\n"),
            "case.yaml:8:15: criteria[0].marginal: expected a number or text",
        ),
        # a fixture is a name or a mapping
        (("vessel: minerva", "vessel: [minerva]"), "case.yaml:1:9: vessel: expected a fixture"),
        # the YAML itself
        (("duration: 60", "duration: [60"), "case.yaml:3:"),
    ],
)
def test_mistakes_are_positioned(tmp_path: Path, edit: tuple[str, str], expected: str) -> None:
    old, new = edit
    assert old in GOOD
    found = problems(tmp_path, GOOD.replace(old, new, 1))
    assert any(p.startswith(expected) or expected in p for p in found), found


def test_all_problems_are_reported_together(tmp_path: Path) -> None:
    text = GOOD.replace("duration: 60", "duration: -1\ncolour: red").replace("< 1 m", "< 1 x")
    found = problems(tmp_path, text)
    assert [p.split(":")[1] for p in found] == ["2", "3", "8"]
    with pytest.raises(InputError) as err:
        load_testcases(tmp_path)
    assert len(err.value.problems) == 3


def test_quoted_expressions_count_the_quote(tmp_path: Path) -> None:
    text = GOOD.replace("max(abs(truth.down - 100)) < 1 m", '"max(abs(truth.down - 100)) <<"')
    [p] = problems(tmp_path, text)
    assert p.startswith("case.yaml:7:42: ")  # quote at 13, the second '<' 28 after it


def test_duplicate_ids_name_the_first(tmp_path: Path) -> None:
    (tmp_path / "a.yaml").write_text("id: same\n" + GOOD)
    (tmp_path / "b.yaml").write_text("id: same\n" + GOOD)
    found = problems(tmp_path, "id: other\n" + GOOD, "c.yaml")
    assert found == ["b.yaml:1:5: id: duplicate test id 'same'; first in a.yaml:1"]


def test_missing_path_and_bad_top_level(tmp_path: Path) -> None:
    assert [str(p) for p in validate_paths([tmp_path / "nope"])] == [
        f"{tmp_path}/nope: no such file or directory"
    ]
    assert problems(tmp_path, "- a\n- b\n") == [
        "case.yaml:1:1: a test case is a mapping of keys (key: value)"
    ]


def test_bases_are_skipped_when_collecting(tmp_path: Path) -> None:
    (tmp_path / "_base.yaml").write_text("duration: 5\n")  # no vessel: not a test case
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "z.yaml").write_text("extends: ../_base.yaml\nvessel: minerva\n")
    (tmp_path / "a.yaml").write_text(GOOD)
    assert [c.id for c in load_testcases(tmp_path)] == ["a", "z"]


def test_signals_are_checked_when_known(tmp_path: Path) -> None:
    from hilbench.scenario.checks import validate_signals

    text = GOOD.replace(
        "events:\n", "events:\n  - name: lost\n    when: sensr.hipap.valid < 0.5\n    end: true\n"
    )
    (tmp_path / "s.yaml").write_text(text)
    [case] = load_testcases(tmp_path / "s.yaml")
    found = [str(p) for p in validate_signals(case, {"truth.down", "sensor.hipap.valid"})]
    assert found == [
        f"{tmp_path}/s.yaml:5:11: events[0].when: unknown signal 'sensr.hipap.valid'; "
        "did you mean sensor.hipap.valid?"
    ]
    assert validate_signals(case, {"truth.down"}) != []
    assert validate_signals(case, {"truth.down", "sensr.hipap.valid"}) == []


def test_fixture_sensor_and_thruster_names_are_checked_when_known(tmp_path: Path) -> None:
    from hilbench.scenario.checks import validate_references

    text = GOOD.replace("vessel: minerva", "vessel: minera").replace(
        "power: trip}", "thruster_failure: {thruster: '6', mode: loss}}"
    )
    (tmp_path / "r.yaml").write_text(text)
    [case] = load_testcases(tmp_path / "r.yaml")
    found = [
        str(p).replace(str(tmp_path) + "/", "")
        for p in validate_references(
            case, vessels={"minerva", "sf30k"}, thrusters={"1", "2", "3", "4", "5"}
        )
    ]
    assert found == [
        "r.yaml:1:9: vessel.fixture: unknown vessel 'minera'; known vessels are minerva, sf30k;"
        " did you mean minerva?",
        "r.yaml:4:56: events[0].thruster_failure.thruster: unknown thruster '6'; known "
        "thrusters are 1, 2, 3, 4, 5",
    ]
    assert validate_references(case) == []


@pytest.mark.parametrize(
    ("criterion", "expected"),
    [
        (
            "{name: a, expect: 'raised(cs.alarm.x, within=5 s, after=fault)', unit: deg}",
            "case.yaml:8:76: criteria[1].unit: this criterion measures a time; 'deg' is not a "
            "unit of time",
        ),
        (
            "{name: a, expect: 'raised(cs.alarm.x, within=5 s, after=fault)', marginal: 2 m}",
            "case.yaml:8:80: criteria[1].marginal: 'm' is not a unit of time",
        ),
        (
            "{name: a, expect: 'max(truth.yaw) < 5 deg', unit: deg, marginal: 6}",
            "case.yaml:8:70: criteria[1].marginal: the marginal band starts on the passing side:"
            " below 5 deg",
        ),
        (
            "{name: a, expect: 'max(truth.yaw) < 5 deg', unit: deg, marginal: 4 m}",
            "case.yaml:8:70: criteria[1].marginal: 'm' is not a unit of angle",
        ),
    ],
)
def test_units_of_criteria_fit_what_they_measure(
    tmp_path: Path, criterion: str, expected: str
) -> None:
    assert problems(tmp_path, GOOD + f"  - {criterion}\n") == [expected]


def test_window_lengths_and_orders_are_checked_at_load(tmp_path: Path) -> None:
    text = GOOD.replace("< 1 m\n", "< 1 m\n    after: fault\n    within: -5 s\n")
    assert problems(tmp_path, text) == [
        "case.yaml:9:13: criteria[0].within: Input should be greater than 0"
    ]
    text = GOOD.replace("< 1 m\n", "< 1 m\n    during: [60, 10]\n")
    assert problems(tmp_path, text) == [
        "case.yaml:6:5: criteria[0]: during: [start, end] ends before it starts"
    ]


@pytest.mark.parametrize(
    ("expect", "where"),
    [
        # folded block: the second '<' is on its second line, at index 17
        ("expect: >-\n      max(abs(truth.down\n        - 100)) << 1 m\n", "9:18"),
        # literal block
        ("expect: |\n      max(abs(truth.down - 100))\n      << 1 m\n", "9:8"),
        # a plain scalar over two lines
        ("expect: max(abs(truth.down - 100))\n      << 1 m\n", "8:8"),
    ],
)
def test_multiline_expressions_are_positioned(tmp_path: Path, expect: str, where: str) -> None:
    text = GOOD.replace("expect: max(abs(truth.down - 100)) < 1 m\n", expect)
    [p] = problems(tmp_path, text)
    assert p.startswith(f"case.yaml:{where}: criteria[0].expect: expected a number"), p


def test_times_past_the_end_of_the_test_are_refused(tmp_path: Path) -> None:
    text = GOOD.replace("at: 10", "at: 70").replace("< 1 m\n", "< 1 m\n    during: [61, 80]\n")
    assert problems(tmp_path, text) == [
        "case.yaml:4:23: events[0].at: at 70 s, after the end of the test (60 s)",
        "case.yaml:8:14: criteria[0].during[0]: the window starts after the end of the test (60 s)",
    ]


def test_an_alias_bomb_is_refused_quickly(tmp_path: Path) -> None:
    # 9 levels of 10 aliases: 10^9 values from a 700-byte file
    lines = ['a0: &a0 ["x","x","x","x","x","x","x","x","x","x"]']
    for i in range(1, 9):
        lines.append(f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 10) + "]")
    found = problems(tmp_path, "\n".join(lines) + "\nvessel: minerva\nduration: 1\n")
    assert found == ["case.yaml: more than 200000 values (are aliases expanding?)"]


def test_deep_nesting_is_refused_not_a_traceback(tmp_path: Path) -> None:
    text = "a: " + "[" * 3000 + "]" * 3000 + "\nvessel: minerva\nduration: 1\n"
    assert problems(tmp_path, text) == ["case.yaml: YAML nested too deeply"]
