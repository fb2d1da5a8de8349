"""`hilbench package`: the three documents of a HIL test package from a FAT and its retest."""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.package.documents import coverage_class
from hilbench.package.render import css_string
from hilbench.runner.record import ItemRecord, RunRecord

STEMS = ("test-program", "test-procedures", "test-report")


def squeeze(text: str) -> str:
    """Text without whitespace: a PDF's extracted text breaks lines wherever layout did."""
    return re.sub(r"\s+", "", text)


def test_three_documents_with_number_revision_change_log_and_inputs(project, package) -> None:
    assert package.code == 0
    html = {s: (package.out / f"{s}.html").read_text(encoding="utf-8") for s in STEMS}
    for stem, number in zip(STEMS, ("HIL-MIN-001", "HIL-MIN-002", "HIL-MIN-003"), strict=True):
        assert f"<td>{number}</td>" in html[stem]
        assert "Change log" in html[stem] and "<script" not in html[stem]
        assert "http://" not in html[stem] and "https://" not in html[stem]  # self-contained
    assert "first issue" in html["test-program"]  # program.yaml's change log, revision A
    # every input with its SHA-256: program, register, worksheets, each run's record.json
    for path in (project.program, project.fat / "record.json", project.retest / "record.json"):
        assert hashlib.sha256(path.read_bytes()).hexdigest() in html["test-report"]
    inputs = json.loads((package.out / "inputs.json").read_text())
    assert {"program", "findings register", "fmea worksheet", "test case"} <= {
        f["role"] for f in inputs
    }

    program = html["test-program"]
    assert "Mutant_sensor_timeout_never" in program and "hilbench reference DP" in program
    assert "FMEA-HIPAP-LOST" in program and "REQ-ALARM-LOST" in program
    assert "single failure" in program and "FMEA-GPS-LOST" in program  # a gap is listed
    assert "Simulator qualification" in program and "kernel = oracle" in program
    assert "freeze episode length" in program and "correlation time" in program

    report = html["test-report"]
    assert "Factory acceptance test" in report and "Retest after software change" in report
    assert "F-001" in report and "never raised" in report  # the finding with its evidence
    assert "Closed findings (1)" in report and "Open findings (0)" in report
    assert re.search(r"failed</span> in fat \(FAT\) → <span class=\"passed\">passed", report)
    assert "B. Surveyor" in report and "DNV" in report
    assert "ACCEPTED: all 1 item(s) passed" in report and "not covered by any case: " in report


def test_pdfs_are_a4_numbered_and_hold_every_items_setup_and_criteria(project, package) -> None:
    pypdf = pytest.importorskip("pypdf", reason="pypdf (the dev extra) reads the PDFs")
    if not package.pdf:
        pytest.skip("Chromium is not installed (apt-get install -y chromium): no PDF printed")
    reader = pypdf.PdfReader(package.out / "test-procedures.pdf")
    pages = [p.extract_text() for p in reader.pages]
    assert 2 <= len(pages) <= 6  # one short case: the list, its procedure, the inputs
    for n, (page, text) in enumerate(zip(reader.pages, pages, strict=True), start=1):
        width, height = (float(x) * 25.4 / 72 for x in (page.mediabox.width, page.mediabox.height))
        assert abs(width - 210) < 1 and abs(height - 297) < 1  # A4 portrait, mm
        assert f"Page {n} of {len(pages)}" in text and "HIL-MIN-002 rev. A" in text
    text = squeeze(" ".join(pages))
    record = RunRecord.model_validate_json((project.retest / "record.json").read_bytes())
    for item in record.items:
        assert squeeze(item.id) in text
        for c in item.criteria:
            assert squeeze(c.name) in text and squeeze(c.expression) in text
        setup = item.setup
        for value in (
            setup["vessel"]["fixture"],
            setup["sensors"]["fixture"],
            f"environment.current.speed{setup['environment']['current']['speed']}",
            f"timing.duration{setup['timing']['duration']}",
            setup["control_system"]["name"],
        ):
            assert squeeze(str(value)) in text, value
        assert squeeze("sensor_fault: sensor hipap, kind dropout, duration 8.0") in text
    # the thead repeats on every page a long table spans: the inputs table of the report
    report = [p.extract_text() for p in pypdf.PdfReader(package.out / "test-report.pdf").pages]
    assert sum("RolePathSHA-256Now" in squeeze(t) for t in report) >= 1
    for stem in ("test-program", "test-report"):
        n = len(pypdf.PdfReader(package.out / f"{stem}.pdf").pages)
        assert n >= 2


