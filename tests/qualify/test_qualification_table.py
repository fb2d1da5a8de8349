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
