"""Comparing two runs: a known change is found, ranked and gated on."""

from __future__ import annotations

from pathlib import Path

import pytest
from report_synthetic import criterion, item, write_run

from hilbench.report.compare import UnrelatedRunsError, compare_main, compare_runs


def two_runs(
    tmp_path: Path, b_position_error: float, b_status: str = "passed"
) -> tuple[Path, Path]:
    def items(pos: float, status: str, verdict: str) -> list:  # type: ignore[type-arg]
        return [
            item(
                "hold",
                status,
                [
                    criterion("position error", pos, 2.0, verdict),
                    criterion("heading error", 1.0, 5.0, "pass", unit="deg"),
                ],
                log_file=None,
            ),
            item(
                "steady", "passed", [criterion("position error", 0.5, 2.0, "pass")], log_file=None
            ),
        ]

    verdict_b = "fail" if b_position_error > 2.0 else "pass"
    a = write_run(tmp_path / "a", items(1.0, "passed", "pass"), run_id="run-a")
    b = write_run(tmp_path / "b", items(b_position_error, b_status, verdict_b), run_id="run-b")
    return a, b


def test_a_worse_criterion_is_ranked_first_with_its_change_relative_to_the_limit(
    tmp_path: Path,
) -> None:
    a, b = two_runs(tmp_path, b_position_error=1.6)
    comparison = compare_runs(a, b)
    worst = comparison.criteria[0]
    # (1.6 - 1.0) / 2.0 = 30 % of the limit more
    assert (worst.item_id, worst.name) == ("hold", "position error")
    assert worst.worse_pct == pytest.approx(30.0)
    assert worst.change_pct_of_a == pytest.approx(60.0)
    assert worst.regression
    assert comparison.regressions == 1
    unchanged = [c for c in comparison.criteria if c is not worst]
    assert all(c.worse_pct == pytest.approx(0.0) and not c.regression for c in unchanged)


def test_change_below_the_threshold_is_not_a_regression(tmp_path: Path) -> None:
    a, b = two_runs(tmp_path, b_position_error=1.06)  # 3 % of the limit
    assert compare_runs(a, b, threshold_pct=5.0).regressions == 0
    assert compare_runs(a, b, threshold_pct=2.0).regressions == 1


