"""`matrix:` expansion (counts, ids, typed substitution) and `extends:` merging."""

from pathlib import Path

import pytest

from hilbench.scenario.loader import load_testcases, validate_paths

DATA = Path(__file__).parent / "data"


def found(tmp_path: Path, files: dict[str, str]) -> list[str]:
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    return [str(p).replace(str(tmp_path) + "/", "") for p in validate_paths([tmp_path])]


def test_matrix_gives_one_item_per_combination_in_order() -> None:
    cases = load_testcases(DATA / "thruster-loss.yaml")
    assert [c.id for c in cases] == [
        f"thruster-loss[thruster={th},seed={s}]" for th in ("1", "2", "3") for s in (1, 2)
    ]
    c = cases[3]  # thruster 2, seed 2
    assert c.seed == 2 and isinstance(c.seed, int)  # "${seed}" alone keeps the int
    assert c.events[1].thruster_failure is not None
    assert c.events[1].thruster_failure.thruster == "2"
    assert c.title == "Loss of thruster 2" and c.fmea == ["FMEA-T-2"]
    assert c.criteria[0].expect == "raised(cs.alarm.thruster_2, within=5 s, after=thruster_loss)"
    assert c.parameters == {"thruster": "2", "seed": 2}
    assert "matrix" not in c.model_dump(exclude_none=True)


def test_extends_merges_mappings_and_replaces_lists() -> None:
    [base_like, *_] = load_testcases(DATA / "thruster-loss.yaml")
    # from the base: vessel, current, initial state, duration, tags
    assert base_like.vessel.fixture == "minerva" and base_like.duration == 120
    assert base_like.environment.current is not None
    assert base_like.environment.current.speed == 0.3
    assert base_like.initial.depth == 100 and base_like.tags == ["dp", "station_keeping"]
    # the child's lists replace the base's: three events, two criteria
    assert [e.name for e in base_like.events] == ["dp_on", "thruster_loss", "hipap_freeze"]
    assert [c.name for c in base_like.criteria] == ["alarm", "heading held"]
    assert base_like.category == "failure"


def test_extends_deep_merge_keeps_sibling_keys(tmp_path: Path) -> None:
    found(
        tmp_path,
        {
            "_base.yaml": "vessel: {fixture: minerva, overrides: {mass: 1, volume: 2}}\n"
            "duration: 10\nenvironment: {seabed: {depth: 300, slope: 2}}\n",
            "child.yaml": "extends: _base.yaml\nvessel: {overrides: {mass: 5}}\n"
            "environment: {seabed: {depth: 50}}\n",
        },
    )
    [c] = load_testcases(tmp_path / "child.yaml")
    assert c.vessel.overrides == {"mass": 5, "volume": 2}
    assert (c.environment.seabed.depth, c.environment.seabed.slope) == (50, 2)


def test_errors_in_a_base_point_into_the_base(tmp_path: Path) -> None:
    problems = found(
        tmp_path,
        {
            "_base.yaml": "vessel: minerva\nduration: 10\ninitial: {heading: north}\n",
            "child.yaml": "extends: _base.yaml\nseed: 3\n",
        },
    )
    assert len(problems) == 1 and problems[0].startswith("_base.yaml:3:20: initial.heading: ")


def test_extends_cycle_and_missing_base(tmp_path: Path) -> None:
    problems = found(
        tmp_path,
        {
            "a.yaml": "extends: b.yaml\nvessel: minerva\nduration: 1\n",
            "b.yaml": "extends: a.yaml\n",
            "c.yaml": "vessel: minerva\nduration: 1\nextends: missing.yaml\n",
        },
    )
    assert "a.yaml:1:10: extends: extends cycle: b.yaml -> a.yaml -> b.yaml" in problems
    assert "b.yaml:1:10: extends: extends cycle: a.yaml -> b.yaml -> a.yaml" in problems
    assert "c.yaml:3:10: extends: base test case not found: missing.yaml" in problems


@pytest.mark.parametrize(
    ("matrix", "expected"),
    [
        ("matrix: {}", "case.yaml:3:9: matrix: the matrix expands to nothing (no parameters)"),
        (
            "matrix: {seed: [1], th: []}",
            "case.yaml:3:25: matrix.th: the matrix expands to nothing (th has no values)",
        ),
        (
            "matrix: {seed: 3}",
            "case.yaml:3:16: matrix.seed: expected a list of values, or {from: thrusters|sensors,"
            " ...}",
        ),
        (
            "matrix: {seed: [1, 1]}",
            "case.yaml:3:16: matrix.seed: values repeat: items would share an id",
        ),
        (
            "matrix: {seed: [1, 2], th: [a]}",
            "case.yaml:3:24: matrix.th: 'th' is not used; write ${th} where it goes",
        ),
    ],
)
def test_bad_matrices(tmp_path: Path, matrix: str, expected: str) -> None:
    text = f"vessel: minerva\nduration: 1\n{matrix}\nseed: ${{seed}}\n"
    assert found(tmp_path, {"case.yaml": text}) == [expected]


def test_unknown_placeholder(tmp_path: Path) -> None:
    text = "vessel: minerva\nduration: 1\ntitle: thruster ${thrster}\n"
    assert found(tmp_path, {"case.yaml": text}) == [
        "case.yaml:3:8: title: unknown placeholder ${thrster}; matrix parameters: none: "
        "the test case has no matrix"
    ]
    text = "vessel: minerva\nduration: 1\ntitle: costs $${x}\n"
    [c] = load_testcases(_write(tmp_path / "d" / "e.yaml", text))
    assert c.title == "costs ${x}"


def test_a_problem_of_some_items_says_so(tmp_path: Path) -> None:
    text = "vessel: minerva\nmatrix: {d: [1, -1, -2]}\nduration: ${d}\n"
    assert found(tmp_path, {"case.yaml": text}) == [
        "case.yaml:3:11: duration: Input should be greater than 0 (in 2 matrix item(s))"
    ]


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_extends_replaces_a_block_that_chooses_another_alternative(tmp_path: Path) -> None:
    found(
        tmp_path,
        {
            "_base.yaml": "vessel: minerva\nduration: 10\ncontrol: {reference: {gain: 1}}\n"
            "environment: {current: {model: gauss_markov, speed: 0.2, mu: 0.1}}\n",
            "child.yaml": "extends: _base.yaml\nvessel: {overrides: {mass: 2}}\n"
            "control: {module: 'my.dp:DP'}\n"
            "environment: {current: {model: constant, speed: 0.5}}\n",
        },
    )
    [c] = load_testcases(tmp_path / "child.yaml")
    assert (c.vessel.fixture, c.vessel.overrides) == ("minerva", {"mass": 2})
    assert c.control.kind == "module" and c.control.reference is None
    assert c.environment.current is not None and c.environment.current.model == "constant"


def test_extends_merges_a_control_block_of_the_same_kind(tmp_path: Path) -> None:
    found(
        tmp_path,
        {
            "_base.yaml": "vessel: minerva\nduration: 10\n"
            "control: {reference: {controller: {anti_windup: true}, observer: {q: 1}}}\n",
            "child.yaml": "extends: _base.yaml\n"
            "control: {reference: {controller: {bandwidth: [0.2, 0.2, 0.2, 0.5]}}}\n",
        },
    )
    [c] = load_testcases(tmp_path / "child.yaml")
    assert c.control.kind == "reference"
    assert c.control.reference == {
        "controller": {"anti_windup": True, "bandwidth": [0.2, 0.2, 0.2, 0.5]},
        "observer": {"q": 1},
    }