def test_without_chromium_the_html_is_written_and_the_exit_says_why(
    project, tmp_path: Path, monkeypatch, capsys
) -> None:
    monkeypatch.setenv("HILBENCH_CHROMIUM", str(tmp_path / "no-such-chromium"))
    out = tmp_path / "pkg"
    args = ["package", str(project.fat), str(project.retest), "--program", str(project.program)]
    assert main([*args, "--out", str(out), "--no-dossier"]) == 4
    assert "apt-get install -y chromium" in capsys.readouterr().err
    assert all((out / f"{s}.html").is_file() for s in STEMS)
    assert not any(out.glob("*.pdf"))


def test_a_bad_program_is_named_at_its_line_and_nothing_is_written(
    project, tmp_path: Path, capsys
) -> None:
    bad = tmp_path / "program.yaml"
    text = project.program.read_text().replace("name: retest,", "name: retests,")
    bad.write_text(text)
    out = tmp_path / "pkg"
    assert main(["package", str(project.fat), "--program", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "retests" in s)
    assert f"{bad}:{line}:" in err and "phases[1]" in err and "unknown phase 'retests'" in err
    assert "Traceback" not in err and not out.exists()


def test_a_run_of_a_phase_the_program_does_not_list_is_refused(
    project, tmp_path: Path, capsys
) -> None:
    program = tmp_path / "program.yaml"
    program.write_text(
        project.program.read_text()
        .replace("  - {name: retest,", "  - {name: onboard,")
        .replace("findings: findings.yaml", f"findings: {project.register}")  # moved: absolute
    )
    args = ["package", str(project.fat), str(project.retest), "--program", str(program)]
    assert main([*args, "--out", str(tmp_path / "pkg"), "--no-pdf", "--no-dossier"]) == 2
    assert "phase: run retest is phase 'retest'" in capsys.readouterr().err


def test_runs_are_only_read(project, capsys) -> None:
    args = ["package", str(project.fat), "--program", str(project.program)]
    assert main([*args, "--out", str(project.fat / "pkg"), "--no-pdf"]) == 2
    assert "runs are only read" in capsys.readouterr().err


def test_css_strings_cannot_close_the_style_sheet() -> None:
    text = str(css_string('A"; } </style><script>x</script>'))
    assert (
        "<" not in text and '";' not in text[1:-1] and text.startswith('"') and text.endswith('"')
    )


@pytest.mark.parametrize(
    ("category", "fmea", "tags", "expected"),
    [
        ("functional", [], [], "normal operation"),
        ("integration", [], [], "normal operation"),
        ("failure", ["A"], [], "single failure"),
        ("failure", ["A", "B"], [], "degraded mode"),
        ("failure", ["A"], ["degraded"], "degraded mode"),
        ("performance", [], [], "performance"),
    ],
)
def test_coverage_classes(category: str, fmea: list[str], tags: list[str], expected: str) -> None:
    it = ItemRecord(id="x", status="passed", category=category, fmea=fmea, tags=tags)
    assert coverage_class(it) == expected


def test_a_findings_register_that_is_not_there_is_refused_at_its_line(
    project, tmp_path: Path, capsys
) -> None:
    # a misspelt register would otherwise read as "no findings": ACCEPTED on a false basis
    program = tmp_path / "program.yaml"
    text = project.program.read_text()
    assert "\nfindings:" in text
    text = "\n".join(
        f"findings: {project.root / 'findngs.yaml'}" if s.startswith("findings:") else s
        for s in text.splitlines()
    )
    program.write_text(text + "\n")
    out = tmp_path / "pkg"
    args = ["package", str(project.fat), "--program", str(program), "--out", str(out)]
    assert main([*args, "--no-pdf", "--no-dossier"]) == 2
    err = capsys.readouterr().err
    line = next(i for i, s in enumerate(text.splitlines(), 1) if s.startswith("findings:"))
    assert f"{program}:{line}:" in err and "findings: no findings register at" in err
    assert "Traceback" not in err and not out.exists()
    args = ["package", str(project.fat), "--program", str(project.program), "--out", str(out)]
    assert main([*args, "--findings", str(tmp_path / "none.yaml"), "--no-pdf"]) == 2
    assert "none.yaml: no such file" in capsys.readouterr().err and not out.exists()


def test_a_case_s_status_in_a_run_at_several_seeds_is_the_worst_seed_s() -> None:
    # the finding is on the case; the verifying run may hold it as case[seed=S] items
    from hilbench.package.render import case_status
    from hilbench.runner.record import ItemRecord, RunRecord

    def run(*items: tuple[str, str]) -> RunRecord:
        return RunRecord(
            run_id="r", started="2026-12-20T00:00:00+00:00",
            items=[ItemRecord(id=i, status=s) for i, s in items],
        )  # fmt: skip

    assert case_status(run(("a", "passed")), "a") == "passed"
    assert case_status(run(("a[seed=1]", "passed"), ("a[seed=1001]", "passed")), "a") == "passed"
    assert case_status(run(("a[seed=1]", "passed"), ("a[seed=1001]", "failed")), "a") == "failed"
    assert case_status(run(("b", "passed")), "a") == ""