def test_status_change_is_reported_and_gates_with_fail_on_regression(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a, b = two_runs(tmp_path, b_position_error=2.6, b_status="failed")
    out = tmp_path / "cmp.html"
    assert compare_main([str(a), str(b), "--out", str(out)]) == 0  # reports, no gate
    assert compare_main([str(a), str(b), "--fail-on-regression", "--out", str(out)]) == 1
    console = capsys.readouterr().out
    assert "REGRESSION  hold: passed -> failed" in console
    assert "+80.0%" in console  # (2.6 - 1.0) / 2.0
    page = out.read_text(encoding="utf-8")
    assert "run-a" in page and "run-b" in page and "+80.0" in page


def test_identical_runs_pass_the_gate_and_nothing_is_written_into_the_runs(
    tmp_path: Path,
) -> None:
    a, b = two_runs(tmp_path, b_position_error=1.0)
    before = {p: p.stat().st_mtime_ns for d in (a, b) for p in d.rglob("*")}
    assert compare_main([str(a), str(b), "--fail-on-regression"]) == 0
    assert {p: p.stat().st_mtime_ns for d in (a, b) for p in d.rglob("*")} == before


def test_an_out_inside_a_run_directory_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a, b = two_runs(tmp_path, b_position_error=1.0)
    assert compare_main([str(a), str(b), "--out", str(b / "compare.html")]) == 2
    assert "archived evidence" in capsys.readouterr().err
    assert not (b / "compare.html").exists()


def test_unrelated_runs_are_refused_unless_forced(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a = write_run(
        tmp_path / "a",
        [item("x", "passed", [criterion("e", 1.0, 2.0, "pass")], log_file=None)],
        program_title="FAT of vessel A",
    )
    b = write_run(
        tmp_path / "b",
        [item("y", "passed", [criterion("e", 1.0, 2.0, "pass")], log_file=None)],
        program_title="Onboard test of vessel B",
    )
    with pytest.raises(UnrelatedRunsError) as refused:
        compare_runs(a, b)
    assert "different programs" in str(refused.value) and "no test item in common" in str(
        refused.value
    )
    out = tmp_path / "c.html"
    assert compare_main([str(a), str(b), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "not a regression pair" in err and "--force" in err and not out.exists()
    assert compare_main([str(a), str(b), "--force", "--out", str(out)]) == 0
    assert "WARNING (--force)" in capsys.readouterr().err
    assert "not a regression pair" in out.read_text(encoding="utf-8")


def test_a_retest_of_some_items_is_a_regression_pair(tmp_path: Path) -> None:
    crit = [criterion("e", 1.0, 2.0, "pass")]
    a = write_run(tmp_path / "a", [item(i, "passed", crit, log_file=None) for i in "xyz"])
    b = write_run(tmp_path / "b", [item("y", "passed", crit, log_file=None)])
    assert compare_runs(a, b).unrelated == []


def test_the_setup_diff_shows_a_changed_gain_before_the_metrics_with_units(
    tmp_path: Path,
) -> None:
    def run(folder: str, gain: float, error: float) -> Path:
        it = item("hold", "passed", [criterion("position error", error, 2.0, "pass")])
        it.setup["control_system"] = {"name": "ref", "parameters": {"kp_north": gain}}
        return write_run(tmp_path / folder, [it], run_id=folder)

    a, b = run("a", 0.3, 1.0), run("b", 0.45, 1.5)
    comparison = compare_runs(a, b)
    (gain,) = [d for d in comparison.setup if d.key.endswith("kp_north")]
    assert (gain.scope, gain.a, gain.b) == ("hold", "0.3", "0.45")
    out = tmp_path / "c.html"
    assert compare_main([str(a), str(b), "--out", str(out)]) == 0
    page = out.read_text(encoding="utf-8")
    assert page.index("kp_north") < page.index('id="criteria"')
    assert "1 m</td>" in page and "1.5 m</td>" in page  # units beside both runs' values
    assert "+25.0 %" in page  # (1.5 - 1.0) / 2.0, with its unit
    # the changed item's criterion signal of both runs, overlaid in one figure
    overlays = page.split('id="overlays"', 1)[1]
    assert overlays.count("<svg") == 1 and "run A against run B" in overlays


def test_at_least_criteria_get_worse_when_the_value_falls(tmp_path: Path) -> None:
    # a margin that must stay >= 10 %: falling from 40 to 25 uses 150 % more of the limit
    a = write_run(
        tmp_path / "a",
        [
            item(
                "m",
                "passed",
                [criterion("thrust margin", 40.0, 10.0, "pass", unit="%")],
                log_file=None,
            )
        ],
    )
    b = write_run(
        tmp_path / "b",
        [
            item(
                "m",
                "passed",
                [criterion("thrust margin", 25.0, 10.0, "pass", unit="%")],
                log_file=None,
            )
        ],
    )
    change = compare_runs(a, b).criteria[0]
    assert not change.at_most
    assert change.worse_pct == pytest.approx(150.0)


def test_removed_items_and_criteria_are_regressions(tmp_path: Path) -> None:
    a = write_run(
        tmp_path / "a",
        [
            item("x", "passed", [criterion("e", 1.0, 2.0, "pass")], log_file=None),
            item("y", "passed", [], log_file=None),
        ],
    )
    b = write_run(tmp_path / "b", [item("x", "passed", [], log_file=None)])
    comparison = compare_runs(a, b)
    assert [i.kind for i in comparison.items] == ["unchanged", "removed"]
    assert comparison.criteria[0].verdict_b is None and comparison.criteria[0].regression
    assert comparison.regressions == 2


def test_bad_run_directory_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a, _ = two_runs(tmp_path, 1.0)
    assert compare_main([str(a), str(tmp_path / "missing")]) == 2
    assert "not a directory" in capsys.readouterr().err
    assert compare_main([str(a), str(a), "--threshold", "-3"]) == 2


def test_comparison_page_escapes_strings_from_the_records(tmp_path: Path) -> None:
    evil = "<script>x</script>"
    a = write_run(
        tmp_path / "a",
        [item("i", "passed", [criterion(evil, 1.0, 2.0, "pass")], title=evil, log_file=None)],
    )
    out = tmp_path / "c.html"
    assert compare_main([str(a), str(a), "--out", str(out)]) == 0
    page = out.read_text(encoding="utf-8")
    assert "<script" not in page and "&lt;script&gt;x&lt;/script&gt;" in page


def test_the_hilbench_command_delegates_report_and_compare(tmp_path: Path) -> None:
    from hilbench.cli import main

    a, b = two_runs(tmp_path, b_position_error=2.6, b_status="failed")
    assert main(["report", str(b)]) == 0 and (b / "index.html").is_file()
    assert main(["compare", str(a), str(b), "--fail-on-regression"]) == 1
    assert main(["compare", str(a), str(a), "--fail-on-regression"]) == 0
    assert main(["report", str(tmp_path / "missing")]) == 2


def test_items_run_with_another_seed_are_named(tmp_path: Path) -> None:
    crit = [criterion("position error", 1.0, 2.0, "pass")]
    a = write_run(tmp_path / "a", [item("hold", "passed", crit, log_file=None)], run_id="run-a")
    b = write_run(
        tmp_path / "b", [item("hold", "passed", crit, log_file=None, seed=8)], run_id="run-b"
    )
    lines = compare_runs(a, b).summary_lines()
    assert any("NOTE: 1 item(s) ran with another seed than in run-a (hold)" in x for x in lines)
    assert not any("NOTE" in x for x in compare_runs(a, a).summary_lines())
