"""The findings register: a finding driven open -> fixed -> retest-passed -> closed across
two runs (the shared project of conftest.py), and the rules and the file handling alone."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from hilbench.findings import findings_main
from hilbench.findings.lifecycle import apply, propose
from hilbench.findings.model import Finding, Register
from hilbench.findings.store import load_register, write_register
from hilbench.runner.record import CriterionResult, ItemRecord, RunRecord
from hilbench.yamlload import InputError


def statuses(text: str) -> dict[str, str]:
    return {f["id"]: f["status"] for f in yaml.safe_load(text)["findings"]}


def test_a_finding_goes_open_fixed_retest_passed_closed_across_two_runs(project) -> None:
    assert project.codes == {"fat": 1, "fixed": 0, "retest": 0, "closed": 0}
    snaps = project.snapshots
    assert statuses(snaps["fat"]) == {"F-001": "open"}  # the mutant never raised the alarm
    assert statuses(snaps["fixed"]) == {"F-001": "fixed"}
    assert statuses(snaps["retest"]) == {"F-001": "retest-passed"}  # marked by the run
    assert statuses(snaps["closed"]) == {"F-001": "closed"}

    f = load_register(project.register).findings[0]
    assert (f.item, f.criterion) == ("tiny-hipap-lost", "hipap_lost alarm within 5 s")
    assert (f.raised_in, f.phase, f.verified_in) == ("fat", "FAT", "retest")
    assert f.severity == "major"  # FMEA-HIPAP-LOST's severity in fixtures/fmea
    assert (f.owner, f.fixed_in) == ("DP supplier", "4.2.2")
    assert "never raised" in f.evidence
    assert [(h.status, h.run) for h in f.history] == [
        ("open", "fat"),
        ("fixed", ""),
        ("retest-passed", "retest"),
        ("closed", ""),
    ]
    # the user's comment at the top survived four writes
    assert snaps["closed"].startswith("# Findings of the Minerva DP upgrade")
    # both runs wrote their proposals; the retest proposed the move the register made
    retest = yaml.safe_load((project.retest / "findings-proposed.yaml").read_text())
    assert [(c["id"], c["before"], c["after"]) for c in retest["changes"]] == [
        ("F-001", "fixed", "retest-passed")
    ]


def item(status: str, item_id: str = "case-a", fmea: tuple[str, ...] = ()) -> ItemRecord:
    crit = CriterionResult(
        name="position kept",
        expression="max(e) < 2 m",
        measured=2.6,
        limit=2.0,
        sense="<",
        unit="m",
        verdict="fail" if status == "failed" else "pass",
    )
    return ItemRecord(id=item_id, status=status, criteria=[crit], fmea=list(fmea))


def record(run_id: str, *items: ItemRecord, phase: str = "FAT") -> RunRecord:
    return RunRecord(
        run_id=run_id, started="2026-12-20T00:00:00+00:00", phase=phase, items=list(items)
    )


def test_rules_new_failure_retest_pass_retest_fail_and_applying_twice() -> None:
    reg = Register()
    p = propose(
        record("r1", item("failed", fmea=("FMEA-X",)), item("passed", "case-b")),
        reg,
        {"FMEA-X": "critical"},
    )
    assert [(f.id, f.item, f.severity, f.status) for f in p.new] == [
        ("F-001", "case-a", "critical", "open")
    ]
    reg, done = apply(reg, p)
    assert done.added == ["F-001"]
    again, done = apply(reg, p)  # the same run's proposals once more: nothing new
    assert again == reg and done.added == [] and done.skipped

    # still open and passing: no retest (the fix is not delivered), only a note
    p = propose(record("r2", item("passed")), reg)
    assert not p.changes and "while the finding is open" in p.notes[0]
    fixed = reg.model_copy(
        update={"findings": [reg.findings[0].model_copy(update={"status": "fixed"})]}
    )
    p = propose(record("r3", item("failed"), phase="retest"), fixed)
    assert [(c.before, c.after) for c in p.changes] == [("fixed", "open")] and not p.new
    p = propose(record("r4", item("passed"), phase="retest"), fixed)
    reg4, _ = apply(fixed, p)
    assert (reg4.findings[0].status, reg4.findings[0].verified_in) == ("retest-passed", "r4")


def test_closing_an_open_finding_is_refused_without_force(tmp_path: Path, capsys) -> None:
    path = tmp_path / "findings.yaml"
    write_register(path, Register(findings=[Finding(id="F-001", title="t", item="a")]))
    assert findings_main(["--file", str(path), "update", "F-001", "--status", "closed"]) == 2
    assert "open -> closed is not a move" in capsys.readouterr().err
    assert load_register(path).findings[0].status == "open"
    # closing needs the run that verified it, even with --force
    code = findings_main(["--file", str(path), "update", "F-001", "--status", "closed", "--force"])
    assert code == 2 and "verified_in" in capsys.readouterr().err
    code = findings_main(
        [
            "--file",
            str(path),
            "update",
            "F-001",
            "--status",
            "closed",
            "--force",
            "--verified-in",
            "r9",
        ]
    )
    assert code == 0 and load_register(path).findings[0].status == "closed"


def test_writes_keep_comments_outside_the_changed_finding(tmp_path: Path) -> None:
    path = tmp_path / "findings.yaml"
    path.write_text(
        "# register header\n"
        "findings:\n"
        "  - id: F-001   # the first\n"
        "    title: one\n"
        "    item: a\n"
        "  # about the second\n"
        "  - id: F-002\n"
        "    title: two\n"
        "    item: b\n"
        "# trailing note\n",
        encoding="utf-8",
    )
    reg = load_register(path)
    reg.findings[1] = reg.findings[1].model_copy(update={"owner": "supplier"})
    reg.findings.append(Finding(id="F-003", title="three: with a colon", item="c"))
    write_register(path, reg)
    text = path.read_text(encoding="utf-8")
    assert text.startswith("# register header\nfindings:\n  - id: F-001   # the first\n")
    assert "  # about the second\n" in text and text.endswith("# trailing note\n")
    assert load_register(path) == reg


def test_a_bad_register_names_file_line_and_field(tmp_path: Path) -> None:
    path = tmp_path / "findings.yaml"
    path.write_text("findings:\n  - id: F-001\n    title: t\n    item: a\n    status: done\n")
    with pytest.raises(InputError) as info:
        load_register(path)
    assert f"{path}:5:13: findings[0].status" in str(info.value)
    assert findings_main(["--file", str(path), "list"]) == 2


def test_apply_a_runs_proposals_later_and_list_them(project, tmp_path: Path, capsys) -> None:
    path = tmp_path / "findings.yaml"
    assert findings_main(["--file", str(path), "apply", str(project.fat)]) == 0
    assert findings_main(["--file", str(path), "apply", str(project.fat)]) == 0  # no twice
    assert [f.item for f in load_register(path).findings] == ["tiny-hipap-lost"]
    capsys.readouterr()
    assert findings_main(["--file", str(path), "list", "--status", "open"]) == 0
    out = capsys.readouterr().out
    assert "F-001  open" in out and "1 open, 0 fixed, 0 retest-passed, 0 closed" in out


def test_run_with_an_unreadable_register_says_so(project, tmp_path: Path, capsys) -> None:
    from hilbench.cli import _findings_after_run

    bad = tmp_path / "findings.yaml"
    bad.write_text("findings:\n  - id: F-001\n    title: t\n")  # no item
    assert _findings_after_run(project.fat, str(bad), None) is True
    err = capsys.readouterr().err
    assert "findings not updated" in err and f"{bad}:2:" in err and "item" in err


def test_a_run_with_nothing_to_raise_still_writes_an_empty_register(tmp_path: Path) -> None:
    # `hilbench package` refuses a register that is not there, so a clean FAT must leave one
    from hilbench.findings import after_run

    run = tmp_path / "run"
    run.mkdir()
    (run / "record.json").write_text(record("fat", item("passed")).model_dump_json())
    register = tmp_path / "findings.yaml"
    after_run(run, register)
    assert register.is_file() and load_register(register) == Register()


def test_a_closed_stdout_is_not_blamed_on_the_register(tmp_path: Path, monkeypatch, capsys) -> None:
    import builtins

    register = tmp_path / "findings.yaml"
    write_register(register, Register(findings=[Finding(id="F-001", title="t", item="a")]))

    def closed(*args: object, **kwargs: object) -> None:
        raise BrokenPipeError(32, "Broken pipe")  # `hilbench findings list | head -1`

    monkeypatch.setattr(builtins, "print", closed)
    assert findings_main(["--file", str(register), "list"]) == 1
    monkeypatch.undo()
    assert "cannot write" not in capsys.readouterr().err


def test_an_id_given_twice_is_named_at_its_second_line(tmp_path: Path) -> None:
    register = tmp_path / "findings.yaml"
    register.write_text(
        "findings:\n  - id: F-001\n    title: a\n    item: x\n"
        "  - id: F-001\n    title: b\n    item: y\n"
    )
    with pytest.raises(InputError) as exc:
        load_register(register)
    expected = "findings[1].id: 'F-001' given twice (first at line 2)"
    assert str(exc.value) == f"{register}:5:9: {expected}"


def seeded(status: str, seed: int, case: str = "case-a") -> ItemRecord:
    return item(status, f"{case}[seed={seed}]").model_copy(update={"seed": seed})


def test_a_case_failing_at_some_seeds_raises_one_finding_on_the_case() -> None:
    # hilbench run --seeds 3: one finding per case, which a later run at one seed retests
    run = record("fat", seeded("passed", 1), seeded("failed", 1001), seeded("failed", 2001))
    proposals = propose(run, Register())
    (new,) = proposals.new
    assert new.item == "case-a" and new.title == "case-a: position kept failed"
    assert new.evidence.endswith("(seed 1001; failing seeds 1001, 2001 of 3)")
    fixed = Register(findings=[new.model_copy(update={"status": "fixed"})])
    (change,) = propose(record("retest", item("passed")), fixed).changes
    assert (change.id, change.after) == (new.id, "retest-passed")
    again = record("retest", seeded("passed", 1), seeded("passed", 1001))
    (change,) = propose(again, fixed).changes
    assert change.after == "retest-passed"


def test_a_failed_statistical_criterion_raises_a_finding() -> None:
    from hilbench.runner.record import OverSeedsVerdict

    share = OverSeedsVerdict(
        case="case-a", criterion="loss detected", at_least=0.95, min_seeds=3, seeds=3,
        passed=2, share=2 / 3, lower_bound=0.135, verdict="fail", failed_seeds=[1001],
    )  # fmt: skip
    run = record("fat", *(seeded("passed", s) for s in (1, 1001, 2001)))
    run = run.model_copy(update={"over_seeds": [share]})
    (new,) = propose(run, Register()).new
    assert new.item == "case-a" and new.criterion == "loss detected"
    assert new.evidence.startswith("case-a / loss detected: 2/3 seeds (66.7 %), at least 95.0 %")


def test_listing_a_register_that_is_not_there_says_so(tmp_path: Path, capsys) -> None:
    assert findings_main(["--file", str(tmp_path / "findngs.yaml"), "list"]) == 0
    captured = capsys.readouterr()
    assert f"no findings register at {tmp_path / 'findngs.yaml'}" in captured.err
    assert "0 open, 0 fixed" in captured.out
