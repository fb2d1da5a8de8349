from pathlib import Path

import pytest

from hilbench.control.contract import ControlSystem
from hilbench.qualify import MUTANTS, mutant_by_id
from hilbench.qualify.table import Qualification, write_html


def test_the_library_holds_at_least_25_distinct_mutants_each_a_control_system() -> None:
    assert len(MUTANTS) >= 25
    assert len({m.id for m in MUTANTS}) == len(MUTANTS)
    for m in MUTANTS:
        assert isinstance(m.build(), ControlSystem)
        module, _, name = m.class_path.partition(":")
        assert getattr(__import__(module, fromlist=[name]), name) is m.cls
    with pytest.raises(KeyError, match="unknown mutant 'nope'"):
        mutant_by_id("nope")


def test_score_gaps_and_weak_tests_follow_the_matrix(tmp_path: Path) -> None:
    q = Qualification(items=["a", "b", "c"])
    q.add("m1", "caught by a", {"a": "failed", "b": "passed", "c": "passed"})
    q.add("m2", "caught by a and b", {"a": "error", "b": "failed", "c": "passed"})
    q.add("m3", "<script>alert(1)</script>", {"a": "passed", "b": "passed", "c": "passed"})
    assert (q.caught, q.total) == (2, 3)
    assert q.catchers("m2") == ["a", "b"]
    assert q.uncaught() == ["m3"] and q.weak_tests() == ["c"]
    html = write_html(q, tmp_path / "q.html").read_text()
    assert "<script>alert" not in html and "&lt;script&gt;" in html


def test_a_mutant_caught_at_one_seed_only_is_a_gap_not_a_catch() -> None:
    q = Qualification(items=["a", "b"])
    q.add("m1", "lucky", {"a": "failed", "b": "passed"}, seed="case")
    q.add("m1", "lucky", {"a": "passed", "b": "passed"}, seed="101")
    q.add("m2", "solid", {"a": "failed", "b": "passed"}, seed="case")
    q.add("m2", "solid", {"a": "passed", "b": "error"}, seed="101")
    assert (q.caught, q.total) == (1, 2)
    assert q.uncaught() == ["m1"] and q.seed_dependent() == ["m1"]
    assert q.catchers("m2") == ["a", "b"] and q.seeds == ["case", "101"]


def test_a_catch_within_ten_percent_of_every_limit_is_marginal() -> None:
    q = Qualification(items=["a", "b"])
    # 3.06 m against 3 m: 2 % past the limit
    q.add("near", "", {"a": "failed", "b": "passed"}, margins={"a": 0.02})
    q.add("far", "", {"a": "failed", "b": "failed"}, margins={"a": 0.02, "b": 0.5})
    q.add("decisive", "", {"a": "failed", "b": "passed"}, margins={"a": None})
    q.add("crash", "", {"a": "error", "b": "passed"})
    assert q.marginal() == ["near"]
    assert q.to_dict()["score"] == {"caught": 4, "total": 4, "marginal": 1, "marginal_share": 0.10}
