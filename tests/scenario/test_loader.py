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
