"""Campaign files, points, paths, searches and statistics: no simulation here."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hilbench.campaign.paths import PathError, parse_path, set_path
from hilbench.campaign.search import Bisection
from hilbench.campaign.space import make_sample, points, template_doc, validate_sample
from hilbench.campaign.spec import Search, load_campaign
from hilbench.campaign.stats import clopper_pearson, spearman, wilson
from hilbench.yamlload import InputError
from tests.campaign.conftest import DATA


def write(tmp_path: Path, text: str) -> Path:
    (tmp_path / "hold.yaml").write_text((DATA / "hold.yaml").read_text())
    path = tmp_path / "c.yaml"
    path.write_text(text)
    return path


def problems(path: Path) -> str:
    with pytest.raises(InputError) as err:
        c = load_campaign(path)
        plan_check(c)
    return str(err.value)


def plan_check(c: object) -> None:
    from hilbench.campaign.run import Plan

    template = template_doc(c)  # type: ignore[arg-type]
    Plan(c, template, points(c)).check()  # type: ignore[arg-type]


BASE = """\
id: t
template: hold.yaml
parameters:
  speed: {set: [environment.current.speed]}
"""


def test_unknown_parameter_is_named_at_its_line(tmp_path: Path) -> None:
    text = problems(write(tmp_path, BASE + "grid:\n  speed: [0.1]\n  sped: [1]\n"))
    assert f"{tmp_path / 'c.yaml'}:7:3: grid.sped: unknown parameter 'sped'" in text
    assert "declared parameters: speed" in text


def test_unknown_key_and_bad_path_and_missing_template(tmp_path: Path) -> None:
    text = problems(write(tmp_path, BASE.replace("speed]}", "speed]}\n  x: {set: ['a..b']}")
                          + "grid: {speed: [1], x: [1]}\nsamples: 3\n"))  # fmt: skip
    assert "c.yaml:7:1: samples: unknown key" in text
    assert "parameters.x.set" in text and "'a..b'" in text
    text = problems(write(tmp_path, BASE.replace("hold.yaml", "nope.yaml") + "grid: {speed: [1]}"))
    assert "c.yaml:2:11: template: no such test case" in text


def test_a_value_the_test_case_refuses_names_the_parameter_value(tmp_path: Path) -> None:
    text = problems(write(tmp_path, BASE + "grid: {speed: [0.1, fast]}\n"))
    # located in the template (where the value goes), with the campaign's value named
    assert "hold.yaml" in text and "environment.current" in text and "speed=fast" in text


def test_each_parameter_is_sampled_exactly_once(tmp_path: Path) -> None:
    mc = "monte_carlo: {samples: 2, draws: {speed: {uniform: [0, 1]}}}\n"
    text = problems(write(tmp_path, BASE + "grid: {speed: [1]}\n" + mc))
    assert "sampled in more than one place" in text
    text = problems(write(tmp_path, BASE + "grid: {}\n"))
    assert "'speed' is declared but neither on the grid, drawn nor searched" in text


def test_dotted_paths_set_index_and_append() -> None:
    data: dict = {"events": [{"at": 0}], "environment": {"current": {"speed": 0.1}}}
    set_path(data, parse_path("environment.current.speed"), 0.4)
    set_path(data, parse_path("events[0].at"), 5)
    set_path(data, parse_path("events[+]"), {"at": 9})
    set_path(data, parse_path("events[+]"), None)  # none: nothing appended
    set_path(data, parse_path("sensors.overrides.hipap.noise"), 2)
    assert data["environment"]["current"]["speed"] == 0.4
    assert data["events"] == [{"at": 5}, {"at": 9}]
    assert data["sensors"] == {"overrides": {"hipap": {"noise": 2}}}
    with pytest.raises(PathError, match=r"no element \[3\]"):
        set_path(data, parse_path("events[3].at"), 1)
    with pytest.raises(PathError):
        parse_path("events[+].at")


def test_latin_hypercube_is_stratified_and_reproducible(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "  seed: {set: [seed]}\nlatin_hypercube:\n  samples: 20\n"
                 "  ranges: {speed: [0.2, 0.6], seed: [0, 100]}\n  integer: [seed]\n")  # fmt: skip
    c = load_campaign(path)
    pts = points(c)
    assert pts == points(load_campaign(path))  # the same file, the same samples
    speeds = np.array([p["speed"] for p in pts])
    # a Latin hypercube puts exactly one of n samples in each of n equal strata
    strata = np.floor((speeds - 0.2) / 0.4 * 20).astype(int)
    assert sorted(strata) == list(range(20))
    assert all(isinstance(p["seed"], int) and 0 <= p["seed"] <= 100 for p in pts)


def test_grid_range_and_sample_key_depend_on_content_only(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "  seed: {set: [seed]}\n"
                 "grid: {speed: {from: 0.1, to: 0.5, step: 0.1}, seed: [1, 2]}\n")  # fmt: skip
    c = load_campaign(path)
    pts = points(c)
    assert [p["speed"] for p in pts[::2]] == [0.1, 0.2, 0.3, 0.4, 0.5]
    t = template_doc(c)
    a, b = make_sample(c, t, pts[0], 0, None), make_sample(c, t, pts[0], 7, None)
    assert a.key == b.key  # where it sits in the space does not change what it is
    assert make_sample(c, t, pts[1], 1, None).key != a.key  # another seed: another sample
    # 1 and 1.0 are one value to a float field: one sample
    one = make_sample(c, t, {"speed": 1, "seed": 1}, 0, None)
    assert make_sample(c, t, {"speed": 1.0, "seed": 1}, 0, None).key == one.key
    case = validate_sample(c, t, a)
    assert case.environment.current.speed == pytest.approx(0.1) and case.seed == 1


def threshold_search(limit: float, low: float = 0.0, high: float = 1.0, tol: float = 0.01):
    b = Bisection(0, {}, Search(parameter="x", low=low, high=high, tolerance=tol))
    while (v := b.next_value()) is not None:
        b.record(v, v <= limit)
    return b


@pytest.mark.parametrize("limit", [0.0, 0.123, 0.5, 0.77, 0.999])
def test_bisection_brackets_the_limit_within_the_tolerance(limit: float) -> None:
    b = threshold_search(limit)
    assert b.outcome == "within"
    assert b.lo is not None and b.hi is not None
    assert b.lo <= limit < b.hi and b.hi - b.lo <= 0.01
    assert len(b.probes) <= 1 + math.ceil(math.log2(1.0 / 0.01)) + 1


def test_bisection_outside_the_bracket_says_so() -> None:
    below = threshold_search(-1.0)
    assert below.outcome == "below_range" and below.lo is None and len(below.probes) == 1
    above = threshold_search(2.0)
    assert above.outcome == "above_range" and above.lo == 1.0 and above.hi is None


def test_wilson_and_clopper_pearson_match_their_closed_forms() -> None:
    # k = 0: Wilson's upper bound is z^2 / (n + z^2); Clopper-Pearson's 1 - (alpha/2)^(1/n)
    z = 1.959963984540054
    assert wilson(0, 10) == (0.0, pytest.approx(z * z / (10 + z * z)))
    assert clopper_pearson(0, 10)[1] == pytest.approx(1 - 0.025 ** (1 / 10))
    assert clopper_pearson(10, 10)[0] == pytest.approx(0.025 ** (1 / 10))
    lo, hi = wilson(50, 100)
    assert lo == pytest.approx(1 - hi) and 0.40 < lo < 0.41  # symmetric about 1/2
    assert clopper_pearson(50, 100)[0] < lo  # the exact interval is the wider


def test_spearman_sees_monotonic_dependence() -> None:
    x = np.linspace(0, 1, 20)
    assert spearman(x, np.exp(5 * x)) == pytest.approx(1.0)
    assert spearman(x, -(x**3)) == pytest.approx(-1.0)
    assert spearman(x, np.ones(20)) is None
